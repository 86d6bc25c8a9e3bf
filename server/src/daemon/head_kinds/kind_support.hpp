// What several head kinds check or read alike.
#pragma once

#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>

#include "daemon/head_kind.hpp"
#include "io/endpoint.hpp"

namespace sonarsim::daemon {

// Each of the spec's lines is of a kind in `served` ("udp://, serial:// or
// pty://" says which, in messages) and within reach; with `needed`, there is one.
void checkLines(const HeadSpec& spec, const std::string& at, bool allowRemote,
                std::initializer_list<io::Endpoint::Kind> served, const std::string& servedText, bool needed = true);

// The dB window of a head whose samples are 8-bit intensities (the Ping heads).
struct DbWindow {
    double dbMin = -100.0;  // dB at intensity 0
    double dbMax = -20.0;   // dB at intensity 255

    // Takes db_min or db_max; false for another key.
    bool read(const std::string& key, const YAML::Node& value, const std::string& field);
    void validate(const std::string& at) const;
};

}  // namespace sonarsim::daemon
