// Where a transport listens: parsed from the URLs of the config and --listen.
#pragma once

#include <cstdint>
#include <string>

namespace sonarsim::io {

struct Endpoint {
    enum class Kind { Tcp, Udp, Serial, Pty };
    Kind kind = Kind::Tcp;
    std::string host;        // tcp, udp: a numeric IPv4/IPv6 address or localhost
    std::uint16_t port = 0;  // tcp, udp: 0 picks a free port
    std::string path;        // serial: the device; pty: where to link the new terminal
    unsigned baud = 115200;  // serial
};

// tcp://HOST:PORT, tcp://[V6]:PORT, udp://HOST:PORT, serial:///dev/ttyX?baud=N, pty:///PATH.
// Throws std::invalid_argument naming what is wrong.
Endpoint parseEndpoint(const std::string& url);

bool isLoopback(const std::string& host);

std::string toString(const Endpoint& endpoint);

}  // namespace sonarsim::io
