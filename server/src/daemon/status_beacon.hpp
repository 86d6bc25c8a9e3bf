// Sends one datagram to one UDP address at a fixed period, for as long as
// the daemon runs: a device's "I am here" (the Oculus status message).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <asio.hpp>

#include "io/byte_channel.hpp"

namespace sonarsim::daemon {

class StatusBeacon {
public:
    StatusBeacon(asio::io_context& io, std::unique_ptr<io::ByteChannel> channel, std::string datagram,
                 std::chrono::milliseconds period);

private:
    void send();

    std::unique_ptr<io::ByteChannel> channel_;
    std::string datagram_;
    std::chrono::milliseconds period_;
    asio::steady_timer timer_;
};

}  // namespace sonarsim::daemon
