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
      head_(std::move(head)),
      timing_(timing),
      requestPing_(std::move(requestPing)),
      io_(io),
      delay_(io),
      driver_(std::move(channel), io,
              {[this](const char* data, std::size_t size) {
                   if (!stopping_) act(head_->receive({data, size}));  // later input is discarded
               },
               [this] { head_->onLineLost(); },
               // A host that hangs up is gone, as from a device: nothing more is sent to it.
               [this] { driver_.end(); }, [this](const io::ChannelDriver::Outgoing&, bool) { written(); }, nullptr,
               [this] {
                   delay_.cancel();
                   if (onClosed) onClosed(id_);
               }}) {
    driver_.pace(timing.lineRate);
}

void HeadSession::start() {
    driver_.start(shared_from_this());
    act(head_->start());
}

void HeadSession::stop(std::chrono::seconds deadline) {
    if (stopping_) return;
    stopping_ = true;
    delay_.cancel();
    deferred_.reset();
    driver_.dropUnsent([](const io::ChannelDriver::Outgoing&) { return true; });
    driver_.closeAfterFlush(deadline);
}

void HeadSession::act(heads::Reaction reaction) {
    if (stopping_ || !driver_.open()) return;
    for (auto& m : reaction.messages) {
        if (queued_ >= kMaxQueued) {
            // A host that sends but does not read: what it would not read is dropped, not kept.
            if (!dropping_) std::cerr << "sonarsimd: " << peer() << ": not read; dropping replies\n";
            dropping_ = true;
            continue;
        }
        dropping_ = false;
        ++queued_;
        driver_.send({std::make_shared<const std::string>(std::move(m))});
    }
    if (!reaction.ping) return;
    // A line slower than the pings: the next ping waits until the line has
    // caught up, as a device's transmit buffer holds it back.
    if (queued_ > kPingBacklog)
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
        if (!e && !stopping_ && driver_.open()) ask();  // the wait may have ended just before a stop
    });
}

void HeadSession::onFrame(const sonar::SonarFrame& frame, std::uint64_t order) {
    if (order != orders_ || stopping_ || !driver_.open()) return;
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
    std::cerr << "sonarsimd: " << peer() << ": " << why << "\n";
    if (order != orders_ || stopping_ || !driver_.open() || !lastOrder_) return;
    heads::PingOrder retry = *lastOrder_;
    retry.delay = kRetryDelay;
    this->order(retry);
}

void HeadSession::written() {
    // An error means nobody is on the line: what was sent is lost, as on a real line.
    --queued_;
    if (deferred_ && queued_ <= kPingBacklog) {
        const heads::PingOrder next = *deferred_;
        deferred_.reset();
        order(next);
    }
}

}  // namespace sonarsim::daemon
