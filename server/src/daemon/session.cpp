#include "daemon/session.hpp"

#include <algorithm>
#include <iostream>

#include "daemon/server.hpp"

namespace sonarsim::daemon {

Session::Session(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, Server& server, int queueDepth)
    : id_(id),
      server_(server),
      queueDepth_(std::size_t(queueDepth)),
      driver_(std::move(channel), server.io(),
              {[this](const char* data, std::size_t size) { onBytes(data, size); },
               // Whoever opens the line next has not shown the token.
               [this] { authorized = false; },
               // A client that only half-closed still gets the replies it is owed.
               [this] { closeAfterFlush(std::chrono::seconds(30)); },
               [this](const io::ChannelDriver::Outgoing& m, bool ok) { written(m, ok); },
               [this] { return pingsInFlight == 0 && configsInFlight == 0; }, [this] { server_.remove(id_); }}) {}

void Session::start() { driver_.start(shared_from_this()); }

void Session::onBytes(const char* data, std::size_t size) {
    const bool line = driver_.isLine();
    if (line)
        lineDecoder_.feed(data, size);
    else
        streamDecoder_.feed(data, size);
    while (driver_.open()) {
        std::optional<std::string> payload;
        try {
            payload = line ? lineDecoder_.next() : streamDecoder_.next();
        } catch (const protocol::ProtocolError& e) {
            sendError(0, e.code(), e.what());
            // A byte stream cannot find the next frame; a COBS line can.
            if (e.losesSync()) closeAfterFlush();
            continue;
        }
        if (!payload) return;
        v1::Envelope message;
        try {
            message = protocol::parseEnvelope(*payload);
        } catch (const protocol::ProtocolError& e) {
            sendError(0, e.code(), e.what());
            continue;
        }
        server_.handle(*this, message);
    }
}

void Session::send(const v1::Envelope& message) {
    enqueue(std::make_shared<const std::string>(protocol::encodeFrame(message)), 0);
}

void Session::sendError(std::uint64_t requestId, v1::ErrorCode code, const std::string& text) {
    ++counters_.errors;
    v1::Envelope e;
    e.set_request_id(requestId);
    e.mutable_error()->set_code(code);
    e.mutable_error()->set_text(text);
    send(e);
}

void Session::sendFrame(std::shared_ptr<const std::string> frame, bool stream) {
    enqueue(std::move(frame), kSonarFrame | (stream ? kStream : 0));
}

void Session::enqueue(std::shared_ptr<const std::string> frame, std::uint8_t tag) {
    const bool stream = tag & kStream;
    if (!driver_.takesReplies()) return;
    if (stream && !driver_.open()) return;  // a closing session takes replies only
    if (driver_.isLine()) {
        std::string encoded = protocol::cobsEncode(*frame);
        encoded.push_back('\0');
        frame = std::make_shared<const std::string>(std::move(encoded));
    }
    if (stream) {
        // Drop policy: keep the newest frames; the oldest queued stream frame
        // (not one already being written) goes first.
        const auto isStream = [](const io::ChannelDriver::Outgoing& m) { return (m.tag & kStream) != 0; };
        if (driver_.unsent(isStream) >= queueDepth_ && driver_.dropOldestUnsent(isStream)) {
            ++counters_.framesDropped;
            server_.countDrop();
        }
    } else {
        if (replyBytes_ + frame->size() > kMaxReplyBytes) {
            std::cerr << "sonarsimd: " << peer() << " leaves " << replyBytes_
                      << " bytes of replies unread; closing it\n";
            return driver_.end();
        }
        replyBytes_ += frame->size();
    }
    driver_.send({std::move(frame), tag});
}

void Session::written(const io::ChannelDriver::Outgoing& m, bool ok) {
    if (!(m.tag & kStream)) replyBytes_ -= m.bytes->size();
    if (!ok) return;
    counters_.bytesSent += m.bytes->size();
    if (m.tag & kSonarFrame) ++counters_.framesSent;
}

void Session::closeAfterFlush(std::chrono::seconds deadline) { driver_.closeAfterFlush(deadline); }

void Session::stop(std::chrono::seconds deadline) {
    driver_.dropUnsent([](const io::ChannelDriver::Outgoing& m) { return (m.tag & kStream) != 0; });
    closeAfterFlush(deadline);
}

}  // namespace sonarsim::daemon
