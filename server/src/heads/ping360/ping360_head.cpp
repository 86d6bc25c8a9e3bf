#include "heads/ping360/ping360_head.hpp"

#include <algorithm>
#include <cmath>

#include "heads/refusal.hpp"
#include "sonar/sample_encoding.hpp"

namespace sonarsim::heads::ping360 {

namespace {

constexpr int kGradiansPerTurn = 400;
constexpr double kTick = 25e-9;    // s, one sample_period unit
constexpr std::uint8_t kMode = 1;  // "1 for Ping360", whatever mode the host sent
constexpr std::uint8_t kDeviceTypePing360 = 2;
constexpr std::uint8_t kDeviceRevision = 1;

// Limits from the spec's field descriptions and ping-viewer's firmware
// constants (at most 1200 samples, sample_period at least 80 ticks).
void checkCommon(const char* message, unsigned mode, unsigned gain, unsigned td, unsigned sp, unsigned f, unsigned n) {
    checkRange(message, "mode", mode, 0, 1);  // brping's transmitAngle() sends 0, its set_*() 1
    checkRange(message, "gain_setting", gain, 0, 2);
    checkRange(message, "transmit_duration", td, 1, 1000);
    checkRange(message, "sample_period", sp, 80, 40000);
    checkRange(message, "transmit_frequency", f, 500, 1000);
    checkRange(message, "number_of_samples", n, 200, unsigned(kMaxSamples));
}

}  // namespace

Ping360Head::Ping360Head(const sonar::FlsConfig& beam, double dbMin, double dbMax)
    : beam_(beam), dbMin_(dbMin), dbMax_(dbMax) {
    if (!(beam.soundSpeed > 0.0) || !std::isfinite(beam.soundSpeed))
        throw std::invalid_argument("ping360: sound speed must be positive and finite (got " +
                                    std::to_string(beam.soundSpeed) + ")");
    if (!(dbMax > dbMin))
        throw std::invalid_argument("ping360: db_max must exceed db_min (got " + std::to_string(dbMin) + ", " +
                                    std::to_string(dbMax) + ")");
}

Reaction Ping360Head::receive(std::string_view bytes) {
    Reaction all;
    const auto breakIfAutobaud = [this] {
        if (parser_.counters().autobaudRuns == autobaudRuns_) return;
        autobaudRuns_ = parser_.counters().autobaudRuns;
        onBreak();
    };
    parser_.feed(bytes.data(), bytes.size());
    while (auto message = parser_.next()) {
        breakIfAutobaud();
        Reaction r = handle(*message);
        for (auto& m : r.messages) all.messages.push_back(std::move(m));
        if (r.ping) all.ping = std::move(r.ping);
    }
    breakIfAutobaud();
    if (!pending_) all.ping.reset();  // ordered, then cancelled by a break or a later message
    return all;
}

Reaction Ping360Head::handle(const Message& m) {
    try {
        return handleOrNack(m);
    } catch (const std::invalid_argument& e) {  // LayoutError or Refusal
        return {{nack(m.id, e.what())}, std::nullopt};
    }
}

Reaction Ping360Head::handleOrNack(const Message& m) {
    switch (m.id) {
        case id::GeneralRequest: {
            const auto r = GeneralRequest::decode(m.payload);
            switch (r.requestedId) {
                case id::ProtocolVersion:
                    return {{reply(id::ProtocolVersion, ProtocolVersion{1, 0, 0}.encode())}, {}};
                case id::DeviceInformation: {
                    const DeviceInformation info{kDeviceTypePing360, kDeviceRevision, kFirmwareMajor, kFirmwareMinor,
                                                 kFirmwarePatch};
                    return {{reply(id::DeviceInformation, info.encode())}, {}};
                }
                // brping's initialize() asks for this before any ping.
                case id::DeviceData:
                    return {{deviceData(settings_, {})}, {}};
                default:
                    throw Refusal("general_request: cannot send message id " + std::to_string(r.requestedId));
            }
        }
        case id::Transducer: {
            const auto t = Transducer::decode(m.payload);
            checkCommon("transducer", t.mode, t.gainSetting, t.transmitDuration, t.samplePeriod, t.transmitFrequency,
                        t.numberOfSamples);
            checkRange("transducer", "angle", t.angle, 0, kGradiansPerTurn - 1);
            checkRange("transducer", "transmit", t.transmit, 0, 1);
            // The host has taken over: a sweep stops, an unanswered ping is superseded.
            sweep_.reset();
            pending_.reset();
            settings_ = Settings{t.gainSetting,       t.angle,          t.transmitDuration, t.samplePeriod,
                                 t.transmitFrequency, t.numberOfSamples};
            if (t.transmit == 0) return {{deviceData(settings_, {})}, {}};
            pending_ = Pending{settings_, false};
            return {{}, order(0.0)};
        }
        case id::AutoTransmit: {
            const auto a = AutoTransmit::decode(m.payload);
            checkCommon("auto_transmit", a.mode, a.gainSetting, a.transmitDuration, a.samplePeriod, a.transmitFrequency,
                        a.numberOfSamples);
            checkRange("auto_transmit", "start_angle", a.startAngle, 0, kGradiansPerTurn - 1);
            checkRange("auto_transmit", "stop_angle", a.stopAngle, 0, kGradiansPerTurn - 1);
            checkRange("auto_transmit", "num_steps", a.numSteps, 1, 10);
            checkRange("auto_transmit", "delay", a.delay, 0, 100);
            settings_ = Settings{a.gainSetting,  a.startAngle,        a.transmitDuration,
                                 a.samplePeriod, a.transmitFrequency, a.numberOfSamples};
            sweep_ = Sweep{a.startAngle, a.stopAngle, a.numSteps, a.delay, +1};
            pending_ = Pending{settings_, true};
            // The device answers with the stream itself, from the first ping on.
            return {{}, order(0.0)};
        }
        case id::MotorOff:
            MotorOff::decode(m.payload);
            stopAuto();
            return {{reply(id::Ack, Ack{id::MotorOff}.encode())}, {}};
        case id::Reset:
            Reset::decode(m.payload);
            // A reboot: boot settings, nothing pending, and no reply. The
            // device id lives in flash and survives.
            settings_ = Settings{};
            sweep_.reset();
            pending_.reset();
            return {};
        case id::SetDeviceId: {
            const auto s = SetDeviceId::decode(m.payload);
            checkRange("set_device_id", "id", s.deviceId, 1, 254);
            deviceId_ = s.deviceId;
            return {{reply(id::Ack, Ack{id::SetDeviceId}.encode())}, {}};
        }
        case id::Ack:
        case id::Nack:
        case id::AsciiText:
        case id::DeviceInformation:
        case id::ProtocolVersion:
        case id::DeviceData:
        case id::AutoDeviceData:
            throw Refusal("message id " + std::to_string(m.id) + " is sent by the device, not to it");
        default:
            throw Refusal("unknown message id " + std::to_string(m.id));
    }
}

Reaction Ping360Head::onFrame(const sonar::SonarFrame& frame) {
    if (!pending_) return {};
    const Pending done = *pending_;
    pending_.reset();
    if (frame.beams() != 1 || frame.bins() != done.settings.numberOfSamples || frame.data.size() != frame.bins())
        throw std::invalid_argument("ping360: the frame has " + std::to_string(frame.beams()) + " beams × " +
                                    std::to_string(frame.bins()) + " bins (" + std::to_string(frame.data.size()) +
                                    " values); the order was 1 × " + std::to_string(done.settings.numberOfSamples));
    const std::string data = sonar::encodeSamples(frame.data, sonar::SampleType::U8, dbMin_, dbMax_);
    if (!done.automatic) return {{deviceData(done.settings, data)}, {}};

    const Settings& s = done.settings;
    AutoDeviceData a;
    a.mode = kMode;
    a.gainSetting = s.gainSetting;
    a.angle = s.angle;
    a.transmitDuration = s.transmitDuration;
    a.samplePeriod = s.samplePeriod;
    a.transmitFrequency = s.transmitFrequency;
    a.startAngle = sweep_->startAngle;
    a.stopAngle = sweep_->stopAngle;
    a.numSteps = sweep_->numSteps;
    a.delay = sweep_->delay;
    a.numberOfSamples = s.numberOfSamples;
    a.data = data;
    settings_.angle = nextAngle();
    pending_ = Pending{settings_, true};
    return {{reply(id::AutoDeviceData, a.encode())}, order(sweep_->delay * 1e-3)};
}

void Ping360Head::onBreak() { stopAuto(); }

void Ping360Head::stopAuto() {
    sweep_.reset();
    if (pending_ && pending_->automatic) pending_.reset();
}

// Full circle when start == stop or the sector closes the circle (0..399):
// step on, wrapping past 399. Otherwise bounce inside the sector (measured
// clockwise from start_angle to stop_angle, so 350..50 crosses 0), landing
// on each end once before turning back, as ping-viewer documents.
std::uint16_t Ping360Head::nextAngle() {
    Sweep& w = *sweep_;
    const int turn = kGradiansPerTurn;
    const int span = (w.stopAngle - w.startAngle + turn) % turn;
    if (span == 0 || span == turn - 1) return std::uint16_t((settings_.angle + w.numSteps) % turn);
    int offset = (settings_.angle - w.startAngle + turn) % turn + w.direction * w.numSteps;
    if (offset >= span) {
        offset = span;
        w.direction = -1;
    } else if (offset <= 0) {
        offset = 0;
        w.direction = +1;
    }
    return std::uint16_t((w.startAngle + offset) % turn);
}

PingOrder Ping360Head::order(double delay) {
    const Settings& s = settings_;
    // Head angle 0 is forward and angles grow clockwise seen from above,
    // as azimuth does; 200..399 gradians are the port half, (-π, 0).
    const int signedGradians = s.angle > kGradiansPerTurn / 2 ? s.angle - kGradiansPerTurn : s.angle;
    const double azimuth = signedGradians * 2.0 * M_PI / kGradiansPerTurn;
    PingOrder o;
    o.fan = beam_;
    o.fan.bins = s.numberOfSamples;
    o.fan.minRange = 0.0;
    o.fan.maxRange = s.samplePeriod * kTick * s.numberOfSamples * beam_.soundSpeed / 2.0;
    o.fan.frequency = s.transmitFrequency * 1e3;
    o.azimuth = azimuth;
    o.delay = delay;
    return o;
}

std::string Ping360Head::reply(std::uint16_t messageId, const std::string& payload) const {
    return encode(Message{messageId, deviceId_, 0, payload});
}

std::string Ping360Head::nack(std::uint16_t nackedId, const std::string& text) const {
    return reply(id::Nack, Nack{nackedId, text}.encode());
}

std::string Ping360Head::deviceData(const Settings& s, const std::string& data) const {
    const DeviceData d{kMode,          s.gainSetting,       s.angle,           s.transmitDuration,
                       s.samplePeriod, s.transmitFrequency, s.numberOfSamples, data};
    return reply(id::DeviceData, d.encode());
}

}  // namespace sonarsim::heads::ping360
