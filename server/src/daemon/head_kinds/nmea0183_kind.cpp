// The NMEA 0183 depth sounder (heads/nmea0183): DBT and DPT on any line,
// and, with send_to, to a UDP address as well.
#include <cmath>
#include <iostream>
#include <memory>

#include "daemon/config_fields.hpp"
#include "daemon/head_kinds/kind_support.hpp"
#include "daemon/server.hpp"
#include "heads/nmea0183/depth_sounder_head.hpp"
#include "heads/nmea0183/nmea_sentences.hpp"
#include "sonar/presets.hpp"

namespace sonarsim::daemon {

namespace {

struct Nmea0183Options : HeadOptions {
    heads::nmea0183::DepthSounderSettings sounder;
    std::string sendTo;  // udp://HOST:PORT the sentences are also sent to (by convention port 10110)
};

class Nmea0183Kind final : public HeadKind {
public:
    const char* type() const override { return "nmea0183"; }
    const char* label() const override { return "NMEA 0183 depth sounder"; }
    std::vector<std::string> keys() const override { return {"send_to", "talker", "offset", "rate", "max_range"}; }
    std::shared_ptr<HeadOptions> defaults() const override { return std::make_shared<Nmea0183Options>(); }
    void readKey(HeadOptions& options, const std::string& key, const YAML::Node& value,
                 const std::string& field) const override {
        auto& o = dynamic_cast<Nmea0183Options&>(options);
        if (key == "send_to")
            o.sendTo = text(value, field);
        else if (key == "talker")
            o.sounder.talker = text(value, field);
        else if (key == "offset")
            o.sounder.offset = scalar<double>(value, field);
        else if (key == "rate")
            o.sounder.rate = scalar<double>(value, field);
        else
            o.sounder.maxRange = scalar<double>(value, field);
    }
    void validate(const HeadSpec& spec, const std::string& at, bool allowRemote) const override {
        using Kind = io::Endpoint::Kind;
        const auto& o = spec.optionsAs<Nmea0183Options>();
        checkLines(spec, at, allowRemote, {Kind::Tcp, Kind::Udp, Kind::Serial, Kind::Pty},
                   "tcp://, udp://, serial:// or pty:// (or send_to)", o.sendTo.empty());
        if (!o.sendTo.empty()) checkUdpAddress(o.sendTo, true, allowRemote, at + ".send_to");
        const auto& s = o.sounder;
        if (!heads::nmea0183::isTalker(s.talker))
            throw sonar::ConfigError(at + ".talker: expected two capital letters (SD: sounder), got '" + s.talker +
                                     "'");
        if (!(std::isfinite(s.offset) && std::abs(s.offset) <= 100.0))
            sonar::failField(at + ".offset", "must be within [-100, 100] m", s.offset);
        if (!(s.rate >= sonar::FlsLimits::kMinPingRate && s.rate <= sonar::FlsLimits::kMaxPingRate))
            sonar::failField(at + ".rate", "must be within [0.001, 1000] Hz", s.rate);
        if (s.maxRange && !(*s.maxRange >= 1.0 && *s.maxRange <= sonar::FlsLimits::kMaxRange))
            sonar::failField(at + ".max_range", "must be within [1, 1000] m", *s.maxRange);
    }
    std::unique_ptr<heads::DeviceHead> make(const HeadSpec& spec) const override {
        return std::make_unique<heads::nmea0183::DepthSounderHead>(sonar::echoSounderBeam(),
                                                                   spec.optionsAs<Nmea0183Options>().sounder);
    }
    void serve(const HeadSpec& spec, HeadServing& at) const override {
        const std::string& url = spec.optionsAs<Nmea0183Options>().sendTo;
        if (url.empty()) return;
        at.server.acceptHead(io::openUdpSender(at.io, io::parseEndpoint(url)), at.index, false);
        std::cout << at.label << " sends to " << url << "\n";
    }
};

}  // namespace

const HeadKind& nmea0183Kind() {
    static const Nmea0183Kind kind;
    return kind;
}

}  // namespace sonarsim::daemon
