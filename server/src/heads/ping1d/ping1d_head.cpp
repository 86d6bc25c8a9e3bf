#include "heads/ping1d/ping1d_head.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "acoustics/constants.hpp"
#include "heads/refusal.hpp"
#include "sonar/sample_encoding.hpp"

namespace sonarsim::heads::ping1d {

namespace {

// Auto range, from ping-firmware-oss config.h (AUTO_RANGE_*).
constexpr std::uint32_t kSweepEnd = 70000;   // mm
constexpr std::uint32_t kSweepStep = 20000;  // mm
constexpr unsigned kLockConfidence = 50;     // %
constexpr double kTargetAt = 0.7;            // of scan_length
constexpr double kBoundaryDelta = 0.2;       // of scan_length, around the distance
// Transmit duration, from ping-firmware-oss (sonar.cpp transmitRepetitionCounter,
// config.h): whole drive cycles spanning 4.8 % of the scan's far end, at least 3.
constexpr double kPulseResolution = 0.048;
constexpr double kMinPulseCycles = 3.0;
constexpr std::uint8_t kFirmwareType = 1, kFirmwareModel = 1;  // firmware_version: echosounder, Ping1D

bool isMeasurement(std::uint16_t messageId) {
    return messageId == id::DistanceSimple || messageId == id::Distance || messageId == id::Profile;
}

bool sameGeometry(const Settings& a, const Settings& b) {
    return a.speedOfSound == b.speedOfSound && a.scanStart == b.scanStart && a.scanLength == b.scanLength &&
           a.gainSetting == b.gainSetting;
}

}  // namespace

Ping1DHead::Ping1DHead(const sonar::FlsConfig& beam, double dbMin, double dbMax)
    : beam_(beam), dbMin_(dbMin), dbMax_(dbMax) {
    if (!(beam.soundSpeed >= acoustics::kMinSoundSpeed && beam.soundSpeed <= acoustics::kMaxSoundSpeed))
        throw std::invalid_argument("ping1d: sound speed must be within [1300, 1800] m/s (got " +
                                    std::to_string(beam.soundSpeed) + ")");
    if (!(beam.maxRange * 1000.0 >= kMinScanLength && beam.maxRange <= sonar::FlsLimits::kMaxRange))
        throw std::invalid_argument("ping1d: max range must be within [1, 1000] m (got " +
                                    std::to_string(beam.maxRange) + ")");
    if (!(beam.frequency > 0.0))
        throw std::invalid_argument("ping1d: frequency must be positive (got " + std::to_string(beam.frequency) + ")");
    if (!(dbMax > dbMin))
        throw std::invalid_argument("ping1d: db_max must exceed db_min (got " + std::to_string(dbMin) + ", " +
                                    std::to_string(dbMax) + ")");
    maxRange_ = std::uint32_t(std::lround(beam.maxRange * 1000.0));
    settings_ = bootSettings();
    last_.fields.scanStart = settings_.scanStart;
    last_.fields.scanLength = settings_.scanLength;
    last_.fields.gainSetting = settings_.gainSetting;
    last_.fields.transmitDuration = transmitDuration(settings_);
}

Settings Ping1DHead::bootSettings() const {
    Settings s;
    s.speedOfSound = std::uint32_t(std::lround(beam_.soundSpeed * 1000.0));
    s.scanLength = std::min(s.scanLength, maxRange_);
    return s;
}

Reaction Ping1DHead::receive(std::string_view bytes) {
    Reaction out;
    parser_.feed(bytes.data(), bytes.size());
    while (auto message = parser_.next()) handle(*message, out);
    if (reorder_ && settings_.pingEnabled && (!requested_.empty() || streaming_)) out.ping = order(requested_.empty());
    reorder_ = false;
    return out;
}

void Ping1DHead::handle(const Message& m, Reaction& out) {
    try {
        handleOrNack(m, out);
    } catch (const std::invalid_argument& e) {  // LayoutError or Refusal
        out.messages.push_back(reply(id::Nack, Nack{m.id, e.what()}.encode()));
    }
}

void Ping1DHead::handleOrNack(const Message& m, Reaction& out) {
    const auto ack = [&] { out.messages.push_back(reply(id::Ack, Ack{m.id}.encode())); };
    // A setting a ping in flight was ordered with: that ping is stale.
    const auto changed = [&] {
        if (inFlight_ && !sameGeometry(*inFlight_, settings_)) reorder_ = true;
    };
    switch (m.id) {
        case id::GeneralRequest: {
            const auto r = GeneralRequest::decode(m.payload);
            const std::uint16_t asked = r.requestedId;
            const bool get = asked >= id::FirmwareVersion && asked <= id::Profile && *messageName(asked) != '\0';
            const bool sendable = asked == id::DeviceInformation || asked == id::ProtocolVersion || get;
            if (!sendable) throw Refusal("general_request: cannot send message id " + std::to_string(asked));
            return request(asked, out);
        }
        case id::SetDeviceId:
        case id::SetDeviceIdCommon: {
            const auto s = m.id == id::SetDeviceId ? SetDeviceId::decode(m.payload).value
                                                   : SetDeviceIdCommon::decode(m.payload).value;
            checkRange("set_device_id", "device_id", s, 0, 254);  // 255 is broadcast (ping1d.json)
            deviceId_ = s;
            return ack();
        }
        case id::SetRange: {
            const auto r = SetRange::decode(m.payload);
            checkRange("set_range", "scan_length", r.scanLength, kMinScanLength, maxRange_);
            checkRange("set_range", "scan_start + scan_length", std::uint64_t(r.scanStart) + r.scanLength,
                       kMinScanLength, maxRange_);
            settings_.scanStart = r.scanStart;
            settings_.scanLength = r.scanLength;
            changed();
            return ack();
        }
        case id::SetSpeedOfSound: {
            const auto v = SetSpeedOfSound::decode(m.payload).value;
            // What water the renderer takes (sonar::validate); 343 m/s of air is not among it.
            checkRange("set_speed_of_sound", "speed_of_sound", v, std::uint64_t(acoustics::kMinSoundSpeed * 1000.0),
                       std::uint64_t(acoustics::kMaxSoundSpeed * 1000.0));
            settings_.speedOfSound = v;
            changed();
            return ack();
        }
        case id::SetModeAuto: {
            const auto v = SetModeAuto::decode(m.payload).value;
            checkRange("set_mode_auto", "mode_auto", v, 0, 1);
            settings_.modeAuto = v == 1;
            if (!settings_.modeAuto) bounds_.reset();
            return ack();
        }
        case id::SetPingInterval:
            settings_.pingInterval = SetPingInterval::decode(m.payload).value;  // any u16: "may be longer"
            return ack();
        case id::SetGainSetting: {
            const auto v = SetGainSetting::decode(m.payload).value;
            checkRange("set_gain_setting", "gain_setting", v, 0, std::size(kGains) - 1);
            settings_.gainSetting = v;
            changed();
            return ack();
        }
        case id::SetPingEnable: {
            const auto v = SetPingEnable::decode(m.payload).value;
            checkRange("set_ping_enable", "ping_enabled", v, 0, 1);
            if (v == 1 && !settings_.pingEnabled) reorder_ = true;
            settings_.pingEnabled = v == 1;
            return ack();
        }
        case id::ContinuousStart: {
            const auto v = ContinuousStart::decode(m.payload).value;
            if (!isMeasurement(v))
                throw Refusal("continuous_start: cannot stream message id " + std::to_string(v) +
                              " (1211 distance_simple, 1212 distance or 1300 profile)");
            streaming_ = v;
            reorder_ = true;
            return;  // the stream is the answer (ping-firmware-oss server.cpp)
        }
        case id::ContinuousStop:
            if (streaming_ == ContinuousStop::decode(m.payload).value) streaming_.reset();
            return;
        case id::GotoBootloader:
            GotoBootloader::decode(m.payload);
            // A reboot, as after a firmware update: boot settings, nothing pending,
            // no reply. The device id lives in flash and survives.
            settings_ = bootSettings();
            streaming_.reset();
            requested_.clear();
            inFlight_.reset();
            bounds_.reset();
            return;
        case id::Ack:
        case id::Nack:
        case id::AsciiText:
            throw Refusal("message id " + std::to_string(m.id) + " is sent by the device, not to it");
        default:
            break;
    }
    const char* name = messageName(m.id);
    if (*name == '\0') throw Refusal("unknown message id " + std::to_string(m.id));
    // What is left is a get id: the legacy request has no payload (docs/wire-formats.md §1.5).
    ping::expectLength(name, m.payload, 0);
    request(m.id, out);
}

void Ping1DHead::request(std::uint16_t requested, Reaction& out) {
    const Settings& s = settings_;
    switch (requested) {
        case id::ProtocolVersion:
            return out.messages.push_back(reply(requested, ProtocolVersion{1, 0, 0}.encode()));
        case id::DeviceInformation: {
            const DeviceInformation info{kDeviceType, kDeviceRevision, std::uint8_t(kFirmwareMajor),
                                         std::uint8_t(kFirmwareMinor), 0};
            return out.messages.push_back(reply(requested, info.encode()));
        }
        case id::FirmwareVersion: {
            const FirmwareVersion fw{kFirmwareType, kFirmwareModel, kFirmwareMajor, kFirmwareMinor};
            return out.messages.push_back(reply(requested, fw.encode()));
        }
        case id::DeviceId:
            return out.messages.push_back(reply(requested, DeviceId{deviceId_}.encode()));
        case id::Voltage5:
            return out.messages.push_back(reply(requested, Voltage5{kVoltage5}.encode()));
        case id::SpeedOfSound:
            return out.messages.push_back(reply(requested, SpeedOfSound{s.speedOfSound}.encode()));
        case id::Range:
            return out.messages.push_back(reply(requested, Range{s.scanStart, s.scanLength}.encode()));
        case id::ModeAuto:
            return out.messages.push_back(reply(requested, ModeAuto{s.modeAuto}.encode()));
        case id::PingInterval:
            return out.messages.push_back(reply(requested, PingInterval{s.pingInterval}.encode()));
        case id::GainSetting:
            return out.messages.push_back(reply(requested, GainSetting{s.gainSetting}.encode()));
        case id::TransmitDuration:
            return out.messages.push_back(reply(requested, TransmitDuration{transmitDuration(s)}.encode()));
        case id::GeneralInfo: {
            const GeneralInfo g{kFirmwareMajor, kFirmwareMinor, kVoltage5, s.pingInterval, s.gainSetting, s.modeAuto};
            return out.messages.push_back(reply(requested, g.encode()));
        }
        case id::ProcessorTemperature:
            return out.messages.push_back(reply(requested, ProcessorTemperature{kProcessorTemperature}.encode()));
        case id::PcbTemperature:
            return out.messages.push_back(reply(requested, PcbTemperature{kPcbTemperature}.encode()));
        case id::PingEnable:
            return out.messages.push_back(reply(requested, PingEnable{s.pingEnabled}.encode()));
        default:
            break;  // distance_simple, distance or profile: a measurement
    }
    if (!settings_.pingEnabled) return out.messages.push_back(measurementReply(requested));
    if (std::find(requested_.begin(), requested_.end(), requested) == requested_.end()) requested_.push_back(requested);
    // A request's ping in flight answers this one too; a stream's, which
    // waits out ping_interval, gives way to a ping now.
    if (!inFlight_ || inFlightPaced_) reorder_ = true;
}

Reaction Ping1DHead::onFrame(const sonar::SonarFrame& frame) {
    if (!inFlight_) return {};
    const Settings at = *inFlight_;
    inFlight_.reset();
    if (frame.beams() != 1 || frame.bins() != kProfilePoints || frame.data.size() != frame.bins())
        throw std::invalid_argument("ping1d: the frame has " + std::to_string(frame.beams()) + " beams × " +
                                    std::to_string(frame.bins()) + " bins (" + std::to_string(frame.data.size()) +
                                    " values); the order was 1 × " + std::to_string(kProfilePoints));
    const auto echo = sonar::detectBottom(frame.data, frame.binRanges);
    DistanceFields& f = last_.fields;
    f.distance = echo ? std::uint32_t(std::lround(echo->range * 1000.0)) : 0;  // no lock: 0 mm at 0 %
    f.confidence = echo ? std::uint16_t(std::lround(echo->confidence * 100.0)) : 0;
    f.transmitDuration = transmitDuration(at);
    f.pingNumber = ++pingNumber_;
    f.scanStart = at.scanStart;
    f.scanLength = at.scanLength;
    f.gainSetting = at.gainSetting;
    last_.profile = sonar::encodeSamples(frame.data, sonar::SampleType::U8, dbMin_, dbMax_);

    Reaction out;
    for (const std::uint16_t requested : requested_) out.messages.push_back(measurementReply(requested));
    if (streaming_ && std::find(requested_.begin(), requested_.end(), *streaming_) == requested_.end())
        out.messages.push_back(measurementReply(*streaming_));
    requested_.clear();
    if (settings_.modeAuto) autoRange(echo);
    if (streaming_ && settings_.pingEnabled) out.ping = order(true);
    return out;
}

void Ping1DHead::onLineLost() {
    streaming_.reset();
    requested_.clear();
}

void Ping1DHead::autoRange(const std::optional<sonar::BottomEcho>& echo) {
    Settings& s = settings_;
    const std::uint32_t longest = maxRange_ - s.scanStart;
    if (echo && last_.fields.confidence >= kLockConfidence) {
        const double d = last_.fields.distance;
        if (bounds_ && d >= bounds_->lower && d <= bounds_->upper) return;
        s.scanLength = std::clamp(std::uint32_t(std::lround(d / kTargetAt)), kMinScanLength, longest);
        const double half = s.scanLength * kBoundaryDelta / 2.0;
        bounds_ = Bounds{std::max(0.0, d - half), std::min(d + half, double(s.scanStart) + s.scanLength)};
        return;
    }
    const bool wasLocked = bounds_.has_value();
    bounds_.reset();
    const std::uint32_t next = s.scanLength + kSweepStep;
    const bool onward = !wasLocked && next <= kSweepEnd && next <= longest;
    s.scanLength = std::min(onward ? next : kAutoRangeStart, longest);
}

std::string Ping1DHead::reply(std::uint16_t messageId, const std::string& payload) const {
    return encode(Message{messageId, deviceId_, 0, payload});
}

std::string Ping1DHead::measurementReply(std::uint16_t messageId) const {
    const DistanceFields& f = last_.fields;
    switch (messageId) {
        case id::DistanceSimple:
            return reply(messageId, DistanceSimple{f.distance, std::uint8_t(f.confidence)}.encode());
        case id::Distance:
            return reply(messageId, Distance{f}.encode());
        default: {
            const Profile p{f, last_.profile.empty() ? std::string(kProfilePoints, '\0') : last_.profile};
            return reply(messageId, p.encode());
        }
    }
}

PingOrder Ping1DHead::order(bool stream) {
    const Settings& s = settings_;
    inFlight_ = s;
    inFlightPaced_ = stream;
    PingOrder o;
    o.fan = beam_;
    o.fan.bins = int(kProfilePoints);
    o.fan.minRange = s.scanStart / 1000.0;
    o.fan.maxRange = (double(s.scanStart) + s.scanLength) / 1000.0;
    o.fan.soundSpeed = s.speedOfSound / 1000.0;
    o.fan.gainDb = beam_.gainDb + 20.0 * std::log10(kGains[s.gainSetting] / kGains[std::size(kGains) - 1]);
    o.interval = stream ? s.pingInterval / 1000.0 : 0.0;
    return o;
}

std::uint16_t Ping1DHead::transmitDuration(const Settings& s) const {
    const double cycleLength = s.speedOfSound / beam_.frequency;  // mm a drive cycle spans
    const double farEnd = double(s.scanStart) + s.scanLength;
    const double cycles = std::max(kMinPulseCycles, std::floor(kPulseResolution * farEnd / cycleLength));
    return std::uint16_t(std::min(65535.0, std::floor(cycles * 1e6 / beam_.frequency)));
}

}  // namespace sonarsim::heads::ping1d
