// One client of the native protocol on one byte channel: decodes its frames,
// hands its messages to the Server and queues what goes back, all on the
// io_context's thread.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "io/channel_driver.hpp"
#include "sonarsim_protocol/framing.hpp"

namespace sonarsim::daemon {

namespace v1 = ::sonarsim::v1;
class Server;

struct Subscription {
    v1::StreamMode mode = v1::STREAM_MODE_REALTIME;
    double rate = 0.0;  // Hz; 0 = as the sonar pings
    std::chrono::steady_clock::time_point next{};
};

struct SessionCounters {
    std::uint64_t framesSent = 0, framesDropped = 0, bytesSent = 0, errors = 0;
};

class Session : public std::enable_shared_from_this<Session> {
public:
    // Replies that a client leaves unread past this many bytes end its
    // session: stream frames are dropped instead, but replies never are.
    static constexpr std::size_t kMaxReplyBytes = 512u << 20;

    Session(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, Server& server, int queueDepth);
    void start();

    std::uint64_t id() const { return id_; }
    std::string peer() const { return driver_.channel().peer(); }
    bool isLine() const { return driver_.isLine(); }
    const SessionCounters& counters() const { return counters_; }

    void send(const v1::Envelope& message);
    void sendError(std::uint64_t requestId, v1::ErrorCode code, const std::string& text);
    // A whole TCP-framed Envelope; a stream frame may be dropped if the
    // client is behind, a reply never is.
    void sendFrame(std::shared_ptr<const std::string> frame, bool stream);
    // TCP: stops taking requests, sends what is queued and the replies still
    // owed, then closes (cleanly: FIN, then waits for the peer's). At most
    // `deadline` in all. A line has no connection and is never closed.
    void closeAfterFlush(std::chrono::seconds deadline = std::chrono::seconds(2));
    // The daemon is stopping: stream frames not yet begun go, the one being
    // written and the replies owed are sent, then closeAfterFlush(deadline).
    void stop(std::chrono::seconds deadline);

    std::map<std::size_t, Subscription> subscriptions;
    // Replies the render thread owes: lockstep pings, config changes.
    int pingsInFlight = 0;
    int configsInFlight = 0;
    // It has presented the server's token (Hello.token): it may send control messages.
    bool authorized = false;
    // A line cannot be closed on a wrong token: it takes no other until then.
    int wrongTokens = 0;  // in a row
    std::chrono::steady_clock::time_point nextGuess{};

private:
    // What a queued message is (ChannelDriver::Outgoing::tag).
    static constexpr std::uint8_t kStream = 1;      // a stream frame: droppable
    static constexpr std::uint8_t kSonarFrame = 2;  // counted in framesSent
    void enqueue(std::shared_ptr<const std::string> bytes, std::uint8_t tag);
    void onBytes(const char* data, std::size_t size);
    void written(const io::ChannelDriver::Outgoing& message, bool ok);

    std::uint64_t id_;
    Server& server_;
    std::size_t queueDepth_;
    protocol::StreamDecoder streamDecoder_{protocol::kServerMaxPayload};
    protocol::SerialDecoder lineDecoder_{protocol::kServerMaxPayload};
    std::size_t replyBytes_ = 0;  // queued bytes that may not be dropped
    SessionCounters counters_;
    io::ChannelDriver driver_;
};

}  // namespace sonarsim::daemon
