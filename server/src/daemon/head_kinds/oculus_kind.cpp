// The Oculus M750d / M1200d (heads/oculus): served on TCP, found by the
// status datagram it sends once a second.
#include <chrono>
#include <iostream>
#include <memory>

#include "daemon/config_fields.hpp"
#include "daemon/head_kinds/kind_support.hpp"
#include "daemon/server.hpp"
#include "daemon/status_beacon.hpp"
#include "heads/ipv4.hpp"
#include "heads/oculus/oculus_head.hpp"
#include "heads/oculus/oculus_status.hpp"

namespace sonarsim::daemon {

namespace {

struct OculusOptions : HeadOptions {
    std::string model = "m750d";                   // m750d or m1200d
    std::string status = "udp://127.0.0.1:52102";  // where the status datagrams go, once a second; "" = none
};

// The status datagram: the head's TCP host (the loopback for a wildcard
// bind; a real head reports its own address) and the client connected to it.
std::string statusOf(const HeadSpec& spec, const std::string& connected) {
    std::string host = io::parseEndpoint(spec.listen.at(0)).host;
    if (host == "0.0.0.0" || host.find(':') != std::string::npos) host = "127.0.0.1";
    std::string client = connected.empty() ? "" : io::parseEndpoint(connected).host;
    if (!heads::parseIpv4(client)) client.clear();  // IPv6: reported as none
    return heads::oculus::statusDatagram(heads::oculus::parseModel(spec.optionsAs<OculusOptions>().model), host,
                                         client);
}

class OculusKind final : public HeadKind {
public:
    const char* type() const override { return "oculus"; }
    const char* label() const override { return "Oculus"; }
    const char* article() const override { return "an"; }
    std::vector<std::string> keys() const override { return {"model", "status"}; }
    std::shared_ptr<HeadOptions> defaults() const override { return std::make_shared<OculusOptions>(); }
    void readKey(HeadOptions& options, const std::string& key, const YAML::Node& value,
                 const std::string& field) const override {
        auto& o = dynamic_cast<OculusOptions&>(options);
        (key == "model" ? o.model : o.status) = text(value, field);
    }
    std::vector<std::string> defaultListen() const override { return {"tcp://127.0.0.1:52100"}; }
    void validate(const HeadSpec& spec, const std::string& at, bool allowRemote) const override {
        checkLines(spec, at, allowRemote, {io::Endpoint::Kind::Tcp}, "tcp://");
        const auto& o = spec.optionsAs<OculusOptions>();
        if (!o.status.empty()) checkUdpAddress(o.status, true, allowRemote, at + ".status");
        try {
            heads::oculus::parseModel(o.model);
        } catch (const std::invalid_argument& e) {
            throw sonar::ConfigError(at + ".model: " + e.what());
        }
    }
    std::unique_ptr<heads::DeviceHead> make(const HeadSpec& spec) const override {
        return std::make_unique<heads::oculus::OculusHead>(
            heads::oculus::parseModel(spec.optionsAs<OculusOptions>().model));
    }
    std::string describe(const HeadSpec& spec) const override {
        return std::string("Oculus ") +
               heads::oculus::modelName(heads::oculus::parseModel(spec.optionsAs<OculusOptions>().model));
    }
    void serve(const HeadSpec& spec, HeadServing& at) const override {
        const std::string& url = spec.optionsAs<OculusOptions>().status;
        if (url.empty()) return;
        at.keep.push_back(std::make_shared<StatusBeacon>(
            at.io, io::openUdpSender(at.io, io::parseEndpoint(url)),
            [&spec, &server = at.server, h = at.index] { return statusOf(spec, server.headClient(h)); },
            std::chrono::seconds(1)));
        std::cout << at.label << " sends its status to " << url << " every second\n";
    }
};

}  // namespace

const HeadKind& oculusKind() {
    static const OculusKind kind;
    return kind;
}

}  // namespace sonarsim::daemon
