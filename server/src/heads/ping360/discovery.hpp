// The Ping360 Ethernet discovery: a host broadcasts the datagram "Discovery"
// to UDP port 30303 and each Ping360 answers with four CRLF-ended lines
// (docs/wire-formats.md §1.4). Pure.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace sonarsim::heads::ping360 {

inline constexpr unsigned short kDiscoveryPort = 30303;

// The answer to `datagram`, or nothing if it is not a discovery request.
// `ipv4` is the address the head serves on ("127.0.0.1"); the answer writes
// its octets as three digits each, as the device does ("127.000.000.001").
std::optional<std::string> discoveryReply(std::string_view datagram, const std::string& ipv4);

}  // namespace sonarsim::heads::ping360
