// The Blueprint Subsea Oculus M-series wire messages: the 16-byte header,
// SimpleFire v1/v2 (host → sonar), SimplePingResult v1/v2 (sonar → host)
// and the UDP OculusStatusMsg; little-endian, packed, at the offsets of
// docs/wire-formats.md §2 (Oculus.h of Blueprint's SDK, as
// shipped in liboculus). A resynchronising parser frames the TCP stream.
// Pure: no sockets.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sonarsim::heads::oculus {

// OCULUS_CHECK_ID: wire bytes 53 4F (§2.2).
constexpr std::uint16_t kOculusId = 0x4F53;

// OculusMessageType (§2.2). A message with another id is taken for a false start.
namespace id {
constexpr std::uint16_t SimpleFire = 0x15;
constexpr std::uint16_t PingResult = 0x22;
constexpr std::uint16_t SimplePingResult = 0x23;
constexpr std::uint16_t UserConfig = 0x55;
constexpr std::uint16_t Logs = 0x80;
constexpr std::uint16_t Dummy = 0xFF;
}  // namespace id

bool isKnownMessage(std::uint16_t msgId);

// Sizes of the packed structs (§2.2–2.5).
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kFireV1Size = 53;
constexpr std::size_t kFireV2Size = 89;
constexpr std::size_t kResultV1Size = 122;
constexpr std::size_t kResultV2Size = 202;
constexpr std::size_t kStatusSize = 142;

// SimpleFire flags (§2.3; liboculus Constants.h FlagBits).
namespace flag {
constexpr std::uint8_t RangeInMetres = 0x01;  // else range is a percentage of the mode's maximum
constexpr std::uint8_t Data16Bit = 0x02;      // else 8-bit samples
constexpr std::uint8_t SendGain = 0x04;       // a 4-byte gain leads each image row
constexpr std::uint8_t SimpleReturn = 0x08;
constexpr std::uint8_t Beams512 = 0x40;  // else 256 beams
}  // namespace flag

// PingRateType (Oculus.h): 0-4 ask for at most OculusHead::kPingRateHz[pingRate]; 5 stops.
namespace ping_rate {
constexpr std::uint8_t Standby = 5;
}  // namespace ping_rate

// Bytes that do not fit the message they claim to be; the text names the
// message, the length expected and the length got.
class LayoutError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// SimpleFire and SimplePingResult come in two layouts, told apart by the
// header's msgVersion: 2 is v2, anything else v1 (older clients send 0;
// liboculus sends v2 by default, docs/wire-formats.md §2.3).
enum class Version { V1 = 1, V2 = 2 };

struct Header {
    std::uint16_t oculusId = kOculusId;
    std::uint16_t srcDeviceId = 0;
    std::uint16_t dstDeviceId = 0;
    std::uint16_t msgId = 0;
    std::uint16_t msgVersion = 0;
    std::uint32_t payloadSize = 0;  // bytes after the header
    std::uint16_t spare2 = 0;

    std::string encode() const;
    // The first 16 bytes of `message`; throws LayoutError when it is shorter.
    static Header decode(const std::string& message);
};

// What a fire asks for: SimpleFire from offset 16 on. Its v2 fields
// (extFlags, reserved) are on the wire only in v2.
struct FireSettings {
    std::uint8_t masterMode = 0;  // 1 low frequency, 2 high frequency
    std::uint8_t pingRate = 0;    // ping_rate::*
    std::uint8_t networkSpeed = 0xFF;
    std::uint8_t gammaCorrection = 0;
    std::uint8_t flags = 0;  // flag::*
    double range = 0.0;      // m, or % of the mode's maximum (v2 calls it rangePercent)
    double gainPercent = 0.0;
    double speedOfSound = 0.0;  // m/s; 0: computed from the salinity
    double salinity = 0.0;      // ppt
    std::uint32_t extFlags = 0;
    std::array<std::uint32_t, 8> reserved{};

    bool operator==(const FireSettings& o) const;
    bool operator!=(const FireSettings& o) const { return !(*this == o); }
};

struct SimpleFire {
    Header head;  // msgId 0x15; msgVersion picks the layout
    FireSettings settings;

    Version version() const { return head.msgVersion == 2 ? Version::V2 : Version::V1; }
    // 53 (v1) or 89 (v2) bytes; msgId and payloadSize are set from the layout.
    std::string encode() const;
    // A whole message (header included). Throws LayoutError unless it is a
    // SimpleFire whose length is exactly its layout's.
    static SimpleFire decode(const std::string& message);
};

// The sonar's answer to a fire: the fire as applied, the ping's facts, the
// bearing table and the image. The image is nRanges rows, row 0 nearest;
// each row is nBeams samples in bearing order, 1 byte (dataSize 0) or 2
// bytes little-endian (dataSize 1), led by a float32 gain when the fire's
// flags have SendGain (rowGains, one per row; empty otherwise).
struct SimplePingResult {
    Version version = Version::V1;
    Header head;  // src/dst device ids; msgId, msgVersion and payloadSize are set by encode()
    FireSettings fire;
    std::uint32_t pingId = 0;
    std::uint32_t status = 0;
    double frequency = 0.0;                         // Hz
    double temperature = 0.0;                       // °C
    double pressure = 0.0;                          // bar
    double heading = 0.0, pitch = 0.0, roll = 0.0;  // degrees; v2 only
    double speedOfSoundUsed = 0.0;                  // m/s
    // v2: an f64, s since power-up; v1: a u32 (its unit unstated in
    // Oculus.h), so encode() sends it rounded to a whole number.
    double pingStartTime = 0.0;
    std::uint8_t dataSize = 0;     // 0 8-bit, 1 16-bit
    double rangeResolution = 0.0;  // m per row
    std::uint16_t nRanges = 0, nBeams = 0;
    std::array<std::uint32_t, 4> spare{};  // v2 only
    std::vector<std::int16_t> bearings;    // 0.01° each, nBeams of them
    std::vector<float> rowGains;           // nRanges when fire.flags has SendGain
    std::string samples;                   // nRanges · nBeams · (dataSize + 1) bytes, without the gains
    // As on the wire; encode() computes them (§2.4), decode() keeps what came.
    std::uint32_t imageOffset = 0, imageSize = 0, messageSize = 0;

    std::size_t structSize() const { return version == Version::V2 ? kResultV2Size : kResultV1Size; }
    std::size_t bytesPerSample() const { return dataSize + 1u; }
    // The whole message: the struct, the bearings, then the image at
    // imageOffset = struct + 2 · nBeams; imageSize = nRanges · (nBeams ·
    // bytes + 4 · gain flag); messageSize = imageOffset + imageSize;
    // payloadSize = messageSize − 16. Throws std::invalid_argument when
    // bearings, rowGains or samples do not fit nBeams and nRanges.
    std::string encode() const;
    // Throws LayoutError for a message whose sizes disagree (the checks
    // liboculus and the Oculus SDK make, §2.4) or that is cut short.
    static SimplePingResult decode(const std::string& message);
};

// OculusStatusMsg (§2.5), broadcast on UDP 52102.
struct StatusMessage {
    Header head;
    std::uint32_t deviceId = 0;
    std::uint16_t deviceType = 0;                // 1 imaging sonar
    std::uint16_t partNumber = 0;                // OculusPartNumberType
    std::uint32_t status = 0;                    // bits 0-2 master status; 3 = MainRun
    std::array<std::uint32_t, 6> versionInfo{};  // fwVersion0, fwDate0, fwVersion1, fwDate1, fwVersion2, fwDate2
    std::array<std::uint8_t, 4> ipAddr{};        // in network order: a.b.c.d is {a, b, c, d}
    std::array<std::uint8_t, 4> ipMask{};
    std::array<std::uint8_t, 4> connectedIpAddr{};
    std::array<std::uint8_t, 6> macAddr{};
    std::array<double, 8> temperatures{};
    double pressure = 0.0;

    // 142 bytes; payloadSize is set to 126.
    std::string encode() const;
    static StatusMessage decode(const std::string& datagram);  // throws LayoutError unless 142 bytes
};

// The TCP byte stream in, whole messages (header and payload) out. Syncs on
// 0x53 0x4F, as liboculus does; bytes before a sync are skipped. A header
// whose payloadSize is over the bound gives up only its first byte, and so
// does a message the caller rejects (rejectLast), so a good message hidden
// behind a false start is still found.
class Parser {
public:
    struct Counters {
        std::uint64_t junkBytes = 0;  // every byte skipped, false starts included
        std::uint64_t oversized = 0;  // headers refused for their payloadSize
        std::uint64_t rejected = 0;   // messages handed back by rejectLast()
    };

    explicit Parser(std::size_t maxPayload) : maxPayload_(maxPayload) {}

    void feed(const char* data, std::size_t size) { buffer_.append(data, size); }
    // The next whole message, or nothing until more bytes come.
    std::optional<std::string> next();
    // The message next() returned last was not one: resume the hunt one byte after its start.
    void rejectLast();
    const Counters& counters() const { return counters_; }

private:
    void skipByte();

    std::size_t maxPayload_;
    std::string buffer_;
    std::size_t at_ = 0;               // bytes of buffer_ already consumed
    std::optional<std::size_t> last_;  // where the message next() returned last began
    Counters counters_;
};

}  // namespace sonarsim::heads::oculus
