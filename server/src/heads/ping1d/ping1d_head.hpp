// The Blue Robotics Ping1D echo sounder (the Ping Sonar) as a state machine
// over Ping protocol messages: its settings, its measurements (distance and
// confidence from the bottom detector, a 200-point profile), its continuous
// stream and its auto range. Pure: the daemon owns the line, the clock and
// the renderer.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "heads/device_head.hpp"
#include "heads/ping1d/ping1d_messages.hpp"
#include "sonar/bottom_detector.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::heads::ping1d {

// Auto mode's first range, and where its sweep starts over (ping-firmware-oss config.h, AUTO_RANGE_*).
constexpr std::uint32_t kAutoRangeStart = 5000;  // mm

// What the host can set, in the wire's units, at their power-on values.
struct Settings {
    std::uint32_t speedOfSound = 1500000;        // mm/s; the beam's sound speed at power-on
    std::uint32_t scanStart = 0;                 // mm from the transducer (ping-firmware-oss sonar.h)
    std::uint32_t scanLength = kAutoRangeStart;  // mm
    bool modeAuto = true;                        // "ENABLED is the recommended default" (ping-viewer docs)
    std::uint16_t pingInterval = 100;            // ms between a stream's pings at least (ping1d-simulation.py)
    std::uint8_t gainSetting = 6;                // index into Ping1DHead::kGains (ping-firmware-oss sonar.h)
    bool pingEnabled = true;                     // (ping-firmware-oss sonar.h)
};

// Every reply comes from the device id (1, or as set_device_id set it) to host 0. Requests are the
// legacy form (the id, an empty payload) or general_request; set_* get an
// ack, or a nack naming the field and its bounds; an unknown id, a payload
// of the wrong length or a message only a device sends gets a nack.
//
// Measurements: a request for distance_simple, distance or profile orders a
// ping (its range scan_start..scan_start + scan_length in 200 bins, the sound
// speed and gain as set), answered when its frame comes; requests that meet
// a ping in flight share its answer. continuous_start streams distance_simple,
// distance or profile, one ping per ping_interval at least; continuous_stop
// ends it, as does the line's loss (nobody is there to read it). With
// ping_enable 0 no ping is made: requests get the last measurement again.
//
// Auto mode re-ranges after each ping, as ping-firmware-oss's processAutoRange
// does: locked (confidence at least 50 %), scan_length becomes distance / 0.7
// (the bottom at 70 % of the range) whenever the distance leaves ±10 % of that
// length around the distance it was set for; not locked, scan_length sweeps
// 5 m, 25 m, 45 m, 65 m (what the range limit allows) and starts over.
// scan_start is the host's. Gain is not automatic: it stays as set.
class Ping1DHead final : public DeviceHead {
public:
    // device_information: 1 = Ping1D (docs/wire-formats.md §1.2); revision 1 =
    // the original Ping Sonar, 2 = Ping2 (ping-viewer issue #1079).
    static constexpr std::uint8_t kDeviceType = 1, kDeviceRevision = 1;
    // The latest Ping1D firmware, 3.29 (ping-viewer PR #1078).
    static constexpr std::uint16_t kFirmwareMajor = 3, kFirmwareMinor = 29;
    static constexpr std::uint8_t kDeviceId = 1;  // replies' src (docs/wire-formats.md §1.8)
    // Static readings: the nominal 5 V rail ("The 5V rail voltage", ping1d.json)
    // and the centres of brping's ping1d-simulation.py temperatures.
    static constexpr std::uint16_t kVoltage5 = 5000;              // mV
    static constexpr std::uint16_t kProcessorTemperature = 3400;  // cC
    static constexpr std::uint16_t kPcbTemperature = 3870;        // cC
    // gain_setting's receiver gains, index 0-6 (ping1d.json).
    static constexpr double kGains[] = {0.6, 1.8, 5.5, 12.9, 30.2, 66.1, 144.0};
    static constexpr std::uint32_t kMinScanLength = 1000;  // mm ("Minimum 1000", ping1d.json)

    // `beam`: the transducer (sonar::echoSounderBeam()); its max_range is the
    // farthest scan_start + scan_length, its sound speed the boot
    // speed_of_sound, its gain_db what gain_setting 6 adds to (each lower
    // setting 20 log10 of the gains' ratio less). Echo energy maps to profile
    // strength 0 at or below dbMin (and for no echo), 255 at or above dbMax.
    // Throws std::invalid_argument for a beam it cannot ping with.
    Ping1DHead(const sonar::FlsConfig& beam, double dbMin, double dbMax);

    Reaction receive(std::string_view bytes) override;
    // The frame of the last PingOrder (1 beam × 200 bins): the measurement's
    // replies, then a stream's next order. Nothing for a cancelled order.
    // Throws std::invalid_argument for a frame of the wrong shape.
    Reaction onFrame(const sonar::SonarFrame& frame) override;
    void onLineLost() override;

    // The settings at power-on (and after goto_bootloader).
    Settings bootSettings() const;
    std::optional<std::uint16_t> streaming() const { return streaming_; }
    const Parser::Counters& parserCounters() const { return parser_.counters(); }

private:
    struct Measurement {
        DistanceFields fields;
        std::string profile;
    };

    void handle(const Message& m, Reaction& out);
    void handleOrNack(const Message& m, Reaction& out);
    // A request, legacy or by general_request, for a get id, device_information or protocol_version.
    void request(std::uint16_t requested, Reaction& out);
    std::string reply(std::uint16_t messageId, const std::string& payload) const;
    std::string measurementReply(std::uint16_t messageId) const;
    PingOrder order(bool stream);
    std::uint16_t transmitDuration(const Settings& s) const;
    void autoRange(const std::optional<sonar::BottomEcho>& echo);

    sonar::FlsConfig beam_;
    double dbMin_, dbMax_;
    std::uint32_t maxRange_ = 0;  // mm, the farthest scan_start + scan_length
    Parser parser_{kMaxPayload};
    std::uint8_t deviceId_ = kDeviceId;
    Settings settings_;
    std::optional<std::uint16_t> streaming_;  // the id continuous_start asked for
    std::vector<std::uint16_t> requested_;    // measurement ids to answer with the next frame
    std::optional<Settings> inFlight_;        // the settings of the ping ordered and not yet answered
    bool inFlightPaced_ = false;              // that ping is a stream's, paced by ping_interval
    bool reorder_ = false;                    // this receive needs a new ping
    std::uint32_t pingNumber_ = 0;
    Measurement last_;
    // Auto mode's lock: the distances (mm) within which it keeps its range.
    struct Bounds {
        double lower, upper;
    };
    std::optional<Bounds> bounds_;
};

}  // namespace sonarsim::heads::ping1d
