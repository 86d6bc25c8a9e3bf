#include "daemon/head_session.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace sonarsim::daemon {

namespace ping360 = heads::ping360;

using Clock = std::chrono::steady_clock;

namespace {
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }
}  // namespace

HeadSession::HeadSession(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, ping360::Ping360Head head,
                         sonar::FlsConfig beam, HeadTiming timing, PingRequester requestPing, asio::io_context& io)
    : id_(id), channel_(std::move(channel)), head_(std::move(head)), beam_(beam), timing_(timing),
      requestPing_(std::move(requestPing)), retry_(io), delay_(io), echo_(io), pace_(io) {}

void HeadSession::start() { read(); }

void HeadSession::read() {
    auto self = shared_from_this();
    channel_->asyncReadSome(asio::buffer(readBuffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (ec == asio::error::operation_aborted) return;
        if (ec) {
            // The other end closed the line: as good as a break (it stops
            // auto-transmit). The line stays for its return.
            if (!lineLost_) head_.onBreak();
            lineLost_ = true;
            retry_.expires_after(std::chrono::milliseconds(100));
            retry_.async_wait([this, self](const std::error_code& e) {
                if (!e) read();
            });
            return;
        }
        lineLost_ = false;
        // A run of 'U' is what a client sends after a break, which a pty
        // cannot carry: it stops auto-transmit, before what follows it.
        const auto breakIfAutobaud = [this] {
            if (parser_.counters().autobaudRuns == autobaudRuns_) return;
            autobaudRuns_ = parser_.counters().autobaudRuns;
            head_.onBreak();
        };
        parser_.feed(readBuffer_.data(), n);
        while (auto message = parser_.next()) {
            breakIfAutobaud();
            act(head_.handle(*message));
        }
        breakIfAutobaud();
        read();
    });
}

void HeadSession::act(ping360::Reaction reaction) {
    if (!reaction.bytes.empty()) send(std::move(reaction.bytes));
    if (reaction.ping) order(*reaction.ping);
}

void HeadSession::order(const ping360::PingOrder& order) {
    sonar::FlsConfig beam = beam_;
    beam.bins = order.samples;
    beam.minRange = 0.0;
    beam.maxRange = order.range;
    beam.frequency = order.frequency;
    // The motor turns the shorter way, a gradian at a time.
    const double turn = std::abs(std::remainder(order.azimuth - azimuth_, 2 * kPi));
    azimuth_ = order.azimuth;
    const double wait = order.delay + timing_.motorStepTime * std::round(turn / (2 * kPi / 400));
    replyAt_ = Clock::now() + seconds(wait + (timing_.echo ? 2.0 * order.range / beam.soundSpeed : 0.0));
    const auto ask = [this, beam, azimuth = order.azimuth, n = ++orders_] { requestPing_(id_, n, beam, azimuth); };
    if (wait <= 0.0) return ask();
    auto self = shared_from_this();
    delay_.expires_after(seconds(wait));
    delay_.async_wait([self, ask](const std::error_code& e) {
        if (!e) ask();
    });
}

void HeadSession::onFrame(const sonar::SonarFrame& frame, std::uint64_t order) {
    if (order != orders_) return;
    ping360::Reaction reaction = head_.onFrame(frame);
    if (Clock::now() >= replyAt_) return act(std::move(reaction));
    auto self = shared_from_this();
    echo_.expires_at(replyAt_);
    echo_.async_wait([this, self, reaction = std::move(reaction)](const std::error_code& e) mutable {
        if (!e) act(std::move(reaction));
    });
}

void HeadSession::onRenderFailed(const std::string& why) {
    // The head has nothing to say for a failed ping; a client times out as on
    // hardware that did not answer.
    std::cerr << "sonarsimd: " << channel_->peer() << ": " << why << "\n";
}

void HeadSession::send(std::string bytes) {
    // One frame a write: on UDP each is a datagram of its own.
    for (std::size_t at = 0; at + 4 <= bytes.size();) {
        const std::size_t length = 10 + (std::uint8_t(bytes[at + 2]) | std::uint8_t(bytes[at + 3]) << 8);
        queue_.push_back(bytes.substr(at, length));
        at += length;
    }
    if (!writing_) write();
}

void HeadSession::write() {
    if (queue_.empty()) {
        writing_ = false;
        return;
    }
    writing_ = true;
    auto self = shared_from_this();
    const auto send = [this, self] {
        // An error means nobody is on the line: what was sent is lost, as on a real line.
        channel_->asyncWrite(asio::buffer(queue_.front()), [this, self](const std::error_code&, std::size_t) {
            queue_.pop_front();
            write();
        });
    };
    if (timing_.lineRate <= 0.0) return send();
    // A frame is on the line once its last byte is: it goes when the line would have carried it.
    lineFree_ = std::max(lineFree_, Clock::now()) + seconds(double(queue_.front().size()) / timing_.lineRate);
    pace_.expires_at(lineFree_);
    pace_.async_wait([send](const std::error_code& e) {
        if (!e) send();
    });
}

}  // namespace sonarsim::daemon
