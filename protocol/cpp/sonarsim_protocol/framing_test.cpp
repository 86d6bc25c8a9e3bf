// The C++ codec (sonarsim_protocol/framing) against the golden vectors of
// protocol/vectors, which the Python codec generates.
#include "sonarsim_protocol/framing.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <google/protobuf/text_format.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
namespace v1 = sonarsim::v1;
using sonarsim::protocol::ProtocolError;
namespace protocol = sonarsim::protocol;

const fs::path kVectors = fs::path(SONARSIM_SOURCE_DIR) / "protocol" / "vectors";

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in) << "cannot read " << path;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Names of the files in `dir` ending with `suffix`, less the suffix, sorted.
std::vector<std::string> names(const fs::path& dir, const std::string& suffix) {
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
            out.push_back(name.substr(0, name.size() - suffix.size()));
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> goodVectors() { return names(kVectors, ".txtpb"); }
std::vector<std::string> badVectors() { return names(kVectors / "bad", ".txt"); }

v1::Envelope loadText(const std::string& name) {
    v1::Envelope message;
    EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(readFile(kVectors / (name + ".txtpb")), &message))
        << name << ".txtpb does not parse";
    return message;
}

v1::ErrorCode expectedCode(const std::string& name) {
    std::string text = readFile(kVectors / "bad" / (name + ".txt"));
    text = text.substr(0, text.find('\n'));
    v1::ErrorCode code = v1::ERROR_CODE_UNSPECIFIED;
    EXPECT_TRUE(v1::ErrorCode_Parse(text, &code)) << name << ".txt names no ErrorCode: " << text;
    return code;
}

// Short hex for failure messages: the bytes around the first difference.
std::string firstDifference(const std::string& a, const std::string& b) {
    std::size_t at = 0;
    while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
    if (at == a.size() && at == b.size()) return "equal";
    auto hex = [at](const std::string& s) {
        static const char* digits = "0123456789abcdef";
        std::string out;
        for (std::size_t i = at; i < s.size() && i < at + 8; ++i)
            out += std::string(1, digits[std::uint8_t(s[i]) >> 4]) + digits[std::uint8_t(s[i]) & 15] + " ";
        return out.empty() ? std::string("(end)") : out;
    };
    return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + "; first difference at byte " +
           std::to_string(at) + ": " + hex(a) + "vs " + hex(b);
}

#define EXPECT_BYTES_EQ(a, b)                             \
    do {                                                  \
        const std::string a_ = (a), b_ = (b);             \
        EXPECT_TRUE(a_ == b_) << firstDifference(a_, b_); \
    } while (0)

bool equals(const v1::Envelope& a, const v1::Envelope& b) {
    return google::protobuf::util::MessageDifferencer::Equals(a, b);
}

using Result = std::variant<std::string, ProtocolError>;  // a payload or the error for a frame

std::vector<Result> serialDecodeAll(const std::string& line) {
    protocol::SerialDecoder decoder(protocol::kClientMaxPayload);
    decoder.feed(line.data(), line.size());
    std::vector<Result> out;
    for (;;) {
        try {
            std::optional<std::string> payload = decoder.next();
            if (!payload) return out;
            out.emplace_back(std::move(*payload));
        } catch (const ProtocolError& e) {
            out.emplace_back(e);
        }
    }
}

// COBS as the `cobs` Python package writes it: no empty block after a final full one.
std::string cobsByHand(const std::string& data) {
    std::string out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t zero = data.find('\0', start);
        std::string block = data.substr(start, zero == std::string::npos ? std::string::npos : zero - start);
        const bool last = zero == std::string::npos;
        for (;;) {
            if (block.size() >= 254) {
                out += char(0xFF) + block.substr(0, 254);
                block.erase(0, 254);
                if (block.empty() && last) return out;
                continue;
            }
            out += char(block.size() + 1) + block;
            break;
        }
        if (last) return out;
        start = zero + 1;
    }
}

TEST(ProtocolVectors, EveryBodyKindHasAVector) {
    std::set<int> bodies;
    std::set<int> dtypes;
    for (const auto& name : goodVectors()) {
        const v1::Envelope message = loadText(name);
        bodies.insert(message.body_case());
        if (message.has_sonar_frame()) dtypes.insert(message.sonar_frame().dtype());
    }
    const auto* oneof = v1::Envelope::descriptor()->FindOneofByName("body");
    ASSERT_NE(oneof, nullptr);
    EXPECT_EQ(int(bodies.size()), oneof->field_count());
    for (int i = 0; i < oneof->field_count(); ++i)
        EXPECT_TRUE(bodies.count(oneof->field(i)->number())) << "no vector for " << oneof->field(i)->name();
    EXPECT_EQ(dtypes, (std::set<int>{v1::DATA_TYPE_F32, v1::DATA_TYPE_U16, v1::DATA_TYPE_U8, v1::DATA_TYPE_F32_DB}));
}

TEST(ProtocolVectors, EncodeMatches) {
    for (const auto& name : goodVectors()) {
        SCOPED_TRACE(name);
        EXPECT_BYTES_EQ(protocol::encodeFrame(loadText(name)), readFile(kVectors / (name + ".bin")));
    }
}

TEST(ProtocolVectors, DecodeMatchesText) {
    for (const auto& name : goodVectors()) {
        SCOPED_TRACE(name);
        const std::string frame = readFile(kVectors / (name + ".bin"));
        protocol::StreamDecoder decoder(protocol::kClientMaxPayload);
        decoder.feed(frame.data(), frame.size());
        const std::optional<std::string> payload = decoder.next();
        ASSERT_TRUE(payload);
        EXPECT_FALSE(decoder.next());
        EXPECT_EQ(decoder.pending(), 0u);
        const v1::Envelope expected = loadText(name);
        EXPECT_TRUE(equals(protocol::parseEnvelope(*payload), expected));
        EXPECT_TRUE(
            equals(protocol::parseEnvelope(protocol::checkFrame(frame, protocol::kServerMaxPayload)), expected));
    }
}

TEST(ProtocolVectors, SerialDecodeMatchesText) {
    for (const auto& name : goodVectors()) {
        SCOPED_TRACE(name);
        const std::string line = readFile(kVectors / (name + ".serial.bin"));
        ASSERT_FALSE(line.empty());
        EXPECT_EQ(line.back(), '\0');
        EXPECT_EQ(std::count(line.begin(), line.end(), '\0'), 1);
        const std::vector<Result> results = serialDecodeAll(line);
        ASSERT_EQ(results.size(), 1u);
        ASSERT_TRUE(std::holds_alternative<std::string>(results[0])) << std::get<ProtocolError>(results[0]).what();
        EXPECT_TRUE(equals(protocol::parseEnvelope(std::get<std::string>(results[0])), loadText(name)));
    }
}

TEST(ProtocolVectors, SerialEncodeMatches) {
    for (const auto& name : goodVectors()) {
        SCOPED_TRACE(name);
        EXPECT_BYTES_EQ(protocol::encodeSerialFrame(loadText(name)), readFile(kVectors / (name + ".serial.bin")));
    }
}

TEST(ProtocolVectors, BadVectorsGiveTheirCodes) {
    const auto bad = badVectors();
    ASSERT_GE(bad.size(), 9u);
    for (const auto& name : bad) {
        if (!fs::exists(kVectors / "bad" / (name + ".bin"))) continue;  // serial only
        SCOPED_TRACE(name);
        const std::string frame = readFile(kVectors / "bad" / (name + ".bin"));
        const v1::ErrorCode code = expectedCode(name);
        const bool framing = code != v1::ERROR_CODE_MALFORMED_MESSAGE && code != v1::ERROR_CODE_UNKNOWN_MESSAGE;
        try {
            protocol::parseEnvelope(protocol::checkFrame(frame, protocol::kServerMaxPayload));
            ADD_FAILURE() << "no error";
        } catch (const ProtocolError& e) {
            EXPECT_EQ(e.code(), code) << e.what();
            EXPECT_EQ(e.losesSync(), framing) << e.what();
        }
        // A stream decoder gives the same, except that it waits for the rest of a truncated frame.
        protocol::StreamDecoder decoder(protocol::kServerMaxPayload);
        decoder.feed(frame.data(), frame.size());
        if (name == "truncated") {
            EXPECT_FALSE(decoder.next());
            EXPECT_EQ(decoder.pending(), frame.size());
            continue;
        }
        try {
            const std::optional<std::string> payload = decoder.next();
            ASSERT_TRUE(payload);
            protocol::parseEnvelope(*payload);
            ADD_FAILURE() << "no error";
        } catch (const ProtocolError& e) {
            EXPECT_EQ(e.code(), code) << e.what();
        }
    }
}

TEST(ProtocolVectors, BadSerialVectorsGiveTheirCodes) {
    for (const auto& name : badVectors()) {
        SCOPED_TRACE(name);
        std::vector<Result> results = serialDecodeAll(readFile(kVectors / "bad" / (name + ".serial.bin")));
        ASSERT_EQ(results.size(), 1u);
        if (const auto* payload = std::get_if<std::string>(&results[0])) {
            try {
                protocol::parseEnvelope(*payload);
                ADD_FAILURE() << "no error";
                continue;
            } catch (const ProtocolError& e) {
                results[0] = e;
            }
        }
        EXPECT_EQ(std::get<ProtocolError>(results[0]).code(), expectedCode(name))
            << std::get<ProtocolError>(results[0]).what();
    }
}

TEST(ProtocolVectors, UnknownMessageNamesItsField) {
    const std::string frame = readFile(kVectors / "bad" / "unknown_message.bin");
    try {
        protocol::parseEnvelope(protocol::checkFrame(frame, protocol::kServerMaxPayload));
        FAIL() << "no error";
    } catch (const ProtocolError& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_UNKNOWN_MESSAGE);
        EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
    }
}

TEST(ProtocolCrc, CheckValue) {
    EXPECT_EQ(protocol::crc32c("123456789"), 0xE3069283u);
    EXPECT_EQ(protocol::crc32c(""), 0u);
}

TEST(ProtocolEnvelope, BytesByHand) {
    // Envelope{request_id: 7, get_config{sonar: "fls"}}: tag = field << 3 | wire type.
    const std::string expected(
        "\x08\x07"
        "\x62\x05"
        "\x0a\x03"
        "fls",
        9);
    v1::Envelope message;
    message.set_request_id(7);
    message.mutable_get_config()->set_sonar("fls");
    const std::string frame = protocol::encodeFrame(message);
    ASSERT_EQ(frame.size(), 8 + expected.size() + 4);
    EXPECT_EQ(frame.substr(0, 8), std::string("SN\x01\x00\x09\x00\x00\x00", 8));
    EXPECT_BYTES_EQ(frame.substr(8, expected.size()), expected);
    EXPECT_TRUE(equals(protocol::parseEnvelope(expected), message));
}

TEST(ProtocolCobs, RoundTripEdgeCases) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"empty", ""},
        {"one zero", std::string(1, '\0')},
        {"all zeros", std::string(300, '\0')},
        {"253 run", std::string(253, '\x01')},
        {"254 run", std::string(254, '\x02')},
        {"255 run", std::string(255, '\x03')},
        {"256 run", std::string(256, '\x04')},
        {"508 run", std::string(508, '\x05')},
        {"254 run then zero", std::string(254, '\x06') + '\0'},
        {"zero then 254 run", '\0' + std::string(254, '\x07')},
    };
    for (const auto& [what, data] : cases) {
        SCOPED_TRACE(what);
        const std::string encoded = protocol::cobsEncode(data);
        EXPECT_EQ(encoded.find('\0'), std::string::npos);
        EXPECT_LE(encoded.size(), data.size() + data.size() / 254 + 2);
        EXPECT_BYTES_EQ(protocol::cobsDecode(encoded), data);
        // The form the Python side (and the vectors) use decodes the same.
        EXPECT_BYTES_EQ(protocol::cobsDecode(cobsByHand(data)), data);
    }
}

TEST(ProtocolCobs, EncodeMatchesPythonAtBlockEnds) {
    // Data whose last run is not a multiple of 254: both forms agree.
    for (const std::size_t n : {0, 1, 253, 255, 256, 300}) {
        SCOPED_TRACE(n);
        const std::string data(n, '\x09');
        EXPECT_BYTES_EQ(protocol::cobsEncode(data), cobsByHand(data));
    }
    // A final full block (254 or 508 bytes, no zero after): the `cobs` package ends there, as
    // error_long.serial.bin does.
    for (const std::size_t n : {254, 508}) {
        SCOPED_TRACE(n);
        const std::string data(n, '\x09');
        EXPECT_BYTES_EQ(protocol::cobsEncode(data), cobsByHand(data));
    }
}

TEST(ProtocolCobs, DecodeRefusesBadCodes) {
    EXPECT_THROW(protocol::cobsDecode(std::string("\x09SN\x01", 4)), ProtocolError);
    EXPECT_THROW(protocol::cobsDecode(std::string("\x03S\x00", 3)), ProtocolError);
}

TEST(ProtocolStream, ByteByByte) {
    std::string stream;
    std::vector<v1::Envelope> expected;
    for (const auto& name : goodVectors()) {
        stream += readFile(kVectors / (name + ".bin"));
        expected.push_back(loadText(name));
    }
    protocol::StreamDecoder decoder(protocol::kClientMaxPayload);
    std::vector<std::string> got;
    for (const char c : stream) {
        decoder.feed(&c, 1);
        while (auto payload = decoder.next()) got.push_back(*payload);
    }
    EXPECT_EQ(decoder.pending(), 0u);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(equals(protocol::parseEnvelope(got[i]), expected[i])) << i;

    protocol::StreamDecoder whole(protocol::kClientMaxPayload);
    whole.feed(stream.data(), stream.size());
    for (const auto& payload : got) {
        const auto next = whole.next();
        ASSERT_TRUE(next);
        EXPECT_EQ(*next, payload);
    }
    EXPECT_FALSE(whole.next());
}

TEST(ProtocolStream, FrameTooLongFromTheHeaderAlone) {
    const std::string header("SN\x01\x00\xff\xff\xff\xff", 8);
    for (const std::uint32_t limit : {protocol::kServerMaxPayload, protocol::kClientMaxPayload}) {
        protocol::StreamDecoder decoder(limit);
        decoder.feed(header.data(), header.size());
        try {
            decoder.next();
            FAIL() << "no error";
        } catch (const ProtocolError& e) {
            EXPECT_EQ(e.code(), v1::ERROR_CODE_FRAME_TOO_LONG);
            EXPECT_TRUE(e.losesSync());
        }
    }
    EXPECT_EQ(readFile(kVectors / "bad" / "too_long.bin").substr(0, 8), header);
}

TEST(ProtocolSerial, ByteByByte) {
    std::string line;
    std::vector<v1::Envelope> expected;
    for (const auto& name : goodVectors()) {
        line += readFile(kVectors / (name + ".serial.bin"));
        expected.push_back(loadText(name));
    }
    protocol::SerialDecoder decoder(protocol::kClientMaxPayload);
    std::vector<std::string> got;
    for (const char c : line) {
        decoder.feed(&c, 1);
        while (auto payload = decoder.next()) got.push_back(*payload);
    }
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(equals(protocol::parseEnvelope(got[i]), expected[i])) << i;
}

TEST(ProtocolSerial, ResyncsAfterNoise) {
    std::mt19937 rng(1234);
    std::string noise;
    for (int i = 0; i < 300; ++i) noise += char(1 + rng() % 255);  // line noise, then a delimiter
    std::string frame = readFile(kVectors / "sonar_frame_u16.bin");
    frame[40] ^= 0x10;  // one flipped bit in the payload: valid COBS, wrong CRC
    const std::string damaged = protocol::cobsEncode(frame) + '\0';
    const std::string good = readFile(kVectors / "stats.serial.bin");
    const std::vector<Result> results = serialDecodeAll(noise + '\0' + damaged + '\0' + '\0' + good);
    ASSERT_EQ(results.size(), 3u);  // the noise, the damaged frame, the good frame
    ASSERT_TRUE(std::holds_alternative<ProtocolError>(results[0]));
    EXPECT_TRUE(std::get<ProtocolError>(results[0]).losesSync());
    ASSERT_TRUE(std::holds_alternative<ProtocolError>(results[1]));
    EXPECT_EQ(std::get<ProtocolError>(results[1]).code(), v1::ERROR_CODE_BAD_CRC);
    ASSERT_TRUE(std::holds_alternative<std::string>(results[2]));
    EXPECT_TRUE(equals(protocol::parseEnvelope(std::get<std::string>(results[2])), loadText("stats")));
}

TEST(ProtocolSerial, GarbageBeforeAFrameCostsThatFrameOnly) {
    std::mt19937 rng(99);
    std::string garbage;
    for (int i = 0; i < 17; ++i) garbage += char(1 + rng() % 255);
    const std::string line =
        garbage + readFile(kVectors / "hello.serial.bin") + readFile(kVectors / "get_config.serial.bin");
    const std::vector<Result> results = serialDecodeAll(line);
    ASSERT_EQ(results.size(), 2u);
    ASSERT_TRUE(std::holds_alternative<ProtocolError>(results[0]));
    EXPECT_TRUE(std::get<ProtocolError>(results[0]).losesSync());
    ASSERT_TRUE(std::holds_alternative<std::string>(results[1]));
    EXPECT_TRUE(equals(protocol::parseEnvelope(std::get<std::string>(results[1])), loadText("get_config")));
}

}  // namespace

TEST(ProtocolCrc, HardwareAndPortablePathsAgree) {
    std::mt19937 random(7);
    for (std::size_t size : {0u, 1u, 7u, 8u, 9u, 63u, 64u, 1000u, 1u << 20}) {
        std::string bytes(size, '\0');
        for (char& c : bytes) c = char(random());
        EXPECT_EQ(protocol::crc32c(bytes), protocol::crc32cPortable(bytes)) << size;
    }
    EXPECT_EQ(protocol::crc32cPortable("123456789"), 0xE3069283u);
}
