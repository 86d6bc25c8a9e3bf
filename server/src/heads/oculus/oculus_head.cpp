#include "heads/oculus/oculus_head.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "acoustics/decibels.hpp"
#include "acoustics/echo_model.hpp"
#include "acoustics/propagation.hpp"
#include "acoustics/sound_speed.hpp"
#include "heads/refusal.hpp"
#include "sonar/sample_encoding.hpp"

namespace sonarsim::heads::oculus {

namespace {

// A fire the device would not take; the head ignores it.
[[noreturn]] void refuse(const std::string& field, double got) {
    throw Refusal("simple_fire: " + field + " " + std::to_string(got) + " is refused");
}

int rowsFor(double range) {
    return std::clamp(int(std::lround(range / OculusHead::kRangeStep)), 1, OculusHead::kMaxRanges);
}

// G_r of each row: the echo model's time-varied gain at the row centre plus
// the user gain (acoustics/echo_model.cpp applies exactly these).
std::vector<float> rowGainsOf(const sonar::FlsConfig& fan) {
    acoustics::EchoGeometry g;
    g.frequency = fan.frequency;
    g.soundSpeed = fan.soundSpeed;
    const double alpha = acoustics::EchoModel(fan.acoustics, g).alphaDbPerMetre();
    std::vector<float> gains;
    for (int k = 0; k < fan.bins; ++k) {
        const double r = fan.minRange + (k + 0.5) * fan.binLength();
        gains.push_back(float(acoustics::dbToPowerRatio(acoustics::tvgDb(fan.acoustics.tvg, r, alpha) + fan.gainDb)));
    }
    return gains;
}

}  // namespace

bool OculusHead::Demand::operator==(const Demand& o) const {
    return mode == o.mode && rate == o.rate && beams == o.beams && range == o.range && gainPercent == o.gainPercent &&
           soundSpeed == o.soundSpeed && salinity == o.salinity;
}

OculusHead::OculusHead(Model model) : model_(model) {}

Reaction OculusHead::receive(std::string_view bytes) {
    Reaction all;
    parser_.feed(bytes.data(), bytes.size());
    while (auto message = parser_.next()) {
        const std::uint16_t msgId = Header::decode(*message).msgId;
        if (!isKnownMessage(msgId)) {
            // No Oculus message: a sync in junk. What it claimed is searched again.
            parser_.rejectLast();
            continue;
        }
        if (msgId != id::SimpleFire) {
            ++ignored_;
            continue;
        }
        try {
            const auto order = handle(SimpleFire::decode(*message));
            if (order) all.ping = order;
        } catch (const std::invalid_argument&) {  // LayoutError, Refusal, ConfigError
            // With no checksum, a refused fire is most likely a truncated one
            // that took the next message's bytes: those are searched again.
            ++refused_;
            parser_.rejectLast();
        }
        if (!ping_) all.ping.reset();  // standby after an earlier fire of this read
    }
    return all;
}

std::optional<PingOrder> OculusHead::handle(const SimpleFire& fire) {
    if (fire.settings.pingRate > ping_rate::Standby) refuse("pingRate", fire.settings.pingRate);
    if (fire.settings.pingRate == ping_rate::Standby) {
        ping_.reset();
        return std::nullopt;
    }
    Ping next = plan(fire);
    if (ping_ && ping_->demand == next.demand) {
        // The same pings: only what each answer says changes.
        ping_->version = next.version;
        ping_->host = next.host;
        ping_->applied = next.applied;
        return std::nullopt;
    }
    ping_ = std::move(next);
    return ping_->order;
}

OculusHead::Ping OculusHead::plan(const SimpleFire& fire) const {
    const FireSettings& s = fire.settings;
    if (s.masterMode != kLowFrequency && s.masterMode != kHighFrequency) refuse("masterMode", s.masterMode);
    sonar::FlsConfig fan = modeFan(model_, s.masterMode);
    const double longest = fan.maxRange;

    FireSettings applied = s;
    double range;
    if (s.flags & flag::RangeInMetres) {
        if (!(s.range > 0.0 && s.range <= sonar::FlsLimits::kMaxRange)) refuse("range (m)", s.range);
        range = std::clamp(s.range, kMinRange, longest);
        applied.range = range;
    } else {
        if (!(s.range > 0.0 && s.range <= 100.0)) refuse("range (%)", s.range);
        range = std::max(kMinRange, longest * s.range / 100.0);
        applied.range = range / longest * 100.0;
    }
    if (!(s.gainPercent >= 0.0 && s.gainPercent <= 100.0)) refuse("gainPercent", s.gainPercent);
    fan.acoustics.water.salinity = s.salinity;
    if (!(s.salinity >= 0.0 && s.salinity <= 45.0)) refuse("salinity", s.salinity);
    const double c = s.speedOfSound == 0.0 ? acoustics::mackenzieSoundSpeed(fan.acoustics.water) : s.speedOfSound;
    if (!(c >= acoustics::kMinSoundSpeed && c <= acoustics::kMaxSoundSpeed)) refuse("speedOfSound", s.speedOfSound);

    fan.beams = s.flags & flag::Beams512 ? 512 : 256;
    fan.minRange = 0.0;
    fan.maxRange = range;
    fan.bins = rowsFor(range);
    fan.soundSpeed = c;
    fan.gainDb = kGainDbPerPercent * (s.gainPercent - 50.0);
    sonar::validate(fan);

    Ping p;
    p.version = fire.version();
    p.host = fire.head.srcDeviceId;
    p.applied = applied;
    p.demand = Demand{s.masterMode, s.pingRate, fan.beams, range, s.gainPercent, c, s.salinity};
    p.order.fan = fan;
    p.order.interval = std::max(1.0 / kPingRateHz[s.pingRate], 2.0 * range / c);
    p.rowGains = rowGainsOf(fan);
    return p;
}

Reaction OculusHead::onFrame(const sonar::SonarFrame& frame) {
    if (!ping_) return {};
    const sonar::FlsConfig& fan = ping_->order.fan;
    if (frame.beams() != std::size_t(fan.beams) || frame.bins() != std::size_t(fan.bins) ||
        frame.data.size() != frame.beams() * frame.bins())
        throw std::invalid_argument("oculus: the frame has " + std::to_string(frame.beams()) + " beams × " +
                                    std::to_string(frame.bins()) + " bins (" + std::to_string(frame.data.size()) +
                                    " values); the order was " + std::to_string(fan.beams) + " × " +
                                    std::to_string(fan.bins));
    Reaction r{{answer(*ping_, frame)}, ping_->order};
    ++pingId_;
    clock_ += ping_->order.interval;
    return r;
}

std::string OculusHead::answer(const Ping& p, const sonar::SonarFrame& frame) const {
    const sonar::FlsConfig& fan = p.order.fan;
    const bool wide = (p.applied.flags & flag::Data16Bit) != 0;
    SimplePingResult m;
    m.version = p.version;
    m.head.srcDeviceId = kDeviceId;
    m.head.dstDeviceId = p.host;
    m.fire = p.applied;
    m.pingId = pingId_;
    m.frequency = fan.frequency;
    m.temperature = fan.acoustics.water.temperature;
    m.speedOfSoundUsed = fan.soundSpeed;
    m.pingStartTime = p.version == Version::V2 ? clock_ : clock_ * 1e3;
    m.dataSize = wide ? 1 : 0;
    m.rangeResolution = fan.binLength();
    m.nRanges = std::uint16_t(fan.bins);
    m.nBeams = std::uint16_t(fan.beams);
    for (const float azimuth : frame.beamAzimuths)
        m.bearings.push_back(std::int16_t(std::lround(rad2deg(double(azimuth)) * 100.0)));
    // Beam-major energy to rows of beams, nearest row first: the codes are
    // turned, 1 or 2 bytes each, not the floats.
    const std::size_t beams = frame.beams(), bins = frame.bins();
    const std::string codes =
        sonar::encodeSamples(frame.data, wide ? sonar::SampleType::U16 : sonar::SampleType::U8, fan.dbMin, fan.dbMax);
    m.samples.resize(codes.size());
    // A loop for each code size, so that each copy is a load and a store, not a call.
    const auto turn = [&](auto code) {
        for (std::size_t b = 0; b < beams; ++b)
            for (std::size_t k = 0; k < bins; ++k)
                std::memcpy(&m.samples[(k * beams + b) * sizeof code], &codes[(b * bins + k) * sizeof code],
                            sizeof code);
    };
    if (wide)
        turn(std::uint16_t{});
    else
        turn(std::uint8_t{});
    if (p.applied.flags & flag::SendGain) m.rowGains = p.rowGains;
    return m.encode();
}

}  // namespace sonarsim::heads::oculus
