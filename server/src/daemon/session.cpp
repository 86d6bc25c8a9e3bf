#include "daemon/session.hpp"

#include <iostream>

#include "daemon/server.hpp"

namespace sonarsim::daemon {

Session::Session(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, Server& server, int queueDepth)
    : id_(id), channel_(std::move(channel)), server_(server), queueDepth_(std::size_t(queueDepth)),
      timer_(server.io()) {}

void Session::start() { read(); }

void Session::read() {
    if (closing_ || ended_) return;
    auto self = shared_from_this();
    channel_->asyncReadSome(asio::buffer(readBuffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (ended_) return;
        if (ec) {
            if (!channel_->isLine()) return end();
            // A line stays: wait for its other end to come back.
            timer_.expires_after(std::chrono::milliseconds(100));
            timer_.async_wait([this, self](const std::error_code& e) {
                if (!e) read();
            });
            return;
        }
        onBytes(readBuffer_.data(), n);
        read();
    });
}

void Session::onBytes(const char* data, std::size_t size) {
    const bool line = channel_->isLine();
    if (line) lineDecoder_.feed(data, size);
    else streamDecoder_.feed(data, size);
    while (!closing_ && !ended_) {
        std::optional<std::string> payload;
        try {
            payload = line ? lineDecoder_.next() : streamDecoder_.next();
        } catch (const protocol::ProtocolError& e) {
            sendError(0, e.code(), e.what());
            // A byte stream cannot find the next frame; a COBS line can.
            if (e.losesSync() && !line) closeAfterFlush();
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

void Session::sendFrame(std::shared_ptr<const std::string> frame, bool stream) { enqueue(std::move(frame), stream, true); }

void Session::enqueue(std::shared_ptr<const std::string> frame, bool stream, bool sonarFrame) {
    if (ended_) return;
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
                    queuedBytes_ -= it->bytes->size();
                    queue_.erase(it);
                    ++counters_.framesDropped;
                    server_.countDrop();
                    break;
                }
            }
        }
    } else if (queuedBytes_ + frame->size() > kMaxQueuedBytes) {
        std::cerr << "sonarsimd: " << peer() << " leaves " << queuedBytes_ << " bytes of replies unread; closing it\n";
        return end();
    }
    queuedBytes_ += frame->size();
    queue_.push_back(Out{std::move(frame), stream, sonarFrame});
    if (!writing_) write();
}

void Session::write() {
    if (queue_.empty() || ended_) {
        writing_ = false;
        if (closing_ && queue_.empty()) end();
        return;
    }
    writing_ = true;
    auto self = shared_from_this();
    const auto& bytes = queue_.front().bytes;
    channel_->asyncWrite(asio::buffer(*bytes), [this, self](const std::error_code& ec, std::size_t n) {
        if (ended_) return;
        if (ec) return end();
        const Out done = queue_.front();
        queue_.pop_front();
        queuedBytes_ -= done.bytes->size();
        counters_.bytesSent += n;
        if (done.sonarFrame) ++counters_.framesSent;
        write();
    });
}

void Session::closeAfterFlush() {
    if (closing_ || ended_) return;
    closing_ = true;
    if (!writing_ && queue_.empty()) return end();
    // A peer that does not read is not waited for long.
    auto self = shared_from_this();
    timer_.expires_after(std::chrono::seconds(2));
    timer_.async_wait([this, self](const std::error_code& e) {
        if (!e) end();
    });
}

void Session::end() {
    if (ended_) return;
    ended_ = true;
    timer_.cancel();
    channel_->close();
    server_.remove(id_);
}

}  // namespace sonarsim::daemon
