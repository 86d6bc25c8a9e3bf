// Answers Ping360 discovery datagrams on one UDP port for one head.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "io/byte_channel.hpp"

namespace sonarsim::daemon {

class DiscoveryResponder : public std::enable_shared_from_this<DiscoveryResponder> {
public:
    // `headAddress`: the IPv4 address the head's protocol port is on.
    DiscoveryResponder(std::unique_ptr<io::ByteChannel> channel, std::string headAddress);
    void start();

private:
    std::unique_ptr<io::ByteChannel> channel_;
    std::string headAddress_;
    std::array<char, 512> buffer_{};
    std::string reply_;
};

}  // namespace sonarsim::daemon
