#include "daemon/status_beacon.hpp"

namespace sonarsim::daemon {

StatusBeacon::StatusBeacon(asio::io_context& io, std::unique_ptr<io::ByteChannel> channel,
                           std::function<std::string()> datagram, std::chrono::milliseconds period)
    : channel_(std::move(channel)), make_(std::move(datagram)), period_(period), timer_(io) {
    send();
}

void StatusBeacon::send() {
    datagram_ = make_();
    // Nobody listening (ICMP port unreachable) is no error: the next one goes all the same.
    channel_->asyncWrite(asio::buffer(datagram_), [](const std::error_code&, std::size_t) {});
    timer_.expires_after(period_);
    timer_.async_wait([this](const std::error_code& e) {
        if (!e) send();
    });
}

}  // namespace sonarsim::daemon
