#include "daemon/head_session.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace sonarsim::daemon {

using Clock = std::chrono::steady_clock;

namespace {
Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

HeadSession::HeadSession(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel,
                         std::unique_ptr<heads::DeviceHead> head, HeadTiming timing, PingRequester requestPing,
                         asio::io_context& io)
    : id_(id),
      channel_(std::move(channel)),
      head_(std::move(head)),
      timing_(timing),
      requestPing_(std::move(requestPing)),
      io_(io),
      retry_(io),
      delay_(io),
      pace_(io),
      deadline_(io) {}

void HeadSession::start() {
    act(head_->start());
    read();
}

void HeadSession::read() {
    auto self = shared_from_this();
    channel_->asyncReadSome(asio::buffer(readBuffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (ec == asio::error::operation_aborted) return;
        if (ec && !channel_->isLine()) return close();
        if (ec) {
            // The other end closed the line, which stays for its return.
            if (!lineLost_) head_->onLineLost();
            lineLost_ = true;
            retry_.expires_after(std::chrono::milliseconds(100));
            retry_.async_wait([this, self](const std::error_code& e) {
                if (!e) read();
            });
            return;
        }
        lineLost_ = false;
        if (state_ == State::Open) act(head_->receive({readBuffer_.data(), n}));  // later input is discarded
        read();
    });
}

void HeadSession::close() {
    if (state_ == State::Closed) return;
    state_ = State::Closed;
    delay_.cancel();
    pace_.cancel();
    retry_.cancel();
    deadline_.cancel();
    channel_->close();
    if (onClosed) onClosed(id_);
}

void HeadSession::stop(std::chrono::seconds deadline) {
    if (state_ != State::Open) return;
    state_ = State::Stopping;
    delay_.cancel();
    deferred_.reset();
    // A message still waiting for the line's pace has not reached the line: it goes with the rest.
    if (pace_.cancel() > 0) writing_ = false;
    queue_.erase(queue_.begin() + (writing_ ? 1 : 0), queue_.end());
    if (!channel_->isLine()) {
        deadline_.expires_after(deadline);
        deadline_.async_wait([this, self = shared_from_this()](const std::error_code& e) {
            if (!e) close();
        });
    }
    finishIfFlushed();
}

void HeadSession::finishIfFlushed() {
    if (state_ != State::Stopping || writing_ || channel_->isLine()) return;
    // FIN, then read (and discard) until the peer closes too (read() closes
    // then) or the deadline: a close with unread input would reset the connection.
    channel_->shutdownSend();
}

void HeadSession::act(heads::Reaction reaction) {
    if (state_ != State::Open) return;
    for (auto& m : reaction.messages) {
        if (queue_.size() >= kMaxQueued) {
            // A host that sends but does not read: what it would not read is dropped, not kept.
            if (!dropping_) std::cerr << "sonarsimd: " << channel_->peer() << ": not read; dropping replies\n";
            dropping_ = true;
            continue;
        }
        dropping_ = false;
        queue_.push_back(std::move(m));
    }
    if (!writing_) write();
    if (!reaction.ping) return;
    // A line slower than the pings: the next ping waits until the line has
    // caught up, as a device's transmit buffer holds it back.
    if (queue_.size() > kPingBacklog)
        deferred_ = reaction.ping;
    else
        order(*reaction.ping);
}

void HeadSession::order(const heads::PingOrder& order) {
    deferred_.reset();
    lastOrder_ = order;
    // The motor turns the shorter way.
    const double turn = std::abs(std::remainder(order.azimuth - azimuth_, 2 * kPi));
    azimuth_ = order.azimuth;
    const Clock::time_point now = Clock::now();
    const Clock::time_point earliest = std::max(now + seconds(order.delay), pingAt_ + seconds(order.interval));
    const Clock::time_point at = earliest + seconds(timing_.turnTime * turn);
    pingAt_ = at;
    replyAt_ = at + seconds(timing_.echo ? 2.0 * order.fan.maxRange / order.fan.soundSpeed : 0.0);
    const auto ask = [this, fan = order.fan, azimuth = order.azimuth, n = ++orders_] {
        requestPing_(id_, n, fan, azimuth);
    };
    delay_.cancel();
    if (at <= now) return ask();
    auto self = shared_from_this();
    delay_.expires_at(at);
    delay_.async_wait([this, self, ask](const std::error_code& e) {
        if (!e && state_ == State::Open) ask();  // the wait may have ended just before a stop
    });
}

void HeadSession::onFrame(const sonar::SonarFrame& frame, std::uint64_t order) {
    if (order != orders_ || state_ != State::Open) return;
    heads::Reaction reaction;
    try {
        reaction = head_->onFrame(frame);
    } catch (const std::invalid_argument& e) {  // a frame not of the shape ordered: a daemon bug, not the client's
        return onRenderFailed(e.what(), order);
    }
    // A reaction whose ping has been superseded by the time it is sent keeps
    // its messages but not its ping: the newer order stands.
    const auto send = [this, order](heads::Reaction r) {
        if (order != orders_) r.ping.reset();
        act(std::move(r));
    };
    if (Clock::now() >= replyAt_) return send(std::move(reaction));
    // One timer a reply, so that a reply still waiting for its echo is not
    // lost to the next one; they fire in order.
    auto timer = std::make_shared<asio::steady_timer>(io_, replyAt_);
    timer->async_wait(
        [self = shared_from_this(), timer, send, reaction = std::move(reaction)](const std::error_code& e) mutable {
            if (!e) send(std::move(reaction));
        });
}

void HeadSession::onRenderFailed(const std::string& why, std::uint64_t order) {
    // The head has nothing to say for a failed ping; a client times out as on
    // hardware that did not answer. The ping is tried again a second later,
    // so that a streaming head does not fall silent for good.
    std::cerr << "sonarsimd: " << channel_->peer() << ": " << why << "\n";
    if (order != orders_ || state_ != State::Open || !lastOrder_) return;
    heads::PingOrder retry = *lastOrder_;
    retry.delay = kRetryDelay;
    this->order(retry);
}

void HeadSession::write() {
    if (queue_.empty() || state_ == State::Closed) {
        writing_ = false;
        return finishIfFlushed();
    }
    writing_ = true;
    auto self = shared_from_this();
    const auto send = [this, self] {
        // An error means nobody is on the line: what was sent is lost, as on a real line.
        channel_->asyncWrite(asio::buffer(queue_.front()), [this, self](const std::error_code&, std::size_t) {
            if (state_ == State::Closed) return;
            queue_.pop_front();
            if (deferred_ && queue_.size() <= kPingBacklog) {
                const heads::PingOrder next = *deferred_;
                deferred_.reset();
                order(next);
            }
            write();
        });
    };
    if (timing_.lineRate <= 0.0) return send();
    // A message is on the line once its last byte is: it goes when the line would have carried it.
    lineFree_ = std::max(lineFree_, Clock::now()) + seconds(double(queue_.front().size()) / timing_.lineRate);
    pace_.expires_at(lineFree_);
    pace_.async_wait([send](const std::error_code& e) {
        if (!e) send();
    });
}

}  // namespace sonarsim::daemon
