// The listen URLs: every kind parsed, and what is wrong with a bad one named.
#include "io/endpoint.hpp"

#include <gtest/gtest.h>

using namespace sonarsim;

TEST(Endpoint, ParsesEveryKindAndNamesWhatIsWrong) {
    const auto tcp = io::parseEndpoint("tcp://localhost:4750");
    EXPECT_EQ(tcp.host, "127.0.0.1");
    EXPECT_EQ(tcp.port, 4750);
    EXPECT_EQ(io::parseEndpoint("tcp://[::1]:9").host, "::1");
    EXPECT_TRUE(io::isLoopback("::1"));
    EXPECT_TRUE(io::isLoopback("127.3.2.1"));
    EXPECT_FALSE(io::isLoopback("0.0.0.0"));
    const auto serial = io::parseEndpoint("serial:///dev/ttyUSB0?baud=921600");
    EXPECT_EQ(serial.path, "/dev/ttyUSB0");
    EXPECT_EQ(serial.baud, 921600u);
    EXPECT_EQ(io::parseEndpoint("pty:///tmp/sonar").path, "/tmp/sonar");
    const std::pair<const char*, const char*> bad[] = {
        {"4750", "'4750': expected tcp://HOST:PORT, serial:///dev/ttyX?baud=N or pty:///PATH"},
        {"tcp://127.0.0.1", "'tcp://127.0.0.1': no port (tcp://HOST:PORT)"},
        {"tcp://127.0.0.1:-1", "'tcp://127.0.0.1:-1': port '-1' is not a number within [0, 65535]"},
        {"serial://ttyS0", "'serial://ttyS0': expected an absolute path after serial://"},
        {"serial:///dev/ttyS0?speed=9600", "'serial:///dev/ttyS0?speed=9600': the only option is ?baud=N"},
        {"serial:///dev/ttyS0?baud=0", "'serial:///dev/ttyS0?baud=0': baud must be positive"},
    };
    for (const auto& [url, message] : bad) {
        try {
            io::parseEndpoint(url);
            ADD_FAILURE() << url;
        } catch (const std::invalid_argument& e) {
            EXPECT_STREQ(e.what(), message);
        }
    }
}
