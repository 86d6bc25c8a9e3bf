#include "daemon/discovery_responder.hpp"

#include "heads/ping360/discovery.hpp"

namespace sonarsim::daemon {

DiscoveryResponder::DiscoveryResponder(std::unique_ptr<io::ByteChannel> channel, std::string headAddress)
    : channel_(std::move(channel)), headAddress_(std::move(headAddress)) {}

void DiscoveryResponder::start() {
    auto self = shared_from_this();
    channel_->asyncReadSome(asio::buffer(buffer_), [this, self](const std::error_code& ec, std::size_t n) {
        if (ec == asio::error::operation_aborted) return;
        const auto reply = ec ? std::nullopt : heads::ping360::discoveryReply({buffer_.data(), n}, headAddress_);
        if (!reply) return start();
        reply_ = *reply;
        channel_->asyncWrite(asio::buffer(reply_), [this, self](const std::error_code&, std::size_t) { start(); });
    });
}

}  // namespace sonarsim::daemon
