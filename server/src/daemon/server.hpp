// The daemon's hub on the io_context's thread: its sessions, the sonars'
// configs, subscriptions and stats. It answers each native message and
// hands rendering to the RenderThread.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include <asio.hpp>

#include "daemon/head_session.hpp"
#include "daemon/render_thread.hpp"
#include "daemon/run_config.hpp"
#include "daemon/session.hpp"
#include "io/byte_channel.hpp"

namespace sonarsim::daemon {

class Server {
public:
    // At most this many lockstep pings queued per client; more are BUSY.
    static constexpr int kMaxPingsInFlight = 8;
    // Slower subscriptions are refused: their periods overflow the clock.
    static constexpr double kMinRate = 1e-3;  // Hz

    Server(asio::io_context& io, const RunConfig& config, std::string glRenderer);
    void attach(RenderThread& renderer) { renderer_ = &renderer; }

    asio::io_context& io() { return io_; }
    void accept(std::unique_ptr<io::ByteChannel> channel);
    // A line for heads[head] of the config; `paced`: a pty, which a real line's rate must slow.
    void acceptHead(std::unique_ptr<io::ByteChannel> channel, std::size_t head, bool paced);
    void handle(Session& session, const v1::Envelope& message);
    void deliver(Delivery delivery);
    void remove(std::uint64_t session);
    void countDrop() { ++framesDropped_; }
    // Shutdown: every session and head stops (Session::stop,
    // HeadSession::stop); connections() falls to 0 as each has its frame or
    // message in flight and closes.
    void stop(std::chrono::seconds deadline);
    // TCP connections open: clients' and heads'.
    std::size_t connections() const;
    // Who last connected to heads[head] over TCP and is still there
    // (ByteChannel::peer), or "".
    std::string headClient(std::size_t head) const;

private:
    struct SonarState {
        SonarSpec spec;         // as requested, ahead of the render thread
        int configsQueued = 0;  // changes the render thread has yet to apply
        std::uint64_t pings = 0;
        v1::StageTimes last, sum;
    };

    // The sonar a message names; "" is the first. Null after an Error.
    std::optional<std::size_t> sonarNamed(Session& session, std::uint64_t requestId, const std::string& name);
    void updateDemand(std::size_t sonar);
    // Hello.token: a match lets the session control; a wrong one closes a
    // connection, and makes a line wait (wrongTokenPause) before its next.
    bool checkToken(Session& session, std::uint64_t requestId, const std::string& token);
    v1::Envelope serverInfo() const;
    v1::Envelope stats() const;
    void streamFrame(const Delivery& d);

    asio::io_context& io_;
    const RunConfig& config_;
    std::string glRenderer_;
    RenderThread* renderer_ = nullptr;
    std::vector<SonarState> sonars_;
    std::map<std::uint64_t, std::shared_ptr<Session>> sessions_;
    struct HeadLine {
        std::size_t head;  // in config_.heads
        std::shared_ptr<HeadSession> session;
    };
    std::map<std::uint64_t, HeadLine> heads_;  // by session id, so the newest last
    bool stopping_ = false;                    // stop() was called: new channels are closed at once
    std::uint64_t nextSession_ = 1, accepted_ = 0, framesDropped_ = 0;  // accepted_: connections ever, for Stats
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace sonarsim::daemon
