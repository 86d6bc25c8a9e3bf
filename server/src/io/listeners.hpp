// Opens each endpoint and hands every new byte channel to the daemon: one
// per TCP connection, one for the life of a serial port or pseudo-terminal.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <asio.hpp>

#include "io/byte_channel.hpp"
#include "io/endpoint.hpp"

namespace sonarsim::io {

class TransportError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using ChannelHandler = std::function<void(std::unique_ptr<ByteChannel>)>;

class Listener {
public:
    virtual ~Listener() = default;
    // Where it is reachable: the TCP port picked for port 0, the pty's name.
    virtual std::string address() const = 0;
};

enum class PtyHangups {
    Hidden,    // the daemon holds the terminal open: reads wait while no client has it
    Reported,  // reads fail while no client has it open, so a reopen shows (a serial break)
};

// Throws TransportError naming the endpoint and the reason.
std::unique_ptr<Listener> listen(asio::io_context& io, const Endpoint& endpoint, ChannelHandler onChannel,
                                 PtyHangups hangups = PtyHangups::Hidden);

// A channel whose writes go to the UDP address `endpoint` names, from an
// ephemeral port. Throws TransportError naming the endpoint and the reason.
std::unique_ptr<ByteChannel> openUdpSender(asio::io_context& io, const Endpoint& endpoint);

}  // namespace sonarsim::io
