#include "daemon/session.hpp"

#include <algorithm>
#include <iostream>

#include "daemon/server.hpp"

namespace sonarsim::daemon {

Session::Session(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, Server& server, int queueDepth)
    : id_(id),
      channel_(std::move(channel)),
      server_(server),
      queueDepth_(std::size_t(queueDepth)),
      retry_(server.io()),
      deadline_(server.io()) {}

void Session::start() { read(); }

void Session::read() {
    if (state_ == State::Ended || readDone_) return;
    auto self = shared_from_this();
    channel_->asyncReadSome(asio::buffer(readBuffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (state_ == State::Ended) return;
        if (ec) {
            if (channel_->isLine()) {
                // A line stays: wait for its other end to come back. Whoever
                // opens it next has not shown the token.
                authorized = false;
                retry_.expires_after(std::chrono::milliseconds(100));
                retry_.async_wait([this, self](const std::error_code& e) {
                    if (!e) read();
                });
                return;
            }
            readDone_ = true;
            // A client that only half-closed still gets the replies it is owed.
            if (ec == asio::error::eof && state_ == State::Open) return closeAfterFlush(std::chrono::seconds(30));
            if (ec == asio::error::eof && state_ == State::Flushing) return;  // finishIfFlushed ends it
            return end();
        }
        if (state_ == State::Open) onBytes(readBuffer_.data(), n);  // later input is discarded
        read();
    });
}

void Session::onBytes(const char* data, std::size_t size) {
    const bool line = channel_->isLine();
    if (line)
        lineDecoder_.feed(data, size);
    else
        streamDecoder_.feed(data, size);
    while (state_ == State::Open) {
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
    enqueue(std::make_shared<const std::string>(protocol::encodeFrame(message)), false, false);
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
    enqueue(std::move(frame), stream, true);
}

void Session::enqueue(std::shared_ptr<const std::string> frame, bool stream, bool sonarFrame) {
    if (state_ == State::Ended || state_ == State::Draining) return;
    if (stream && state_ != State::Open) return;  // a closing session takes replies only
    if (channel_->isLine()) {
        std::string encoded = protocol::cobsEncode(*frame);
        encoded.push_back('\0');
        frame = std::make_shared<const std::string>(std::move(encoded));
    }
    if (stream) {
        // Drop policy: keep the newest frames; the oldest queued stream frame
        // (not one already being written) goes first.
        std::size_t queued = 0;
        for (std::size_t i = writing_ ? 1 : 0; i < queue_.size(); ++i) queued += queue_[i].stream;
        if (queued >= queueDepth_) {
            for (auto it = queue_.begin() + (writing_ ? 1 : 0); it != queue_.end(); ++it) {
                if (it->stream) {
                    queue_.erase(it);
                    ++counters_.framesDropped;
                    server_.countDrop();
                    break;
                }
            }
        }
    } else {
        if (replyBytes_ + frame->size() > kMaxReplyBytes) {
            std::cerr << "sonarsimd: " << peer() << " leaves " << replyBytes_
                      << " bytes of replies unread; closing it\n";
            return end();
        }
        replyBytes_ += frame->size();
    }
    queue_.push_back(Out{std::move(frame), stream, sonarFrame});
    if (!writing_) write();
}

void Session::write() {
    if (state_ == State::Ended) return;
    if (queue_.empty()) {
        writing_ = false;
        return finishIfFlushed();
    }
    writing_ = true;
    auto self = shared_from_this();
    const auto& bytes = queue_.front().bytes;
    channel_->asyncWrite(asio::buffer(*bytes), [this, self](const std::error_code& ec, std::size_t n) {
        if (state_ == State::Ended) return;
        if (ec && !channel_->isLine()) return end();
        const Out done = queue_.front();
        queue_.pop_front();
        if (!done.stream) replyBytes_ -= done.bytes->size();
        if (ec) {
            // Nobody on the line to take it: what is queued is lost, the line stays.
            queue_.clear();
            replyBytes_ = 0;
        } else {
            counters_.bytesSent += n;
            if (done.sonarFrame) ++counters_.framesSent;
        }
        write();
    });
}

void Session::closeAfterFlush(std::chrono::seconds deadline) {
    if (channel_->isLine() || state_ != State::Open) return;
    state_ = State::Flushing;
    auto self = shared_from_this();
    deadline_.expires_after(deadline);
    deadline_.async_wait([this, self](const std::error_code& e) {
        if (!e) end();
    });
    finishIfFlushed();
}

void Session::stop(std::chrono::seconds deadline) {
    const auto unsent = queue_.begin() + (writing_ ? 1 : 0);
    queue_.erase(std::remove_if(unsent, queue_.end(), [](const Out& o) { return o.stream; }), queue_.end());
    closeAfterFlush(deadline);
}

void Session::finishIfFlushed() {
    if (state_ != State::Flushing || writing_ || !queue_.empty() || pingsInFlight > 0 || configsInFlight > 0) return;
    if (readDone_) return end();
    // FIN, then read (and discard) until the peer closes too or the deadline.
    state_ = State::Draining;
    channel_->shutdownSend();
}

void Session::end() {
    if (state_ == State::Ended) return;
    state_ = State::Ended;
    retry_.cancel();
    deadline_.cancel();
    channel_->close();
    server_.remove(id_);
}

}  // namespace sonarsim::daemon
