// A device head on one line (pty, serial port, UDP socket or TCP
// connection): bytes in to the head, its messages out, its pings to the
// render thread and their frames back, all on the io_context's thread. The
// session adds what a real device takes time for: the motor, the echo and
// the line's rate.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>

#include "heads/device_head.hpp"
#include "io/channel_driver.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::daemon {

// How long a real head takes. All zero: as fast as it renders.
struct HeadTiming {
    double turnTime = 0.0;  // s a radian the head turns before a ping
    bool echo = false;      // a reply waits for the echo: 2 · range / c after the ping
    double lineRate = 0.0;  // bytes/s a line carries (10 bits a byte, 8N1); 0 = unpaced
};

class HeadSession : public std::enable_shared_from_this<HeadSession> {
public:
    // Asks the render thread for one ping of this head: (session, order number, beam, azimuth).
    using PingRequester = std::function<void(std::uint64_t, std::uint64_t, const sonar::FlsConfig&, double)>;

    HeadSession(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, std::unique_ptr<heads::DeviceHead> head,
                HeadTiming timing, PingRequester requestPing, asio::io_context& io);
    void start();
    std::uint64_t id() const { return id_; }
    bool isLine() const { return driver_.isLine(); }
    std::string peer() const { return driver_.channel().peer(); }
    // The daemon is stopping, as a device switched off: no more pings, the
    // message being written is finished and those queued behind it dropped.
    // Then a TCP connection is shut down (FIN, then the peer's, at most
    // `deadline` in all) and closed; a line is left as it is.
    void stop(std::chrono::seconds deadline);
    // The frame of order number `order`; older orders were replaced, so their frames are dropped.
    void onFrame(const sonar::SonarFrame& frame, std::uint64_t order);
    void onRenderFailed(const std::string& why, std::uint64_t order);
    static constexpr double kRetryDelay = 1.0;  // s before a failed ping is tried again
    // Messages waiting for the line past which the next ping waits too, and
    // past which new ones are dropped (a host that does not read).
    static constexpr std::size_t kPingBacklog = 2;
    static constexpr std::size_t kMaxQueued = 256;
    // Called once the line is gone for good (a TCP client left, or stop() is
    // done with it); the session is then inert.
    std::function<void(std::uint64_t)> onClosed;

private:
    void act(heads::Reaction reaction);
    void order(const heads::PingOrder& order);
    void written();

    std::uint64_t id_;
    std::unique_ptr<heads::DeviceHead> head_;
    HeadTiming timing_;
    PingRequester requestPing_;
    asio::io_context& io_;
    double azimuth_ = 0.0;                             // rad, where the head points now
    std::optional<heads::PingOrder> lastOrder_;        // the ping the head waits for
    std::optional<heads::PingOrder> deferred_;         // a ping waiting for the line to catch up
    std::uint64_t orders_ = 0;                         // pings ordered; the last is the one the head waits for
    std::chrono::steady_clock::time_point pingAt_{};   // the last ping went out
    std::chrono::steady_clock::time_point replyAt_{};  // the echo of the ping in flight is back
    std::size_t queued_ = 0;                           // messages queued, the one being written included
    bool stopping_ = false;
    bool dropping_ = false;     // replies are being dropped: said once, until the queue has room again
    asio::steady_timer delay_;  // the head's delay or ping interval, and the motor, before a ping
    io::ChannelDriver driver_;
};

}  // namespace sonarsim::daemon
