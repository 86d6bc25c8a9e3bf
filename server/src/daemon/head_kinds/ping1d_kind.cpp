// The Ping1D (heads/ping1d): an echo sounder on UDP, serial or a pty.
#include <memory>

#include "daemon/head_kinds/kind_support.hpp"
#include "heads/ping1d/ping1d_head.hpp"
#include "sonar/presets.hpp"

namespace sonarsim::daemon {

namespace {

struct Ping1DOptions : HeadOptions {
    DbWindow window;
};

class Ping1DKind final : public HeadKind {
public:
    const char* type() const override { return "ping1d"; }
    const char* label() const override { return "Ping1D"; }
    std::vector<std::string> keys() const override { return {"db_min", "db_max"}; }
    std::shared_ptr<HeadOptions> defaults() const override { return std::make_shared<Ping1DOptions>(); }
    void readKey(HeadOptions& options, const std::string& key, const YAML::Node& value,
                 const std::string& field) const override {
        dynamic_cast<Ping1DOptions&>(options).window.read(key, value, field);
    }
    void validate(const HeadSpec& spec, const std::string& at, bool allowRemote) const override {
        using Kind = io::Endpoint::Kind;
        checkLines(spec, at, allowRemote, {Kind::Udp, Kind::Serial, Kind::Pty}, "udp://, serial:// or pty://");
        spec.optionsAs<Ping1DOptions>().window.validate(at);
    }
    std::unique_ptr<heads::DeviceHead> make(const HeadSpec& spec) const override {
        const auto& w = spec.optionsAs<Ping1DOptions>().window;
        return std::make_unique<heads::ping1d::Ping1DHead>(sonar::echoSounderBeam(), w.dbMin, w.dbMax);
    }
};

}  // namespace

const HeadKind& ping1dKind() {
    static const Ping1DKind kind;
    return kind;
}

}  // namespace sonarsim::daemon
