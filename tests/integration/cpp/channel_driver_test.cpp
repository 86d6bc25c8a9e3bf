// The channel driver every session shares, over a real TCP connection on
// the loopback: input while open, writes in order, drops of unsent messages
// only, the close after a flush (the peer reads everything, then FIN), a
// peer's half-close, and a pace that holds messages to a line's rate.
#include "io/channel_driver.hpp"

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

using namespace sonarsim;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

struct Link {
    asio::io_context io;
    tcp::socket peer{io};  // the test's end
    std::unique_ptr<io::ByteChannel> channel;

    Link() {
        tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::address_v4::loopback(), 0));
        peer.connect(acceptor.local_endpoint());
        tcp::socket ours(io);
        acceptor.accept(ours);
        channel = std::make_unique<io::AsioChannel<tcp::socket>>(std::move(ours), "test", false);
    }

    // Everything the driver writes, until it closes its end.
    std::string readAll() {
        std::string all;
        std::array<char, 4096> buf{};
        std::error_code ec;
        while (!ec) {
            const std::size_t n = peer.read_some(asio::buffer(buf), ec);
            all.append(buf.data(), n);
        }
        return all;
    }
};

// Runs the loop until `done` or 10 s (a slow machine is not a failure).
void runUntil(asio::io_context& io, const std::function<bool()>& done) {
    const auto give = Clock::now() + std::chrono::seconds(10);
    while (!done() && Clock::now() < give) {
        io.restart();
        io.run_for(std::chrono::milliseconds(20));
    }
}

io::ChannelDriver::Outgoing message(const std::string& text, std::uint8_t tag = 0) {
    return {std::make_shared<const std::string>(text), tag};
}

}  // namespace

TEST(ChannelDriver, WritesInOrderThenFlushesAndClosesWithAFin) {
    Link link;
    std::vector<std::string> written;
    bool ended = false;
    io::ChannelDriver driver(
        std::move(link.channel), link.io,
        {nullptr, nullptr, nullptr,
         [&](const io::ChannelDriver::Outgoing& m, bool ok) { written.push_back((ok ? "+" : "-") + *m.bytes); },
         nullptr, [&] { ended = true; }});
    auto owner = std::make_shared<int>(0);
    driver.start(owner);
    driver.send(message("one "));
    driver.send(message("two "));
    driver.send(message("three"));
    driver.closeAfterFlush(std::chrono::seconds(5));
    EXPECT_FALSE(driver.open());  // flushing: no more input
    EXPECT_TRUE(driver.takesReplies());
    driver.send(message(" late"));  // a reply still goes while flushing
    // The driver sends FIN once flushed; the peer then closes, and the driver ends.
    std::thread peer([&] {
        EXPECT_EQ(link.readAll(), "one two three late");
        link.peer.close();
    });
    runUntil(link.io, [&] { return ended; });
    peer.join();
    EXPECT_TRUE(ended);
    EXPECT_EQ(written, (std::vector<std::string>{"+one ", "+two ", "+three", "+ late"}));
}

TEST(ChannelDriver, DropsOnlyMessagesNotYetBegunAndWaitsForWhatTheOwnerOwes) {
    Link link;
    int owed = 1;
    bool ended = false;
    io::ChannelDriver driver(std::move(link.channel), link.io,
                             {nullptr, nullptr, nullptr, [](const io::ChannelDriver::Outgoing&, bool) {},
                              [&] { return owed == 0; }, [&] { ended = true; }});
    driver.start(std::make_shared<int>(0));
    driver.send(message("reply ", 0));  // begun at once
    driver.send(message("frame1 ", 1));
    driver.send(message("frame2 ", 1));
    const auto isFrame = [](const io::ChannelDriver::Outgoing& m) { return m.tag == 1; };
    EXPECT_EQ(driver.unsent(isFrame), 2u);
    EXPECT_TRUE(driver.dropOldestUnsent(isFrame));
    EXPECT_EQ(driver.unsent(isFrame), 1u);
    EXPECT_FALSE(driver.dropOldestUnsent([](const io::ChannelDriver::Outgoing& m) { return m.tag == 0; }));
    driver.closeAfterFlush(std::chrono::seconds(5));
    // Nothing owed is still made after 200 ms: no FIN yet.
    link.io.run_for(std::chrono::milliseconds(200));
    link.peer.non_blocking(true);
    std::array<char, 64> buf{};
    std::error_code ec;
    std::string got(buf.data(), link.peer.read_some(asio::buffer(buf), ec));
    EXPECT_EQ(got, "reply frame2 ");
    link.peer.read_some(asio::buffer(buf), ec);
    EXPECT_EQ(ec, asio::error::would_block);  // still open: the last reply is owed
    owed = 0;
    driver.send(message("owed"));
    link.peer.non_blocking(false);
    std::thread peer([&] {
        EXPECT_EQ(link.readAll(), "owed");
        link.peer.close();
    });
    runUntil(link.io, [&] { return ended; });
    peer.join();
    EXPECT_TRUE(ended);
}

TEST(ChannelDriver, APeersHalfCloseIsReportedAndInputIsHandedOn) {
    Link link;
    std::string input;
    bool peerDone = false;
    io::ChannelDriver driver(
        std::move(link.channel), link.io,
        {[&](const char* d, std::size_t n) { input.append(d, n); }, nullptr, [&] { peerDone = true; },
         [](const io::ChannelDriver::Outgoing&, bool) {}, nullptr, nullptr});
    driver.start(std::make_shared<int>(0));
    asio::write(link.peer, asio::buffer(std::string("hello")));
    link.peer.shutdown(tcp::socket::shutdown_send);
    runUntil(link.io, [&] { return peerDone; });
    EXPECT_EQ(input, "hello");
    EXPECT_TRUE(peerDone);
    EXPECT_TRUE(driver.open());  // the owner decides: a session flushes its replies first
}

TEST(ChannelDriver, APaceHoldsEachMessageUntilTheLineWouldHaveCarriedIt) {
    Link link;
    std::vector<Clock::time_point> at;
    io::ChannelDriver driver(
        std::move(link.channel), link.io,
        {nullptr, nullptr, nullptr, [&](const io::ChannelDriver::Outgoing&, bool) { at.push_back(Clock::now()); },
         nullptr, nullptr});
    driver.pace(1000.0);  // bytes a second: 100 bytes take 100 ms
    driver.start(std::make_shared<int>(0));
    const auto t0 = Clock::now();
    for (int i = 0; i < 3; ++i) driver.send(message(std::string(100, 'x')));
    runUntil(link.io, [&] { return at.size() == 3; });
    ASSERT_EQ(at.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_GE(at[std::size_t(i)] - t0, std::chrono::milliseconds(100 * (i + 1))) << i;
    // Dropping what is unsent drops one held back by the pace, too.
    for (int i = 0; i < 3; ++i) driver.send(message(std::string(100, 'y')));
    driver.dropUnsent([](const io::ChannelDriver::Outgoing&) { return true; });
    link.io.restart();
    link.io.run_for(std::chrono::milliseconds(400));
    EXPECT_EQ(at.size(), 3u);
}
