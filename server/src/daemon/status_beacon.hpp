// Sends a datagram to one UDP address at a fixed period, for as long as the
// daemon runs: a device's "I am here" (the Oculus status message). Each is
// made as it is sent, as it tells the state of the moment.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <asio.hpp>

#include "io/byte_channel.hpp"

namespace sonarsim::daemon {

class StatusBeacon {
public:
    StatusBeacon(asio::io_context& io, std::unique_ptr<io::ByteChannel> channel, std::function<std::string()> datagram,
                 std::chrono::milliseconds period);

private:
    void send();

    std::unique_ptr<io::ByteChannel> channel_;
    std::function<std::string()> make_;
    std::string datagram_;  // the one in flight
    std::chrono::milliseconds period_;
    asio::steady_timer timer_;
};

}  // namespace sonarsim::daemon
