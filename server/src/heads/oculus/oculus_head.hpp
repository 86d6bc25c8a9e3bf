// The Oculus M750d / M1200d multibeam as a state machine over SimpleFire
// messages: the fan each fire asks for, the ping rate, and the
// SimplePingResult of each rendered frame. Pure: the daemon owns the TCP
// connection, the clock and the renderer (one head per connection).
//
// What a fire does (docs/wire-formats.md §2.3):
// - Nothing is sent until a fire comes. A fire whose pingRate is 0-4
//   (10, 15, 40, 5, 2 Hz, Oculus.h) starts pinging, or changes what is
//   pinged; pingRate 5 (standby) stops. A repeated fire that asks for the
//   same fan and rate leaves the pings running undisturbed (its flags and
//   version still apply to the next answers).
// - The fan is the model's preset for masterMode 1 (LF) or 2 (HF)
//   (heads/oculus/oculus_model.hpp), with 512 beams when flags bit 6 is
//   set and 256 otherwise, from 0 m to the range: the fire's range in
//   metres (flags bit 0) or as a percentage of the mode's longest range.
//   The range is clamped to [kMinRange, the mode's longest]. Sound speed is
//   the fire's, or for 0 Mackenzie's from the fire's salinity (at the
//   preset water's 10 °C and 10 m; acoustics/sound_speed.hpp); the salinity
//   also sets the water the echo model absorbs in.
// - Rows: one every kRangeStep metres, at most kMaxRanges (a choice: no
//   reference at hand gives the device's row count), so rangeResolution =
//   range / nRanges and row r spans [r, r + 1] · rangeResolution.
// - Gain: gainPercent g sets the fan's gain_db to kGainDbPerPercent ·
//   (g − 50), so 50 % (liboculus's default) is 0 dB and 0..100 % spans
//   −20..+20 dB (a choice). The echo model adds it to every sample's level.
// - Pings are kPingRateHz[pingRate] apart at most; PingOrder::interval is
//   the longer of 1 / rate and the echo's round trip 2 · range / c.
// - Refused, and otherwise ignored (the device documents no reply): a fire
//   of the wrong size for its msgVersion, a masterMode other than 1 or 2,
//   a pingRate over 5, a range that is not in (0, 1000] m or (0, 100] %,
//   a gainPercent outside [0, 100], a salinity outside [0, 45] ppt, or a
//   sound speed that is neither 0 nor in [1300, 1800] m/s. A refused fire
//   and a message of no Oculus type are taken for a false start (with no
//   checksum, a truncated message takes the next one's bytes) and searched
//   again for a message, one byte on. Other messages (0x55 user config,
//   0xFF dummy, ...) are ignored.
//
// The answer (SimplePingResult, in the version of the fire that asked:
// v1 for msgVersion 0/1, v2 for 2): the fire as applied (range and gain
// clamped), pingId counting from 0, frequency of the preset, temperature of
// the preset's water, pressure, heading, pitch and roll 0 (not simulated),
// speedOfSoundUsed, and pingStartTime: the pings' nominal start, the sum
// of the intervals of the pings before it (no clock is read), in seconds
// (v2) or milliseconds (v1's u32, whose unit Oculus.h does not give).
// Bearings are the frame's beam azimuths in 0.01° (int16), negative to
// port, positive to starboard, beam 0 the port edge: the Oculus SDK's
// viewer (SonarSurface.cpp) draws beam b at (r sin θ_b, r cos θ_b) with
// bearing[0] its left edge. Samples are the frame's echo energy E as codes
// round((10 log10 E − db_min) / (db_max − db_min) · (2ⁿ − 1)), clamped to
// [0, 2ⁿ − 1], 0 for no echo, n = 8 or 16 (flags bit 1); db_min, db_max are
// the preset's (−100, −20 dB): that window moves against the echo level by
// the gain, i.e. it spans [db_min − gain_db, db_max − gain_db] of the echo
// before gain. With flags bit 2, each row r starts with a float32 (as
// liboculus reads it): G_r, the linear power gain the receiver applied to
// that row (its time-varied gain at the row's centre plus gain_db). A
// client recovers the received level re the source level, dB, as
// db_min + code / (2ⁿ − 1) · (db_max − db_min) − 10 log10 G_r.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "heads/device_head.hpp"
#include "heads/oculus/oculus_messages.hpp"
#include "heads/oculus/oculus_model.hpp"

namespace sonarsim::heads::oculus {

class OculusHead final : public DeviceHead {
public:
    // Hz for pingRate 0-4 (Oculus.h PingRateType); 5 is standby.
    static constexpr std::array<double, 5> kPingRateHz{10.0, 15.0, 40.0, 5.0, 2.0};
    static constexpr double kMinRange = 0.1;     // m; a choice
    static constexpr double kRangeStep = 0.005;  // m between rows, down to kMaxRanges of them
    static constexpr int kMaxRanges = 1000;
    static constexpr double kGainDbPerPercent = 0.4;
    // The longest payload a host message may claim: a SimpleFire v2 has 73
    // bytes; longer headers are taken for junk and resynced past.
    static constexpr std::size_t kMaxHostPayload = 1024;

    explicit OculusHead(Model model);

    Reaction receive(std::string_view bytes) override;
    // The frame of the last order (fan.beams × fan.bins): a SimplePingResult
    // and the next order. A frame that comes after standby gives nothing.
    // Throws std::invalid_argument for a frame of the wrong shape.
    Reaction onFrame(const sonar::SonarFrame& frame) override;
    // The connection closed: the pings stop.
    void onLineLost() override { ping_.reset(); }

    bool pinging() const { return ping_.has_value(); }
    const Parser::Counters& parserCounters() const { return parser_.counters(); }
    std::uint64_t firesRefused() const { return refused_; }
    std::uint64_t messagesIgnored() const { return ignored_; }

private:
    // What a fire asks to have rendered; equal demands need no new order.
    struct Demand {
        std::uint8_t mode, rate;
        int beams;
        double range, gainPercent, soundSpeed, salinity;
        bool operator==(const Demand& o) const;
    };
    struct Ping {
        Version version;
        std::uint16_t host;    // the fire's srcDeviceId, the answer's dstDeviceId
        FireSettings applied;  // the fire as applied, echoed in each answer
        Demand demand;
        PingOrder order;
        std::vector<float> rowGains;  // G_r of each row
    };

    // The ping `fire` asks for; throws std::invalid_argument when it is refused.
    Ping plan(const SimpleFire& fire) const;
    // Applies one fire: the order to give, if a new one is needed.
    std::optional<PingOrder> handle(const SimpleFire& fire);
    std::string answer(const Ping& p, const sonar::SonarFrame& frame) const;

    Model model_;
    Parser parser_{kMaxHostPayload};
    std::optional<Ping> ping_;  // set while pinging; an order of it is always out
    std::uint32_t pingId_ = 0;
    double clock_ = 0.0;  // s, the nominal start of the next ping
    std::uint64_t refused_ = 0, ignored_ = 0;
};

}  // namespace sonarsim::heads::oculus
