#include "io/channel_driver.hpp"

#include <algorithm>

namespace sonarsim::io {

using Clock = std::chrono::steady_clock;

ChannelDriver::ChannelDriver(std::unique_ptr<ByteChannel> channel, asio::io_context& io, Events events)
    : channel_(std::move(channel)), events_(std::move(events)), retry_(io), pace_(io), deadline_(io) {}

void ChannelDriver::start(std::shared_ptr<void> owner) {
    owner_ = owner;
    read();
    if (!writing_ && !queue_.empty()) write();
}

void ChannelDriver::read() {
    if (state_ == State::Ended || readDone_) return;
    auto self = owner_.lock();
    channel_->asyncReadSome(asio::buffer(readBuffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (state_ == State::Ended) return;
        if (ec && channel_->isLine()) {
            // A line stays: wait for its other end to come back.
            if (!lineLost_ && events_.lineLost) events_.lineLost();
            lineLost_ = true;
            retry_.expires_after(std::chrono::milliseconds(100));
            retry_.async_wait([this, self](const std::error_code& e) {
                if (!e) read();
            });
            return;
        }
        if (ec) {
            readDone_ = true;
            if (ec == asio::error::eof && state_ == State::Open && events_.peerDone) return events_.peerDone();
            if (ec == asio::error::eof && state_ == State::Flushing) return finishIfFlushed();
            return end();
        }
        lineLost_ = false;
        if (state_ == State::Open && events_.input) events_.input(readBuffer_.data(), n);
        read();
    });
}

void ChannelDriver::send(Outgoing message) {
    if (state_ == State::Ended || state_ == State::Draining) return;
    queue_.push_back(std::move(message));
    if (!writing_ && !owner_.expired()) write();
}

std::size_t ChannelDriver::unsent(const std::function<bool(const Outgoing&)>& which) const {
    return std::size_t(std::count_if(queue_.begin() + (writing_ ? 1 : 0), queue_.end(), which));
}

bool ChannelDriver::dropOldestUnsent(const std::function<bool(const Outgoing&)>& which) {
    const auto it = std::find_if(queue_.begin() + (writing_ ? 1 : 0), queue_.end(), which);
    if (it == queue_.end()) return false;
    queue_.erase(it);
    return true;
}

void ChannelDriver::dropUnsent(const std::function<bool(const Outgoing&)>& which) {
    // A message still waiting for the line's pace has not reached the line.
    if (pace_.cancel() > 0) writing_ = false;
    queue_.erase(std::remove_if(queue_.begin() + (writing_ ? 1 : 0), queue_.end(), which), queue_.end());
    if (!writing_) write();
}

void ChannelDriver::write() {
    if (state_ == State::Ended) return;
    if (queue_.empty()) {
        writing_ = false;
        return finishIfFlushed();
    }
    writing_ = true;
    if (rate_ <= 0.0) return startWrite();
    // A message is on the line once its last byte is: it goes when the line would have carried it.
    const auto carry = std::chrono::duration<double>(double(queue_.front().bytes->size()) / rate_);
    lineFree_ = std::max(lineFree_, Clock::now()) + std::chrono::duration_cast<Clock::duration>(carry);
    pace_.expires_at(lineFree_);
    pace_.async_wait([this, self = owner_.lock()](const std::error_code& e) {
        if (!e) startWrite();
    });
}

void ChannelDriver::startWrite() {
    auto self = owner_.lock();
    const auto bytes = queue_.front().bytes;
    channel_->asyncWrite(asio::buffer(*bytes), [this, self, bytes](const std::error_code& ec, std::size_t) {
        if (state_ == State::Ended) return;
        if (ec && !channel_->isLine()) return end();
        if (ec) {
            // Nobody on the line to take it: what is queued is lost, the line stays.
            const std::deque<Outgoing> lost = std::move(queue_);
            queue_.clear();
            for (const auto& m : lost) events_.written(m, false);
        } else {
            const Outgoing done = std::move(queue_.front());
            queue_.pop_front();
            events_.written(done, true);
        }
        write();
    });
}

void ChannelDriver::closeAfterFlush(Clock::duration deadline) {
    if (channel_->isLine() || state_ != State::Open) return;
    state_ = State::Flushing;
    deadline_.expires_after(deadline);
    deadline_.async_wait([this, self = owner_.lock()](const std::error_code& e) {
        if (!e) end();
    });
    finishIfFlushed();
}

void ChannelDriver::finishIfFlushed() {
    if (state_ != State::Flushing || writing_ || !queue_.empty()) return;
    if (events_.owesNothing && !events_.owesNothing()) return;
    if (readDone_) return end();
    // FIN, then read (and discard) until the peer closes too or the deadline:
    // a close with unread input would reset the connection.
    state_ = State::Draining;
    channel_->shutdownSend();
}

void ChannelDriver::end() {
    if (state_ == State::Ended) return;
    state_ = State::Ended;
    retry_.cancel();
    pace_.cancel();
    deadline_.cancel();
    channel_->close();
    if (events_.ended) events_.ended();
}

}  // namespace sonarsim::io
