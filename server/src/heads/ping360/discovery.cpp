#include "heads/ping360/discovery.hpp"

#include <cstdio>

namespace sonarsim::heads::ping360 {

std::optional<std::string> discoveryReply(std::string_view datagram, const std::string& ipv4) {
    if (datagram != "Discovery") return std::nullopt;
    unsigned a = 0, b = 0, c = 0, d = 0;
    char padded[16] = "000.000.000.000";
    if (std::sscanf(ipv4.c_str(), "%u.%u.%u.%u", &a, &b, &c, &d) == 4 && a < 256 && b < 256 && c < 256 && d < 256)
        std::snprintf(padded, sizeof padded, "%03u.%03u.%03u.%03u", a, b, c, d);
    // The MAC address is the reference's example: a simulator has none.
    return std::string("SONAR PING360\r\nBlue Robotics\r\nMAC Address:- DE-AD-BE-EF-12-34\r\nIP Address:- ") + padded +
           "\r\n";
}

}  // namespace sonarsim::heads::ping360
