// A Ping360 on one line (pty or serial port): bytes in through the Ping
// protocol parser to the head's state machine, its replies out, its pings to
// the render thread and their frames back, all on the io_context's thread.
#pragma once

#include <array>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>

#include "heads/ping360/ping360_head.hpp"
#include "io/byte_channel.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::daemon {

// How long a real head takes. All zero: as fast as it renders.
struct HeadTiming {
    double motorStepTime = 0.0;  // s a gradian the head turns before a ping
    bool echo = false;           // a reply waits for the echo: 2 · range / c after the ping
    double lineRate = 0.0;       // bytes/s a line carries (10 bits a byte, 8N1); 0 = unpaced
};

class HeadSession : public std::enable_shared_from_this<HeadSession> {
public:
    // Asks the render thread for one ping of this head: (session, order number, beam, azimuth).
    using PingRequester = std::function<void(std::uint64_t, std::uint64_t, const sonar::FlsConfig&, double)>;

    HeadSession(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, heads::ping360::Ping360Head head,
                sonar::FlsConfig beam, HeadTiming timing, PingRequester requestPing, asio::io_context& io);
    void start();
    std::uint64_t id() const { return id_; }
    // The frame of order number `order`; older orders were replaced, so their frames are dropped.
    void onFrame(const sonar::SonarFrame& frame, std::uint64_t order);
    void onRenderFailed(const std::string& why);

private:
    void read();
    void act(heads::ping360::Reaction reaction);
    void order(const heads::ping360::PingOrder& order);
    void send(std::string bytes);
    void write();

    std::uint64_t id_;
    std::unique_ptr<io::ByteChannel> channel_;
    heads::ping360::Ping360Head head_;
    sonar::FlsConfig beam_;  // the head's beam; samples and range come with each order
    HeadTiming timing_;
    PingRequester requestPing_;
    double azimuth_ = 0.0;  // rad, where the head points now
    std::uint64_t orders_ = 0;  // pings ordered; the last is the one the head waits for
    bool lineLost_ = false;  // the other end has closed the line
    std::chrono::steady_clock::time_point replyAt_{};  // the echo of the ping in flight is back
    std::chrono::steady_clock::time_point lineFree_{};  // the line has carried what was sent
    heads::ping360::Parser parser_;
    std::uint64_t autobaudRuns_ = 0;
    std::array<char, 4096> readBuffer_{};
    std::deque<std::string> queue_;  // whole Ping frames; the front is being written while writing_
    bool writing_ = false;
    asio::steady_timer retry_;  // a line's pause after a read error
    asio::steady_timer delay_;  // auto_transmit's delay and the motor, before a ping
    asio::steady_timer echo_;   // the echo's return, before a reply
    asio::steady_timer pace_;   // the line's rate, between frames
};

}  // namespace sonarsim::daemon
