#include "daemon/head_session.hpp"

#include <cmath>
#include <iostream>

namespace sonarsim::daemon {

namespace ping360 = heads::ping360;

HeadSession::HeadSession(std::uint64_t id, std::unique_ptr<io::ByteChannel> channel, ping360::Ping360Head head,
                         sonar::FlsConfig beam, PingRequester requestPing, asio::io_context& io)
    : id_(id), channel_(std::move(channel)), head_(std::move(head)), beam_(beam),
      requestPing_(std::move(requestPing)), retry_(io), delay_(io) {}

void HeadSession::start() { read(); }

void HeadSession::read() {
    auto self = shared_from_this();
    channel_->asyncReadSome(asio::buffer(readBuffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (ec == asio::error::operation_aborted) return;
        if (ec) {
            // The line stays; its other end may come back.
            retry_.expires_after(std::chrono::milliseconds(100));
            retry_.async_wait([this, self](const std::error_code& e) {
                if (!e) read();
            });
            return;
        }
        parser_.feed(readBuffer_.data(), n);
        while (auto message = parser_.next()) {
            // A run of 'U' is what a client sends after a break, which a pty
            // cannot carry: it stops auto-transmit, before what follows it.
            if (parser_.counters().autobaudRuns != autobaudRuns_) {
                autobaudRuns_ = parser_.counters().autobaudRuns;
                head_.onBreak();
            }
            act(head_.handle(*message));
        }
        if (parser_.counters().autobaudRuns != autobaudRuns_) {
            autobaudRuns_ = parser_.counters().autobaudRuns;
            head_.onBreak();
        }
        read();
    });
}

void HeadSession::act(ping360::Reaction reaction) {
    if (!reaction.bytes.empty()) send(std::move(reaction.bytes));
    if (!reaction.ping) return;
    const ping360::PingOrder order = *reaction.ping;
    sonar::FlsConfig beam = beam_;
    beam.bins = order.samples;
    beam.minRange = 0.0;
    beam.maxRange = order.range;
    beam.frequency = order.frequency;
    const auto ask = [this, beam, azimuth = order.azimuth] { requestPing_(id_, beam, azimuth); };
    if (order.delay <= 0.0) return ask();
    auto self = shared_from_this();
    delay_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(order.delay)));
    delay_.async_wait([self, ask](const std::error_code& e) {
        if (!e) ask();
    });
}

void HeadSession::onFrame(const sonar::SonarFrame& frame) { act(head_.onFrame(frame)); }

void HeadSession::onRenderFailed(const std::string& why) {
    // The head has nothing to say for a failed ping; a client times out as on
    // hardware that did not answer.
    std::cerr << "sonarsimd: " << channel_->peer() << ": " << why << "\n";
}

void HeadSession::send(std::string bytes) {
    queued_ += bytes;
    if (writing_.empty()) write();
}

void HeadSession::write() {
    if (queued_.empty()) return;
    writing_.swap(queued_);
    queued_.clear();
    auto self = shared_from_this();
    // An error means nobody is on the line: what was sent is lost, as on a real line.
    channel_->asyncWrite(asio::buffer(writing_), [this, self](const std::error_code&, std::size_t) {
        writing_.clear();
        write();
    });
}

}  // namespace sonarsim::daemon
