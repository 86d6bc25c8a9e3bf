// The Ping360 (heads/ping360): a scanning sonar on UDP, serial or a pty,
// which may answer Blue Robotics' discovery.
#include <iostream>
#include <memory>

#include "daemon/config_fields.hpp"
#include "daemon/discovery_responder.hpp"
#include "daemon/head_kinds/kind_support.hpp"
#include "heads/ping360/ping360_head.hpp"
#include "sonar/msis/msis_config.hpp"
#include "sonar/presets.hpp"

namespace sonarsim::daemon {

namespace {

struct Ping360Options : HeadOptions {
    DbWindow window;
    std::string discovery;  // udp://HOST:30303: answer discovery for the head's UDP port; "" = none
};

class Ping360Kind final : public HeadKind {
public:
    const char* type() const override { return "ping360"; }
    const char* label() const override { return "Ping360"; }
    std::vector<std::string> keys() const override { return {"discovery", "db_min", "db_max"}; }
    std::shared_ptr<HeadOptions> defaults() const override { return std::make_shared<Ping360Options>(); }
    void readKey(HeadOptions& options, const std::string& key, const YAML::Node& value,
                 const std::string& field) const override {
        auto& o = dynamic_cast<Ping360Options&>(options);
        if (!o.window.read(key, value, field)) o.discovery = text(value, field);
    }
    void validate(const HeadSpec& spec, const std::string& at, bool allowRemote) const override {
        using Kind = io::Endpoint::Kind;
        checkLines(spec, at, allowRemote, {Kind::Udp, Kind::Serial, Kind::Pty}, "udp://, serial:// or pty://");
        const auto& o = spec.optionsAs<Ping360Options>();
        if (!o.discovery.empty()) checkUdpAddress(o.discovery, false, allowRemote, at + ".discovery");
        o.window.validate(at);
    }
    std::unique_ptr<heads::DeviceHead> make(const HeadSpec& spec) const override {
        const auto& w = spec.optionsAs<Ping360Options>().window;
        return std::make_unique<heads::ping360::Ping360Head>(sonar::beamConfig(sonar::ping360Config()), w.dbMin,
                                                             w.dbMax);
    }
    double turnTime(const HeadSpec&) const override {
        const sonar::MsisConfig ping360 = sonar::ping360Config();  // its motor: motor_step_time a step
        return ping360.motorStepTime / ping360.step;
    }
    void serve(const HeadSpec& spec, HeadServing& at) const override {
        const std::string& url = spec.optionsAs<Ping360Options>().discovery;
        if (url.empty()) return;
        const io::Endpoint endpoint = io::parseEndpoint(url);
        at.listeners.push_back(io::listen(at.io, endpoint, [host = endpoint.host](std::unique_ptr<io::ByteChannel> c) {
            std::make_shared<DiscoveryResponder>(std::move(c), host)->start();
        }));
        std::cout << "head '" << spec.name << "' answers discovery on " << at.listeners.back()->address() << "\n";
    }
};

}  // namespace

const HeadKind& ping360Kind() {
    static const Ping360Kind kind;
    return kind;
}

}  // namespace sonarsim::daemon
