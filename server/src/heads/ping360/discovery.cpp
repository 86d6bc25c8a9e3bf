#include "heads/ping360/discovery.hpp"

#include <cstdio>

#include "heads/ipv4.hpp"

namespace sonarsim::heads::ping360 {

std::optional<std::string> discoveryReply(std::string_view datagram, const std::string& ipv4) {
    if (datagram != "Discovery") return std::nullopt;
    char padded[16] = "000.000.000.000";
    if (const auto a = parseIpv4(ipv4))
        std::snprintf(padded, sizeof padded, "%03u.%03u.%03u.%03u", unsigned((*a)[0]), unsigned((*a)[1]),
                      unsigned((*a)[2]), unsigned((*a)[3]));
    // The MAC address is the reference's example: a simulator has none.
    return std::string("SONAR PING360\r\nBlue Robotics\r\nMAC Address:- DE-AD-BE-EF-12-34\r\nIP Address:- ") + padded +
           "\r\n";
}

}  // namespace sonarsim::heads::ping360
