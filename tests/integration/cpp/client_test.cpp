// The C++ client against the real daemon over real TCP.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <sonarsim/client.hpp>
#include <sonarsim/local_daemon.hpp>

namespace v1 = sonarsim::v1;

namespace {
const std::string kDaemon = std::string(SONARSIM_BINARY_DIR) + "/sonarsimd";
}

TEST(CppClient, PingsConfiguresAndStreamsAgainstTheDaemon) {
    sonarsim::LocalDaemon daemon(kDaemon);
    sonarsim::Client client(daemon.url());
    ASSERT_EQ(client.info().sonars_size(), 1);
    EXPECT_EQ(client.info().sonars(0).name(), "fls");
    EXPECT_EQ(client.info().protocol_major(), 1u);

    // The sonar rides 0.8 m ahead of and 0.2 m above the vehicle.
    const auto a = client.ping("", 2.0, sonarsim::pose(1, 2, 6));
    EXPECT_EQ(a.beams(), 256u);
    EXPECT_EQ(a.bins(), 500u);
    EXPECT_DOUBLE_EQ(a.message.stamp(), 2.0);
    EXPECT_NEAR(a.message.sonar_pose().position().x(), 1.8, 1e-9);
    EXPECT_NEAR(a.message.sonar_pose().position().z(), 6.2, 1e-9);
    const auto b = client.ping("", 2.0, sonarsim::pose(1, 2, 6));
    EXPECT_EQ(a.message.data(), b.message.data());  // lockstep is deterministic
    EXPECT_EQ(b.message.ping_number(), a.message.ping_number() + 1);

    v1::SonarConfig update;
    update.set_beams(16);
    update.set_dtype(v1::DATA_TYPE_U8);
    const auto applied = client.configure(update);
    EXPECT_EQ(applied.beams(), 16u);
    EXPECT_EQ(applied.bins(), 500u);
    const auto c = client.ping();
    EXPECT_EQ(c.message.data().size(), 16u * 500u);
    EXPECT_EQ(c.data.size(), 16u * 500u);

    update.Clear();
    update.set_bins(0);
    try {
        client.configure(update);
        FAIL() << "bins = 0 was taken";
    } catch (const sonarsim::ServerError& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_CONFIG);
        EXPECT_NE(std::string(e.what()).find("bins: must be within [1, 16384], got 0"), std::string::npos);
    }

    client.subscribe("", v1::STREAM_MODE_FAST);
    std::uint64_t last = 0;
    for (int i = 0; i < 3; ++i) {
        const auto f = client.nextFrame();
        EXPECT_EQ(f.beams(), 16u);
        if (i > 0) {
            EXPECT_GT(f.message.ping_number(), last);
        }
        last = f.message.ping_number();
    }
    const auto stats = client.stats();
    ASSERT_EQ(stats.sonars_size(), 1);
    EXPECT_EQ(stats.clients_size(), 1);
    EXPECT_GE(stats.sonars(0).pings(), 6u);
    EXPECT_GT(stats.sonars(0).mean().total_ms(), 0.0);
}

TEST(CppClient, DecodesQuantisedSamplesBackToEnergy) {
    v1::SonarFrame f;
    f.set_beams(1);
    f.set_bins(3);
    f.set_dtype(v1::DATA_TYPE_U8);
    f.set_db_min(-100);
    f.set_db_max(-49);
    f.set_data(std::string("\x00\x05\xff", 3));
    const auto e = sonarsim::decodeSamples(f);
    EXPECT_EQ(e[0], 0.0f);
    EXPECT_NEAR(10 * std::log10(e[1]), -100 + 5 * 51.0 / 255, 1e-4);  // 0.2 dB a code
    EXPECT_NEAR(10 * std::log10(e[2]), -49, 1e-4);
    f.set_data("ab");
    EXPECT_THROW(sonarsim::decodeSamples(f), std::runtime_error);
    // f32 dB: E = 10^(v/10) above db_min; db_min itself is no echo.
    const float db[3] = {-100.0f, -60.0f, -49.0f};
    f.set_dtype(v1::DATA_TYPE_F32_DB);
    f.set_data(std::string(reinterpret_cast<const char*>(db), sizeof db));
    const auto fromDb = sonarsim::decodeSamples(f);
    EXPECT_EQ(fromDb[0], 0.0f);
    EXPECT_NEAR(10 * std::log10(fromDb[1]), -60, 1e-4);
    EXPECT_NEAR(10 * std::log10(fromDb[2]), -49, 1e-4);
}

TEST(CppClient, SaysWhyItCannotStart) {
    EXPECT_THROW(sonarsim::LocalDaemon(kDaemon, {"--bins", "0"}), std::runtime_error);
    EXPECT_THROW(sonarsim::Client("udp://127.0.0.1:1"), std::invalid_argument);
}
