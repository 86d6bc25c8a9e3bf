#include "daemon/config_fields.hpp"

namespace sonarsim::daemon {

using sonar::ConfigError;

std::string text(const YAML::Node& node, const std::string& field) {
    if (!node.IsScalar()) throw ConfigError(field + ": expected a string, got '" + YAML::Dump(node) + "'");
    return node.as<std::string>();
}

io::Endpoint endpointAt(const std::string& url, const std::string& field) {
    try {
        return io::parseEndpoint(url);
    } catch (const std::invalid_argument& e) {
        throw ConfigError(field + ": " + e.what());
    }
}

void checkReach(const io::Endpoint& endpoint, const std::string& url, bool allowRemote, const std::string& field) {
    const bool network = endpoint.kind == io::Endpoint::Kind::Tcp || endpoint.kind == io::Endpoint::Kind::Udp;
    if (network && !io::isLoopback(endpoint.host) && !allowRemote)
        throw ConfigError(field + ": " + url +
                          " is reachable beyond this machine; pass --allow-remote "
                          "(or allow_remote: true) to serve it");
}

void checkUdpAddress(const std::string& url, bool needsPort, bool allowRemote, const std::string& field) {
    const io::Endpoint endpoint = endpointAt(url, field);
    if (endpoint.kind != io::Endpoint::Kind::Udp) throw ConfigError(field + ": " + url + ": expected a udp:// address");
    if (needsPort && endpoint.port == 0) throw ConfigError(field + ": " + url + ": needs a port to send to");
    checkReach(endpoint, url, allowRemote, field);
}

void setField(const sonar::Field& field, sonar::SonarSpec& spec, const sonar::FieldValue& value,
              const std::string& at) {
    try {
        field.set(spec, value);
    } catch (const sonar::ConfigError& e) {
        const std::string what = e.what();
        const std::string own = field.key + ":";
        throw sonar::ConfigError(what.rfind(own, 0) == 0 ? at + what.substr(field.key.size()) : at + ": " + what);
    }
}

}  // namespace sonarsim::daemon
