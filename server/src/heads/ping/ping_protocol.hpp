// The Blue Robotics Ping protocol, shared by the Ping360 and the Ping1D:
// framing, a resynchronising parser and the common messages (ids 1-999).
// Each device's own messages live with its head. Pure: no sockets.
// Layouts and ids: server/src/heads/ping/messages.json, which a test checks
// these codecs against; docs/wire-formats.md §1 explains them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace sonarsim::heads::ping {

namespace id {
constexpr std::uint16_t Ack = 1;
constexpr std::uint16_t Nack = 2;
constexpr std::uint16_t AsciiText = 3;
constexpr std::uint16_t DeviceInformation = 4;
constexpr std::uint16_t ProtocolVersion = 5;
constexpr std::uint16_t GeneralRequest = 6;
}  // namespace id

// One frame: 'B' 'R', u16 payload length, u16 id, src, dst, payload,
// u16 checksum, all little-endian.
struct Message {
    std::uint16_t id = 0;
    std::uint8_t src = 0, dst = 0;
    std::string payload;
};

// The frame's bytes; the checksum is the plain byte sum of everything
// before it, modulo 2^16. Throws std::length_error for a payload over 65535.
std::string encode(const Message& m);

// Bytes in, frames out. Hunts for 'B' 'R' and skips anything between frames
// (the auto-baud 'U's, line noise). A frame with a bad checksum or a length
// over the bound gives up only its first byte, so a good frame hidden
// behind a false start is still found.
class Parser {
public:
    struct Counters {
        std::uint64_t junkBytes = 0;     // every byte discarded, false starts included
        std::uint64_t badChecksums = 0;  // candidate frames refused for their checksum
        std::uint64_t overlong = 0;      // candidate frames refused for their length
        // Runs of 'U' between frames: the auto-baud sequence a client sends
        // after a line break, which is itself invisible on a pty.
        std::uint64_t autobaudRuns = 0;
    };

    // Frames with a longer payload than `maxPayload` (the device's biggest) are refused.
    explicit Parser(std::size_t maxPayload) : maxPayload_(maxPayload) {}

    void feed(const char* data, std::size_t size) { buffer_.append(data, size); }
    // The next whole frame, or nothing until more bytes come.
    std::optional<Message> next();
    const Counters& counters() const { return counters_; }

private:
    void skipByte();

    std::size_t maxPayload_;
    std::string buffer_;
    std::size_t at_ = 0;  // bytes of buffer_ already consumed
    bool inUs_ = false;   // the last byte skipped was a 'U'
    Counters counters_;
};

// A payload whose length does not fit its message; the text names the
// message, the length expected and the length got.
class LayoutError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Typed payloads. encode() gives the payload bytes; decode() throws
// LayoutError. Field names follow the spec in camelCase.

struct Ack {
    static constexpr std::uint16_t id = id::Ack;
    std::uint16_t ackedId = 0;
    std::string encode() const;
    static Ack decode(const std::string& payload);
};

struct Nack {
    static constexpr std::uint16_t id = id::Nack;
    std::uint16_t nackedId = 0;
    std::string text;  // ASCII, the rest of the payload, no terminator
    std::string encode() const;
    static Nack decode(const std::string& payload);
};

struct DeviceInformation {
    static constexpr std::uint16_t id = id::DeviceInformation;
    std::uint8_t deviceType = 0;  // 0 unknown, 1 Ping1D, 2 Ping360
    std::uint8_t deviceRevision = 0;
    std::uint8_t firmwareMajor = 0, firmwareMinor = 0, firmwarePatch = 0;
    std::string encode() const;
    static DeviceInformation decode(const std::string& payload);
};

struct ProtocolVersion {
    static constexpr std::uint16_t id = id::ProtocolVersion;
    std::uint8_t major = 0, minor = 0, patch = 0;
    std::string encode() const;
    static ProtocolVersion decode(const std::string& payload);
};

struct GeneralRequest {
    static constexpr std::uint16_t id = id::GeneralRequest;
    std::uint16_t requestedId = 0;
    std::string encode() const;
    static GeneralRequest decode(const std::string& payload);
};

// A typed payload as a frame.
template <typename T>
Message message(const T& body, std::uint8_t src = 0, std::uint8_t dst = 0) {
    return Message{T::id, src, dst, body.encode()};
}

}  // namespace sonarsim::heads::ping
