// HeadSession, the daemon's driver of any device head on a line: replies
// that wait for their echo, pings superseded while they wait, and a line
// that does not keep up. A scripted head stands in for a device (the
// session's logic, not a protocol, is under test) on a real socket pair.
#include "daemon/head_session.hpp"

#include <chrono>
#include <vector>

#include <gtest/gtest.h>

using namespace sonarsim;

namespace {

// A ping of `range` m: its echo is back 2 · range / 1500 s after it starts.
heads::PingOrder ping(double range) {
    heads::PingOrder o;
    o.fan.soundSpeed = 1500.0;
    o.fan.minRange = 0.0;
    o.fan.maxRange = range;
    return o;
}

// Each byte c from the host orders a ping of 10·c metres (its echo is back
// c/75 s after it starts), replying "r" + the byte; each frame is answered
// "f" + its ping's range in metres and orders a ping of 1 m.
class ScriptedHead final : public heads::DeviceHead {
public:
    heads::Reaction receive(std::string_view bytes) override {
        heads::Reaction r;
        for (const char c : bytes) {
            r.messages.push_back(std::string("r") + c);
            r.ping = ping(10.0 * c);
        }
        return r;
    }
    heads::Reaction onFrame(const sonar::SonarFrame& frame) override {
        return {{"f" + std::to_string(int(frame.binRanges.at(0)))}, ping(1.0)};
    }
};

struct Rig {
    asio::io_context io;
    asio::local::stream_protocol::socket host{io};
    std::shared_ptr<daemon::HeadSession> session;
    std::vector<std::pair<std::uint64_t, double>> asked;  // (order number, range) the session asked to render

    explicit Rig(daemon::HeadTiming timing) {
        asio::local::stream_protocol::socket device(io);
        asio::local::connect_pair(host, device);
        auto channel = std::make_unique<io::AsioChannel<asio::local::stream_protocol::socket>>(std::move(device),
                                                                                               "socketpair", true);
        session = std::make_shared<daemon::HeadSession>(
            1, std::move(channel), std::make_unique<ScriptedHead>(), timing,
            [this](std::uint64_t, std::uint64_t order, const sonar::FlsConfig& fan, double) {
                asked.emplace_back(order, fan.maxRange);
            },
            io);
        session->start();
    }
    void hostSends(const std::string& bytes) { asio::write(host, asio::buffer(bytes)); }
    // The frame of the ping ordered `order`-th, which the render thread would deliver.
    void render(std::uint64_t order, double range) {
        sonar::SonarFrame f;
        f.binRanges = {float(range)};
        session->onFrame(f, order);
    }
    void runFor(std::chrono::milliseconds t) {
        io.restart();
        io.run_for(t);
    }
    // Runs until the session has asked for `n` pings: a wait for an event, not a bound on its time.
    void runUntilAsked(std::size_t n) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (asked.size() < n && std::chrono::steady_clock::now() < deadline) runFor(std::chrono::milliseconds(1));
    }
    std::string hostReads() {
        std::string got;
        while (host.available()) {
            char buffer[256];
            got.append(buffer, host.read_some(asio::buffer(buffer)));
        }
        return got;
    }
};

daemon::HeadTiming echoTiming() {
    daemon::HeadTiming t;
    t.echo = true;
    return t;
}

}  // namespace

TEST(HeadSession, AReplyWaitsForItsEcho) {
    Rig rig(echoTiming());
    rig.hostSends(std::string(1, char(30)));  // a ping of 300 m: its echo is back after 400 ms
    rig.runUntilAsked(1);
    ASSERT_EQ(rig.asked.size(), 1u);
    EXPECT_EQ(rig.hostReads(), std::string("r") + char(30));
    rig.render(1, 300);
    rig.runFor(std::chrono::milliseconds(5));
    EXPECT_EQ(rig.hostReads(), "");  // the echo is not back yet
    rig.runFor(std::chrono::milliseconds(600));
    EXPECT_EQ(rig.hostReads(), "f300");
    ASSERT_EQ(rig.asked.size(), 2u);  // and the head's next ping, 1 m
    EXPECT_EQ(rig.asked[1].second, 1.0);
}

TEST(HeadSession, APingSupersededWhileItsReplyWaitsIsNotOrderedAgain) {
    Rig rig(echoTiming());
    rig.hostSends(std::string(1, char(30)));
    rig.runUntilAsked(1);
    rig.render(1, 300);                       // its reply, and the 1 m ping that comes with it, wait for the echo
    rig.hostSends(std::string(1, char(45)));  // meanwhile the host asks for a ping of 450 m
    rig.runFor(std::chrono::milliseconds(600));
    // Both replies reach the host; the reply's 1 m ping was superseded by the 450 m one.
    EXPECT_EQ(rig.hostReads(), std::string("r") + char(30) + "r" + char(45) + "f300");
    ASSERT_EQ(rig.asked.size(), 2u);
    EXPECT_EQ(rig.asked[1], std::make_pair(std::uint64_t(2), 450.0));
}

TEST(HeadSession, RepliesWaitingTogetherAreAllSentInOrder) {
    Rig rig(echoTiming());
    rig.hostSends(std::string(1, char(30)));
    rig.runUntilAsked(1);
    rig.render(1, 300);                      // due when its echo is back, 400 ms after its ping
    rig.hostSends(std::string(1, char(3)));  // a 30 m ping: its echo is back 40 ms after it starts
    rig.runUntilAsked(2);
    rig.render(2, 30);  // due before the first; neither is lost to the other
    rig.runFor(std::chrono::milliseconds(600));
    EXPECT_EQ(rig.hostReads(), std::string("r") + char(30) + "r" + char(3) + "f30" + "f300");
}

TEST(HeadSession, TheNextPingWaitsForASlowLine) {
    daemon::HeadTiming slow;
    slow.lineRate = 100.0;  // bytes/s: each 2-byte reply takes 20 ms on the line
    Rig rig(slow);
    rig.hostSends(std::string(5, char(1)));  // five replies queued, and a ping
    rig.runFor(std::chrono::milliseconds(5));
    EXPECT_TRUE(rig.asked.empty());  // held back while more than kPingBacklog wait for the line
    rig.runFor(std::chrono::milliseconds(400));
    EXPECT_EQ(rig.hostReads().size(), 10u);
    EXPECT_EQ(rig.asked.size(), 1u);  // once the line caught up
}
