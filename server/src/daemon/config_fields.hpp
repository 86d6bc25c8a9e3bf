// Reading and checking config values, for every reader of the config: the
// run config's and each head kind's. Each throws sonar::ConfigError naming
// the field at fault.
#pragma once

#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "io/endpoint.hpp"
#include "sonar/field_table.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::daemon {

template <typename T>
T scalar(const YAML::Node& node, const std::string& field) {
    try {
        return node.as<T>();
    } catch (const YAML::Exception&) {
        throw sonar::ConfigError(field + ": expected a " + (std::is_integral_v<T> ? "whole number" : "number") +
                                 ", got '" + YAML::Dump(node) + "'");
    }
}

std::string text(const YAML::Node& node, const std::string& field);

io::Endpoint endpointAt(const std::string& url, const std::string& field);

// Listening or sending beyond the loopback must be asked for (--allow-remote).
void checkReach(const io::Endpoint& endpoint, const std::string& url, bool allowRemote, const std::string& field);

// A UDP address the daemon sends to (`needsPort`) or answers on.
void checkUdpAddress(const std::string& url, bool needsPort, bool allowRemote, const std::string& field);

// `value` into `spec` by the row `field`; a refusal names `at` (the key's
// path, or the flag) in place of the bare key.
void setField(const sonar::Field& field, sonar::SonarSpec& spec, const sonar::FieldValue& value, const std::string& at);

}  // namespace sonarsim::daemon
