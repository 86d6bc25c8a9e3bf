// A Ping360 on one line (pty or serial port): bytes in through the Ping
// protocol parser to the head's state machine, its replies out, its pings to
// the render thread and their frames back, all on the io_context's thread.
#pragma once

#include <array>
#include <functional>
#include <memory>

#include "heads/ping360/ping360_head.hpp"
#include "io/byte_channel.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::daemon {

class HeadSession : public std::enable_shared_from_this<HeadSession> {
public:
    // Asks the render thread for one ping of this head: (session, beam, azimuth).
    using PingRequester = std::function<void(std::uint64_t, const sonar::FlsConfig&, double)>;

    HeadSession(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, heads::ping360::Ping360Head head,
                sonar::FlsConfig beam, PingRequester requestPing, asio::io_context& io);
    void start();
    std::uint64_t id() const { return id_; }
    void onFrame(const sonar::SonarFrame& frame);
    void onRenderFailed(const std::string& why);

private:
    void read();
    void act(heads::ping360::Reaction reaction);
    void send(std::string bytes);
    void write();

    std::uint64_t id_;
    std::unique_ptr<io::ByteChannel> channel_;
    heads::ping360::Ping360Head head_;
    sonar::FlsConfig beam_;  // the head's beam; samples and range come with each order
    PingRequester requestPing_;
    heads::ping360::Parser parser_;
    std::uint64_t autobaudRuns_ = 0;
    std::array<char, 4096> readBuffer_{};
    std::string queued_, writing_;
    asio::steady_timer retry_;  // a line's pause after a read error
    asio::steady_timer delay_;  // auto_transmit's delay between pings
};

}  // namespace sonarsim::daemon
