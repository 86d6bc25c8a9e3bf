// The Oculus M-series codec and head: byte layouts built by hand from
// docs/wire-formats.md §2, the stream parser's resync, and what the head
// pings and answers for each fire.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "heads/oculus/oculus_head.hpp"
#include "heads/oculus/oculus_messages.hpp"
#include "heads/oculus/oculus_status.hpp"
#include "sonar/presets.hpp"

using namespace sonarsim;
using namespace sonarsim::heads::oculus;
using sonarsim::heads::PingOrder;
using sonarsim::heads::Reaction;

namespace {

// Little-endian fields put at and read from explicit offsets, byte by byte.
struct Bytes {
    std::string b;
    explicit Bytes(std::size_t size) : b(size, '\0') {}
    Bytes& le(std::size_t at, std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) b.at(at + i) = char((v >> (8 * i)) & 0xFF);
        return *this;
    }
    Bytes& u8(std::size_t at, std::uint8_t v) { return le(at, v, 1); }
    Bytes& u16(std::size_t at, std::uint16_t v) { return le(at, v, 2); }
    Bytes& u32(std::size_t at, std::uint32_t v) { return le(at, v, 4); }
    Bytes& f64(std::size_t at, double v) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, 8);
        return le(at, bits, 8);
    }
};

std::uint64_t le(const std::string& s, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(std::uint8_t(s.at(at + i))) << (8 * i);
    return v;
}
std::uint8_t u8At(const std::string& s, std::size_t at) { return std::uint8_t(le(s, at, 1)); }
std::uint16_t u16At(const std::string& s, std::size_t at) { return std::uint16_t(le(s, at, 2)); }
std::int16_t i16At(const std::string& s, std::size_t at) { return std::int16_t(u16At(s, at)); }
std::uint32_t u32At(const std::string& s, std::size_t at) { return std::uint32_t(le(s, at, 4)); }
double f64At(const std::string& s, std::size_t at) {
    const std::uint64_t bits = le(s, at, 8);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
}
float f32At(const std::string& s, std::size_t at) {
    const std::uint32_t bits = u32At(s, at);
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
}

// A SimpleFire laid out by hand at §2.3's offsets.
std::string fireBytes(int version, std::uint8_t mode, std::uint8_t rate, std::uint8_t flags, double range,
                      double gain = 50.0, double soundSpeed = 1500.0, double salinity = 35.0) {
    const std::size_t size = version == 2 ? 89 : 53;
    Bytes m(size);
    m.u16(0, 0x4F53).u16(2, 0).u16(4, 7892).u16(6, 0x15).u16(8, version == 2 ? 2 : 0).u32(10, std::uint32_t(size - 16));
    m.u8(16, mode).u8(17, rate).u8(18, 0xFF).u8(19, 127).u8(20, flags);
    m.f64(21, range).f64(29, gain).f64(37, soundSpeed).f64(45, salinity);
    return m.b;
}

constexpr std::uint8_t kMetres = flag::RangeInMetres | flag::SimpleReturn;

// The frame the renderer would hand back for `order`: its fan's beams and
// bins, energy(b, k) in each cell.
template <typename F>
sonar::SonarFrame frameFor(const PingOrder& order, F energy) {
    const auto& fan = order.fan;
    sonar::SonarFrame f;
    f.soundSpeed = fan.soundSpeed;
    for (int b = 0; b < fan.beams; ++b)
        f.beamAzimuths.push_back(float(-fan.fovHorizontal / 2 + (b + 0.5) * fan.beamSpacing()));
    for (int k = 0; k < fan.bins; ++k) f.binRanges.push_back(float(fan.minRange + (k + 0.5) * fan.binLength()));
    for (int b = 0; b < fan.beams; ++b)
        for (int k = 0; k < fan.bins; ++k) f.data.push_back(energy(b, k));
    return f;
}

sonar::SonarFrame quietFrame(const PingOrder& order) {
    return frameFor(order, [](int, int) { return 0.0f; });
}

// The one order a fire gives.
PingOrder orderOf(OculusHead& head, const std::string& bytes) {
    const Reaction r = head.receive(bytes);
    EXPECT_TRUE(r.messages.empty());
    EXPECT_TRUE(r.ping.has_value());
    return r.ping.value_or(PingOrder{});
}

SimplePingResult answerOf(const Reaction& r) {
    EXPECT_EQ(r.messages.size(), 1u);
    return SimplePingResult::decode(r.messages.at(0));
}

const double kDb = std::pow(10.0, 0.1);  // energy ratio of 1 dB

}  // namespace

// --- Layouts -----------------------------------------------------------

TEST(OculusLayout, StructSizesAreTheSdks) {
    SimpleFire v1;
    EXPECT_EQ(v1.encode().size(), 53u);
    SimpleFire v2;
    v2.head.msgVersion = 2;
    EXPECT_EQ(v2.encode().size(), 89u);
    SimplePingResult r1;
    EXPECT_EQ(r1.encode().size(), 122u);
    SimplePingResult r2;
    r2.version = Version::V2;
    EXPECT_EQ(r2.encode().size(), 202u);
    EXPECT_EQ(StatusMessage{}.encode().size(), 142u);
}

TEST(OculusLayout, HeaderBytes) {
    Header h;
    h.srcDeviceId = 0x0102;
    h.dstDeviceId = 7892;
    h.msgId = 0x15;
    h.msgVersion = 2;
    h.payloadSize = 0x01020304;
    h.spare2 = 0xBEEF;
    const std::string expected("\x53\x4F\x02\x01\xD4\x1E\x15\x00\x02\x00\x04\x03\x02\x01\xEF\xBE", 16);
    EXPECT_EQ(h.encode(), expected);
    const Header back = Header::decode(expected);
    EXPECT_EQ(back.oculusId, 0x4F53);
    EXPECT_EQ(back.payloadSize, 0x01020304u);
    EXPECT_EQ(back.spare2, 0xBEEF);
}

TEST(OculusLayout, FireV1DecodesFromHandBuiltBytesAndEncodesThemBack) {
    const std::string bytes = fireBytes(1, 2, 1, 0x5B, 12.5, 63.0, 1487.5, 31.0);
    const SimpleFire f = SimpleFire::decode(bytes);
    EXPECT_EQ(f.version(), Version::V1);
    EXPECT_EQ(f.head.dstDeviceId, 7892);
    EXPECT_EQ(f.head.payloadSize, 37u);
    EXPECT_EQ(f.settings.masterMode, 2);
    EXPECT_EQ(f.settings.pingRate, 1);
    EXPECT_EQ(f.settings.networkSpeed, 0xFF);
    EXPECT_EQ(f.settings.gammaCorrection, 127);
    EXPECT_EQ(f.settings.flags, 0x5B);
    EXPECT_EQ(f.settings.range, 12.5);
    EXPECT_EQ(f.settings.gainPercent, 63.0);
    EXPECT_EQ(f.settings.speedOfSound, 1487.5);
    EXPECT_EQ(f.settings.salinity, 31.0);
    EXPECT_EQ(f.encode(), bytes);
}

TEST(OculusLayout, FireV2CarriesExtFlagsAndReserved) {
    Bytes m(89);
    m.b = fireBytes(2, 1, 2, 0x49, 40.0);
    m.u32(53, 0xA1B2C3D4).u32(57, 1).u32(61, 2).u32(85, 9);
    const SimpleFire f = SimpleFire::decode(m.b);
    EXPECT_EQ(f.version(), Version::V2);
    EXPECT_EQ(f.head.payloadSize, 73u);
    EXPECT_EQ(f.settings.masterMode, 1);
    EXPECT_EQ(f.settings.range, 40.0);
    EXPECT_EQ(f.settings.extFlags, 0xA1B2C3D4u);
    EXPECT_EQ(f.settings.reserved[0], 1u);
    EXPECT_EQ(f.settings.reserved[1], 2u);
    EXPECT_EQ(f.settings.reserved[7], 9u);
    EXPECT_EQ(f.encode(), m.b);
}

TEST(OculusLayout, FireOfTheWrongSizeForItsVersionIsALayoutError) {
    std::string v2 = fireBytes(2, 1, 0, kMetres, 10.0);
    std::string v1sized = v2.substr(0, 53);
    Bytes fixed(53);
    fixed.b = v1sized;
    fixed.u32(10, 37);  // a consistent header, but msgVersion 2 wants 89 bytes
    try {
        SimpleFire::decode(fixed.b);
        FAIL() << "decoded";
    } catch (const LayoutError& e) {
        EXPECT_STREQ(e.what(), "simple_fire v2: message is 53 bytes, expected 89");
    }
    Bytes lying(53);
    lying.b = fireBytes(1, 1, 0, kMetres, 10.0);
    lying.u32(10, 40);
    EXPECT_THROW(SimpleFire::decode(lying.b), LayoutError);
    Bytes notAFire(53);
    notAFire.b = fireBytes(1, 1, 0, kMetres, 10.0);
    notAFire.u16(6, 0x23);
    EXPECT_THROW(SimpleFire::decode(notAFire.b), LayoutError);
}

namespace {

// A result with every field distinct, 3 beams × 2 rows of 16-bit samples with gains.
SimplePingResult sampleResult(Version v) {
    SimplePingResult p;
    p.version = v;
    p.head.srcDeviceId = 1;
    p.head.dstDeviceId = 7;
    p.fire.masterMode = 2;
    p.fire.pingRate = 3;
    p.fire.networkSpeed = 0xFE;
    p.fire.gammaCorrection = 0x7F;
    p.fire.flags = flag::RangeInMetres | flag::Data16Bit | flag::SendGain | flag::SimpleReturn;
    p.fire.range = 7.5;
    p.fire.gainPercent = 42.0;
    p.fire.speedOfSound = 1501.0;
    p.fire.salinity = 33.0;
    p.fire.extFlags = 0x11;
    p.fire.reserved[2] = 0x22;
    p.pingId = 0xDEADBEEF;
    p.status = 0x33;
    p.frequency = 1.2e6;
    p.temperature = 11.5;
    p.pressure = 2.25;
    p.heading = 91.0;
    p.pitch = -3.5;
    p.roll = 1.25;
    p.speedOfSoundUsed = 1502.0;
    p.pingStartTime = 12.0;
    p.dataSize = 1;
    p.rangeResolution = 0.0375;
    p.nRanges = 2;
    p.nBeams = 3;
    p.spare = {5, 6, 7, 8};
    p.bearings = {-6500, 0, 6500};
    p.rowGains = {1.5f, 250.0f};
    p.samples = std::string("\x01\x00\x02\x00\x03\x00\x04\x01\x05\x02\x06\xFF", 12);
    return p;
}

}  // namespace

TEST(OculusLayout, ResultV1FieldsSitAtTheReferenceOffsets) {
    const std::string m = sampleResult(Version::V1).encode();
    // 122-byte struct, 3 bearings, 2 rows of (4-byte gain + 3 × 2 bytes).
    const std::uint32_t image = 122 + 6, imageSize = 2 * (4 + 6), total = image + imageSize;
    ASSERT_EQ(m.size(), total);
    EXPECT_EQ(u16At(m, 0), 0x4F53);
    EXPECT_EQ(u16At(m, 2), 1);
    EXPECT_EQ(u16At(m, 4), 7);
    EXPECT_EQ(u16At(m, 6), 0x23);
    EXPECT_EQ(u16At(m, 8), 1);
    EXPECT_EQ(u32At(m, 10), total - 16);
    EXPECT_EQ(u8At(m, 16), 2);
    EXPECT_EQ(u8At(m, 17), 3);
    EXPECT_EQ(u8At(m, 18), 0xFE);
    EXPECT_EQ(u8At(m, 19), 0x7F);
    EXPECT_EQ(u8At(m, 20), 0x0F);
    EXPECT_EQ(f64At(m, 21), 7.5);
    EXPECT_EQ(f64At(m, 29), 42.0);
    EXPECT_EQ(f64At(m, 37), 1501.0);
    EXPECT_EQ(f64At(m, 45), 33.0);
    EXPECT_EQ(u32At(m, 53), 0xDEADBEEFu);
    EXPECT_EQ(u32At(m, 57), 0x33u);
    EXPECT_EQ(f64At(m, 61), 1.2e6);
    EXPECT_EQ(f64At(m, 69), 11.5);
    EXPECT_EQ(f64At(m, 77), 2.25);
    EXPECT_EQ(f64At(m, 85), 1502.0);
    EXPECT_EQ(u32At(m, 93), 12u);
    EXPECT_EQ(u8At(m, 97), 1);
    EXPECT_EQ(f64At(m, 98), 0.0375);
    EXPECT_EQ(u16At(m, 106), 2);
    EXPECT_EQ(u16At(m, 108), 3);
    EXPECT_EQ(u32At(m, 110), image);
    EXPECT_EQ(u32At(m, 114), imageSize);
    EXPECT_EQ(u32At(m, 118), total);
    EXPECT_EQ(i16At(m, 122), -6500);
    EXPECT_EQ(i16At(m, 124), 0);
    EXPECT_EQ(i16At(m, 126), 6500);
    EXPECT_EQ(f32At(m, image), 1.5f);
    EXPECT_EQ(u16At(m, image + 4), 1);
    EXPECT_EQ(u16At(m, image + 8), 3);
    EXPECT_EQ(f32At(m, image + 10), 250.0f);
    EXPECT_EQ(u16At(m, image + 14), 0x0104);
    EXPECT_EQ(u16At(m, image + 18), 0xFF06);
}

TEST(OculusLayout, ResultV2FieldsSitAtTheReferenceOffsets) {
    const std::string m = sampleResult(Version::V2).encode();
    const std::uint32_t image = 202 + 6, imageSize = 2 * (4 + 6), total = image + imageSize;
    ASSERT_EQ(m.size(), total);
    EXPECT_EQ(u16At(m, 8), 2);
    EXPECT_EQ(u32At(m, 10), total - 16);
    EXPECT_EQ(f64At(m, 21), 7.5);
    EXPECT_EQ(u32At(m, 53), 0x11u);
    EXPECT_EQ(u32At(m, 57 + 2 * 4), 0x22u);
    EXPECT_EQ(u32At(m, 89), 0xDEADBEEFu);
    EXPECT_EQ(u32At(m, 93), 0x33u);
    EXPECT_EQ(f64At(m, 97), 1.2e6);
    EXPECT_EQ(f64At(m, 105), 11.5);
    EXPECT_EQ(f64At(m, 113), 2.25);
    EXPECT_EQ(f64At(m, 121), 91.0);
    EXPECT_EQ(f64At(m, 129), -3.5);
    EXPECT_EQ(f64At(m, 137), 1.25);
    EXPECT_EQ(f64At(m, 145), 1502.0);
    EXPECT_EQ(f64At(m, 153), 12.0);
    EXPECT_EQ(u8At(m, 161), 1);
    EXPECT_EQ(f64At(m, 162), 0.0375);
    EXPECT_EQ(u16At(m, 170), 2);
    EXPECT_EQ(u16At(m, 172), 3);
    EXPECT_EQ(u32At(m, 174), 5u);
    EXPECT_EQ(u32At(m, 186), 8u);
    EXPECT_EQ(u32At(m, 190), image);
    EXPECT_EQ(u32At(m, 194), imageSize);
    EXPECT_EQ(u32At(m, 198), total);
    EXPECT_EQ(i16At(m, 202), -6500);
    EXPECT_EQ(f32At(m, image), 1.5f);
    EXPECT_EQ(f32At(m, image + 10), 250.0f);
}

TEST(OculusLayout, ResultRoundTripsThroughOurDecoder) {
    for (const Version v : {Version::V1, Version::V2}) {
        const SimplePingResult p = sampleResult(v);
        const SimplePingResult back = SimplePingResult::decode(p.encode());
        EXPECT_EQ(back.version, v);
        FireSettings sent = p.fire;
        if (v == Version::V1) {  // v1 has no room for the v2 fire fields
            sent.extFlags = 0;
            sent.reserved = {};
        }
        EXPECT_TRUE(back.fire == sent);
        EXPECT_EQ(back.pingId, p.pingId);
        EXPECT_EQ(back.frequency, p.frequency);
        EXPECT_EQ(back.speedOfSoundUsed, p.speedOfSoundUsed);
        EXPECT_EQ(back.pingStartTime, p.pingStartTime);
        EXPECT_EQ(back.rangeResolution, p.rangeResolution);
        EXPECT_EQ(back.nRanges, p.nRanges);
        EXPECT_EQ(back.nBeams, p.nBeams);
        EXPECT_EQ(back.bearings, p.bearings);
        EXPECT_EQ(back.rowGains, p.rowGains);
        EXPECT_EQ(back.samples, p.samples);
        EXPECT_EQ(back.messageSize, p.encode().size());
    }
    // Nor for heading, pitch and roll.
    EXPECT_EQ(SimplePingResult::decode(sampleResult(Version::V1).encode()).heading, 0.0);
}

TEST(OculusLayout, ResultWithoutGainsHasPlainRows) {
    SimplePingResult p = sampleResult(Version::V1);
    p.fire.flags &= std::uint8_t(~flag::SendGain);
    p.rowGains.clear();
    const std::string m = p.encode();
    EXPECT_EQ(u32At(m, 114), 12u);  // 2 rows × 3 beams × 2 bytes
    EXPECT_EQ(m.substr(128), p.samples);
    p.rowGains = {1.0f};
    EXPECT_THROW(p.encode(), std::invalid_argument);
}

TEST(OculusLayout, ResultWhoseSizesDisagreeIsALayoutError) {
    const std::string good = sampleResult(Version::V1).encode();
    Bytes badImageSize(good.size());
    badImageSize.b = good;
    badImageSize.u32(114, 21);
    EXPECT_THROW(SimplePingResult::decode(badImageSize.b), LayoutError);
    EXPECT_THROW(SimplePingResult::decode(good.substr(0, good.size() - 1)), LayoutError);
    Bytes offsetInBearings(good.size());
    offsetInBearings.b = good;
    offsetInBearings.u32(110, 122);
    EXPECT_THROW(SimplePingResult::decode(offsetInBearings.b), LayoutError);
}

TEST(OculusLayout, StatusFieldsSitAtTheReferenceOffsets) {
    StatusMessage s;
    s.deviceId = 0x01020304;
    s.deviceType = 1;
    s.partNumber = 1042;
    s.status = 3;
    s.versionInfo = {10, 11, 12, 13, 14, 15};
    s.ipAddr = {192, 168, 2, 3};
    s.ipMask = {255, 255, 255, 0};
    s.connectedIpAddr = {192, 168, 2, 9};
    s.macAddr = {1, 2, 3, 4, 5, 6};
    s.temperatures = {20.5, 0, 0, 0, 0, 0, 0, 27.25};
    s.pressure = 1.5;
    const std::string m = s.encode();
    ASSERT_EQ(m.size(), 142u);
    EXPECT_EQ(u16At(m, 0), 0x4F53);
    EXPECT_EQ(u32At(m, 10), 126u);
    EXPECT_EQ(u32At(m, 16), 0x01020304u);
    EXPECT_EQ(u16At(m, 20), 1);
    EXPECT_EQ(u16At(m, 22), 1042);
    EXPECT_EQ(u32At(m, 24), 3u);
    EXPECT_EQ(u32At(m, 28), 10u);
    EXPECT_EQ(u32At(m, 48), 15u);
    EXPECT_EQ(m.substr(52, 4), std::string("\xC0\xA8\x02\x03", 4));
    EXPECT_EQ(m.substr(56, 4), std::string("\xFF\xFF\xFF\x00", 4));
    EXPECT_EQ(m.substr(60, 4), std::string("\xC0\xA8\x02\x09", 4));
    EXPECT_EQ(m.substr(64, 6), std::string("\x01\x02\x03\x04\x05\x06", 6));
    EXPECT_EQ(f64At(m, 70), 20.5);
    EXPECT_EQ(f64At(m, 126), 27.25);
    EXPECT_EQ(f64At(m, 134), 1.5);
    const StatusMessage back = StatusMessage::decode(m);
    EXPECT_EQ(back.partNumber, 1042);
    EXPECT_EQ(back.ipAddr, s.ipAddr);
    EXPECT_THROW(StatusMessage::decode(m + "x"), LayoutError);
}

TEST(OculusStatus, DatagramOfEachModel) {
    const std::string m750 = statusDatagram(Model::M750d, "127.0.0.1");
    ASSERT_EQ(m750.size(), 142u);
    EXPECT_EQ(m750.substr(0, 2), "\x53\x4F");
    EXPECT_EQ(u32At(m750, 10), 126u);
    EXPECT_EQ(u32At(m750, 16), kDeviceId);
    EXPECT_EQ(u16At(m750, 20), 1);                                      // imaging sonar
    EXPECT_EQ(u16At(m750, 22), 1032);                                   // partNumberM750d
    EXPECT_EQ(u32At(m750, 24), 3u);                                     // MainRun
    EXPECT_EQ(m750.substr(52, 4), std::string("\x7F\x00\x00\x01", 4));  // socket.inet_aton("127.0.0.1")
    const std::string m1200 = statusDatagram(Model::M1200d, "10.1.200.255");
    EXPECT_EQ(u16At(m1200, 22), 1042);  // partNumberM1200d
    EXPECT_EQ(m1200.substr(52, 4), std::string("\x0A\x01\xC8\xFF", 4));
    // connectedIpAddr (offset 60): 0.0.0.0 while no one is connected, else the client's address.
    EXPECT_EQ(m750.substr(60, 4), std::string(4, '\0'));
    const std::string inUse = statusDatagram(Model::M750d, "127.0.0.1", "192.168.2.9");
    EXPECT_EQ(inUse.substr(60, 4), std::string("\xC0\xA8\x02\x09", 4));
    EXPECT_EQ(inUse.substr(0, 60), m750.substr(0, 60));
    EXPECT_EQ(inUse.substr(64), m750.substr(64));
}

TEST(OculusStatus, RefusesWhatIsNotADottedAddress) {
    for (const char* bad : {"", "127.0.0", "127.0.0.1.5", "256.0.0.1", "1.2.3.x", "1..2.3", "localhost", "1.2.3.4 "})
        EXPECT_THROW(statusDatagram(Model::M750d, bad), std::invalid_argument) << bad;
    EXPECT_THROW(statusDatagram(Model::M750d, "127.0.0.1", "::1"), std::invalid_argument);
}

// --- Parser ------------------------------------------------------------

namespace {

std::vector<std::string> parseAll(Parser& parser, const std::string& bytes) {
    parser.feed(bytes.data(), bytes.size());
    std::vector<std::string> out;
    while (auto m = parser.next()) out.push_back(*m);
    return out;
}

}  // namespace

TEST(OculusParser, SkipsJunkAndFalseSyncs) {
    const std::string fire = fireBytes(1, 1, 0, kMetres, 10.0);
    Parser parser(1024);
    const auto got = parseAll(parser, std::string("\x00\x53\x53\x00\x4F\x53", 6) + fire + "\x4F");
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], fire);
    // All six bytes before the fire (each 0x53 is followed by another byte
    // than 0x4F), and the trailing 0x4F.
    EXPECT_EQ(parser.counters().junkBytes, 7u);
}

TEST(OculusParser, WaitsForATruncatedMessageAcrossFeeds) {
    const std::string fire = fireBytes(2, 2, 0, kMetres, 5.0);
    Parser parser(1024);
    for (std::size_t i = 0; i + 1 < fire.size(); ++i) {
        parser.feed(fire.data() + i, 1);
        EXPECT_FALSE(parser.next()) << i;
    }
    parser.feed(fire.data() + fire.size() - 1, 1);
    const auto m = parser.next();
    ASSERT_TRUE(m);
    EXPECT_EQ(*m, fire);
    EXPECT_EQ(parser.counters().junkBytes, 0u);
}

TEST(OculusParser, AnOversizedPayloadIsAFalseStart) {
    Bytes huge(16);
    huge.u16(0, 0x4F53).u16(6, 0x15).u32(10, 0x7FFFFFFF);
    const std::string fire = fireBytes(1, 1, 0, kMetres, 10.0);
    Parser parser(1024);
    const auto got = parseAll(parser, huge.b + fire);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], fire);
    EXPECT_EQ(parser.counters().oversized, 1u);
    EXPECT_EQ(parser.counters().junkBytes, 16u);
}

TEST(OculusParser, ARejectedMessageIsSearchedAgainOneByteOn) {
    const std::string fire = fireBytes(1, 1, 0, kMetres, 10.0);
    const std::string cut = fire.substr(0, 30);
    Parser parser(1024);
    const std::string all = cut + fire;
    parser.feed(all.data(), all.size());
    const auto first = parser.next();
    ASSERT_TRUE(first);
    EXPECT_EQ(*first, cut + fire.substr(0, 23));  // the cut fire completed by the good one's start
    parser.rejectLast();
    const auto second = parser.next();
    ASSERT_TRUE(second);
    EXPECT_EQ(*second, fire);
    EXPECT_EQ(parser.counters().rejected, 1u);
    EXPECT_EQ(parser.counters().junkBytes, 30u);
    EXPECT_FALSE(parser.next());
}

// --- Models and presets ------------------------------------------------

TEST(OculusModel, ParsesTheConfigNames) {
    EXPECT_EQ(parseModel("m750d"), Model::M750d);
    EXPECT_EQ(parseModel("m1200d"), Model::M1200d);
    try {
        parseModel("M750d");
        FAIL() << "parsed";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "oculus model 'M750d': expected m750d or m1200d");
    }
    EXPECT_EQ(partNumber(Model::M750d), 1032);
    EXPECT_EQ(partNumber(Model::M1200d), 1042);
    EXPECT_STREQ(modelName(Model::M1200d), "M1200d");
}

TEST(OculusPresets, M1200dModesAreTheSdksAndLiboculuss) {
    const sonar::FlsConfig lf = sonar::presetFls("oculus_m1200d_lf");
    EXPECT_EQ(lf.frequency, 1.2e6);
    EXPECT_NEAR(rad2deg(lf.fovHorizontal), 130.0, 1e-9);
    EXPECT_NEAR(rad2deg(lf.apertureVertical), 20.0, 1e-9);
    EXPECT_EQ(lf.beams, 512);
    EXPECT_NEAR(rad2deg(lf.beamWidth()), 0.6, 1e-9);
    EXPECT_EQ(lf.maxRange, 40.0);
    EXPECT_EQ(lf.maxPingRate, 40.0);
    EXPECT_TRUE(lf.acoustics.beamPattern);
    const sonar::FlsConfig hf = sonar::presetFls("oculus_m1200d_hf");
    EXPECT_EQ(hf.frequency, 2.1e6);
    // Its 60° field is from the datasheet as remembered (presets.cpp): not asserted.
    EXPECT_NEAR(rad2deg(hf.apertureVertical), 12.0, 1e-9);
    EXPECT_NEAR(rad2deg(hf.beamWidth()), 0.4, 1e-9);
    EXPECT_EQ(hf.maxRange, 10.0);
    EXPECT_NO_THROW(sonar::validate(lf));
    EXPECT_NO_THROW(sonar::validate(hf));
}

TEST(OculusPresets, PresetFlsIsTheTableEntry) {
    const sonar::FlsConfig m750 = sonar::presetFls("oculus_m750d_lf");
    EXPECT_EQ(m750.frequency, 750e3);
    EXPECT_EQ(m750.maxRange, 120.0);
    EXPECT_EQ(sonar::presetFls("oculus_m750d_hf").maxRange, 40.0);
    EXPECT_THROW(sonar::presetFls("ping360"), sonar::ConfigError);  // an MSIS preset
    EXPECT_THROW(sonar::presetFls("m1200d"), sonar::ConfigError);
    // The head's modes are these presets.
    EXPECT_EQ(modeFan(Model::M1200d, kHighFrequency).frequency, 2.1e6);
    EXPECT_EQ(modeFan(Model::M750d, kLowFrequency).frequency, 750e3);
    EXPECT_THROW(modeFan(Model::M750d, 0), std::invalid_argument);
}

// --- Head --------------------------------------------------------------

TEST(OculusHead, SendsNothingUntilAFire) {
    OculusHead head(Model::M750d);
    EXPECT_FALSE(head.pinging());
    // A frame nobody asked for is not answered.
    PingOrder o;
    o.fan = modeFan(Model::M750d, kLowFrequency);
    EXPECT_TRUE(head.onFrame(quietFrame(o)).messages.empty());
}

TEST(OculusHead, TheFanIsThePresetWithWhatTheFireAsks) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres | flag::Beams512, 30.0, 75.0, 1480.0, 20.0));
    const sonar::FlsConfig& f = o.fan;
    EXPECT_EQ(f.frequency, 750e3);  // oculus_m750d_lf
    EXPECT_NEAR(rad2deg(f.fovHorizontal), 130.0, 1e-9);
    EXPECT_NEAR(rad2deg(f.beamWidth()), 1.0, 1e-9);
    EXPECT_EQ(f.beams, 512);  // flags bit 6
    EXPECT_EQ(f.minRange, 0.0);
    EXPECT_EQ(f.maxRange, 30.0);  // metres
    EXPECT_EQ(f.bins, 1000);      // 30 m / 5 mm = 6000, capped at 1000
    EXPECT_EQ(f.soundSpeed, 1480.0);
    EXPECT_NEAR(f.gainDb, 10.0, 1e-12);  // 0.4 dB/% · (75 − 50)
    EXPECT_EQ(f.acoustics.water.salinity, 20.0);
    EXPECT_EQ(o.azimuth, 0.0);
    EXPECT_EQ(o.delay, 0.0);
    EXPECT_DOUBLE_EQ(o.interval, 0.1);  // normal: 10 Hz

    OculusHead hf(Model::M1200d);
    const PingOrder h = orderOf(hf, fireBytes(2, 2, 2, kMetres, 2.0, 0.0));
    EXPECT_EQ(h.fan.frequency, 2.1e6);  // oculus_m1200d_hf
    EXPECT_EQ(h.fan.beams, 256);
    EXPECT_EQ(h.fan.maxRange, 2.0);
    EXPECT_EQ(h.fan.bins, 400);  // 2 m / 5 mm
    EXPECT_NEAR(h.fan.gainDb, -20.0, 1e-12);
}

TEST(OculusHead, RangeInPercentIsOfTheModesLongest) {
    OculusHead head(Model::M750d);
    EXPECT_EQ(orderOf(head, fireBytes(1, 1, 0, flag::SimpleReturn, 25.0)).fan.maxRange, 30.0);  // of 120 m
    EXPECT_EQ(orderOf(head, fireBytes(1, 2, 0, flag::SimpleReturn, 50.0)).fan.maxRange, 20.0);  // of 40 m
    OculusHead m1200(Model::M1200d);
    EXPECT_EQ(orderOf(m1200, fireBytes(1, 1, 0, flag::SimpleReturn, 100.0)).fan.maxRange, 40.0);
    EXPECT_EQ(orderOf(m1200, fireBytes(1, 2, 0, flag::SimpleReturn, 10.0)).fan.maxRange, 1.0);  // of 10 m
}

TEST(OculusHead, RangeIsClampedToTheMode) {
    OculusHead head(Model::M1200d);
    EXPECT_EQ(orderOf(head, fireBytes(1, 2, 0, kMetres, 25.0)).fan.maxRange, 10.0);
    EXPECT_EQ(orderOf(head, fireBytes(1, 1, 0, kMetres, 0.01)).fan.maxRange, 0.1);
    EXPECT_EQ(orderOf(head, fireBytes(1, 1, 0, kMetres, 900.0)).fan.maxRange, 40.0);
}

TEST(OculusHead, EachPingRateIsItsInterval) {
    const double hz[] = {10, 15, 40, 5, 2};  // Oculus.h PingRateType 0-4
    for (std::uint8_t rate = 0; rate < 5; ++rate) {
        OculusHead head(Model::M750d);
        // 3 m: the echo's 4 ms round trip is shorter than any of them.
        EXPECT_DOUBLE_EQ(orderOf(head, fireBytes(1, 1, rate, kMetres, 3.0)).interval, 1.0 / hz[rate]) << int(rate);
    }
    // 120 m at 40 Hz: the echo takes longer, 2 · 120 / 1500 = 0.16 s.
    OculusHead far(Model::M750d);
    EXPECT_DOUBLE_EQ(orderOf(far, fireBytes(1, 1, 2, kMetres, 120.0)).interval, 0.16);
}

TEST(OculusHead, SoundSpeedZeroIsComputedFromTheSalinity) {
    OculusHead head(Model::M750d);
    // Mackenzie (1981) by hand at the preset water's 10 °C and 10 m: 35 ppt, then fresh water.
    EXPECT_NEAR(orderOf(head, fireBytes(1, 1, 0, kMetres, 10.0, 50.0, 0.0, 35.0)).fan.soundSpeed, 1489.9664167, 1e-6);
    EXPECT_NEAR(orderOf(head, fireBytes(1, 1, 0, kMetres, 11.0, 50.0, 0.0, 0.0)).fan.soundSpeed, 1446.6539167, 1e-6);
}

TEST(OculusHead, AnswersInTheVersionOfTheFire) {
    for (const int version : {1, 2}) {
        OculusHead head(Model::M750d);
        const PingOrder o = orderOf(head, fireBytes(version, 1, 0, kMetres, 10.0, 50.0, 1500.0));
        const Reaction r = head.onFrame(quietFrame(o));
        ASSERT_EQ(r.messages.size(), 1u);
        EXPECT_EQ(u16At(r.messages[0], 8), version);
        const SimplePingResult p = SimplePingResult::decode(r.messages[0]);
        EXPECT_EQ(p.version, version == 2 ? Version::V2 : Version::V1);
        EXPECT_EQ(p.head.msgId, id::SimplePingResult);
        EXPECT_EQ(p.head.srcDeviceId, kDeviceId);
        EXPECT_EQ(p.head.dstDeviceId, 0);  // the fire's srcDeviceId
        EXPECT_EQ(p.fire.range, 10.0);
        EXPECT_EQ(p.fire.masterMode, 1);
        EXPECT_EQ(p.frequency, 750e3);
        EXPECT_EQ(p.speedOfSoundUsed, 1500.0);
        EXPECT_EQ(p.temperature, 10.0);
        EXPECT_EQ(p.nRanges, 1000);
        EXPECT_EQ(p.nBeams, 256);
        EXPECT_DOUBLE_EQ(p.rangeResolution, 0.01);
        // The next ping, at the same rate.
        ASSERT_TRUE(r.ping);
        EXPECT_EQ(r.ping->fan.maxRange, 10.0);
        EXPECT_DOUBLE_EQ(r.ping->interval, 0.1);
    }
}

TEST(OculusHead, EightBitCodesSpanTheWindowInRows) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres, 1.0));  // 200 rows × 256 beams
    ASSERT_EQ(o.fan.bins, 200);
    // Preset window −100..−20 dB: −40 dB is 60/80 · 255 = 191.25 → 191.
    const auto energy = [](int b, int k) -> float {
        if (b == 3 && k == 0) return 1e-4f;                  // −40 dB
        if (b == 4 && k == 0) return 1e-1f;                  // −10 dB: above the window
        if (b == 5 && k == 0) return 1e-11f;                 // −110 dB: below
        if (b == 0 && k == 7) return 1e-2f;                  // −20 dB: the top
        if (b == 255 && k == 199) return float(1e-6 * kDb);  // −59 dB: 41/80 · 255 = 130.69 → 131
        return 0.0f;
    };
    const SimplePingResult p = answerOf(head.onFrame(frameFor(o, energy)));
    ASSERT_EQ(p.dataSize, 0);
    ASSERT_EQ(p.samples.size(), 200u * 256u);
    const auto at = [&](int b, int k) { return std::uint8_t(p.samples[std::size_t(k) * 256 + b]); };
    EXPECT_EQ(at(3, 0), 191);
    EXPECT_EQ(at(4, 0), 255);
    EXPECT_EQ(at(5, 0), 0);
    EXPECT_EQ(at(0, 7), 255);
    EXPECT_EQ(at(255, 199), 131);
    EXPECT_EQ(at(7, 0), 0);  // no echo
    EXPECT_TRUE(p.rowGains.empty());
    EXPECT_EQ(p.imageSize, 200u * 256u);
}

TEST(OculusHead, SixteenBitCodesAreLittleEndian) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(2, 1, 0, kMetres | flag::Data16Bit, 1.0));
    const auto energy = [](int b, int k) -> float { return b == 1 && k == 2 ? 1e-4f : 0.0f; };
    const Reaction r = head.onFrame(frameFor(o, energy));
    const SimplePingResult p = answerOf(r);
    ASSERT_EQ(p.dataSize, 1);
    // −40 dB: 60/80 · 65535 = 49151.25 → 49151 = 0xBFFF, at row 2, beam 1.
    const std::size_t at = p.imageOffset + (2 * 256 + 1) * 2;
    EXPECT_EQ(u16At(r.messages[0], at), 49151);
    EXPECT_EQ(p.imageSize, 200u * 256u * 2u);
}

TEST(OculusHead, BearingsAreTheAzimuthsInHundredthsOfADegreePositiveToStarboard) {
    OculusHead head(Model::M750d);
    const auto cases = {std::tuple{int(kMetres), 256, 6475}, std::tuple{kMetres | flag::Beams512, 512, 6487}};
    for (const auto& [flags, beams, edge] : cases) {
        const PingOrder o = orderOf(head, fireBytes(1, 1, 0, std::uint8_t(flags), 5.0));
        const SimplePingResult p = answerOf(head.onFrame(quietFrame(o)));
        ASSERT_EQ(p.nBeams, beams);
        // 130° in `beams` beams: beam 0's centre is −65° + half a spacing, the port edge.
        EXPECT_EQ(p.bearings.front(), -edge);
        EXPECT_EQ(p.bearings.back(), edge);
        EXPECT_LT(p.bearings[beams / 2 - 1], 0);
        EXPECT_GT(p.bearings[beams / 2], 0);
    }
}

TEST(OculusHead, RowGainsAreFloat32PowerGainsOfEachRow) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres | flag::SendGain, 10.0, 75.0));
    const Reaction r = head.onFrame(quietFrame(o));
    const SimplePingResult p = answerOf(r);
    ASSERT_EQ(p.rowGains.size(), 1000u);
    EXPECT_EQ(p.imageSize, 1000u * (256u + 4u));
    // The float32 leading row 10 on the wire is the decoded gain.
    EXPECT_EQ(f32At(r.messages[0], p.imageOffset + 10 * 260), p.rowGains[10]);
    // 20 log r + 2 α r + 10 dB: less 20 log r and the gain, what is left grows
    // linearly in r at 2 α, α ≈ 0.2 dB/m at 750 kHz in 10 °C sea water
    // (Francois & Garrison 1982; the pure-water term alone is 0.17 dB/m).
    const auto rest = [&](int k) {
        const double range = (k + 0.5) * 0.01;
        return 10.0 * std::log10(double(p.rowGains[k])) - 20.0 * std::log10(range) - 10.0;
    };
    const double slope = (rest(999) - rest(100)) / (9.995 - 1.005);
    EXPECT_GT(slope / 2, 0.15);
    EXPECT_LT(slope / 2, 0.30);
    EXPECT_NEAR((rest(500) - rest(100)) / (5.005 - 1.005), slope, 1e-3);

    // The same fire at 50 %: every row's gain 10 dB less.
    OculusHead plain(Model::M750d);
    const PingOrder o50 = orderOf(plain, fireBytes(1, 1, 0, kMetres | flag::SendGain, 10.0, 50.0));
    const SimplePingResult p50 = answerOf(plain.onFrame(quietFrame(o50)));
    for (const int k : {0, 123, 999}) EXPECT_NEAR(p.rowGains[k] / p50.rowGains[k], 10.0, 1e-4) << k;
}

TEST(OculusHead, PingIdAndStartTimeCountThePings) {
    OculusHead v2(Model::M750d);
    PingOrder o = orderOf(v2, fireBytes(2, 1, 3, kMetres, 5.0));  // low: 5 Hz
    for (std::uint32_t i = 0; i < 3; ++i) {
        const Reaction r = v2.onFrame(quietFrame(o));
        const SimplePingResult p = answerOf(r);
        EXPECT_EQ(p.pingId, i);
        EXPECT_DOUBLE_EQ(p.pingStartTime, 0.2 * i);
        o = *r.ping;
    }
    OculusHead v1(Model::M750d);
    o = orderOf(v1, fireBytes(1, 1, 3, kMetres, 5.0));
    v1.onFrame(quietFrame(o));
    EXPECT_EQ(answerOf(v1.onFrame(quietFrame(o))).pingStartTime, 200.0);  // ms
}

TEST(OculusHead, StandbyStopsThePings) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres, 5.0));
    const Reaction standby = head.receive(fireBytes(1, 1, ping_rate::Standby, kMetres, 5.0));
    EXPECT_FALSE(standby.ping);
    EXPECT_TRUE(standby.messages.empty());
    EXPECT_FALSE(head.pinging());
    EXPECT_TRUE(head.onFrame(quietFrame(o)).messages.empty());  // the ping in flight is not answered
    // A fire and a standby in one read: nothing to ping.
    EXPECT_FALSE(head.receive(fireBytes(1, 1, 0, kMetres, 5.0) + fireBytes(1, 1, 5, kMetres, 5.0)).ping);
    // And a new fire starts again.
    EXPECT_TRUE(head.receive(fireBytes(1, 1, 0, kMetres, 5.0)).ping);
}

TEST(OculusHead, ARepeatedFireLeavesThePingsRunningButItsFlagsApply) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres, 5.0));
    // The same fan, as 16-bit v2 with gains: no new order...
    EXPECT_FALSE(head.receive(fireBytes(2, 1, 0, kMetres | flag::Data16Bit | flag::SendGain, 5.0)).ping);
    // ... but the next answer is as it asks.
    const SimplePingResult p = answerOf(head.onFrame(quietFrame(o)));
    EXPECT_EQ(p.version, Version::V2);
    EXPECT_EQ(p.dataSize, 1);
    EXPECT_EQ(p.rowGains.size(), 1000u);
    // A new range is a new order.
    EXPECT_EQ(orderOf(head, fireBytes(1, 1, 0, kMetres, 6.0)).fan.maxRange, 6.0);
}

TEST(OculusHead, AbsurdFiresAreRefusedAndThePingsGoOn) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::string> bad = {
        fireBytes(1, 0, 0, kMetres, 5.0),  // masterMode 0: flexi, not for third parties
        fireBytes(1, 3, 0, kMetres, 5.0),
        fireBytes(1, 1, 6, kMetres, 5.0),  // no pingRate 6
        fireBytes(1, 1, 0, kMetres, nan),
        fireBytes(1, 1, 0, kMetres, 0.0),
        fireBytes(1, 1, 0, kMetres, -3.0),
        fireBytes(1, 1, 0, kMetres, 1e4),
        fireBytes(1, 1, 0, flag::SimpleReturn, 150.0),  // 150 %
        fireBytes(1, 1, 0, kMetres, 5.0, -1.0),
        fireBytes(1, 1, 0, kMetres, 5.0, 101.0),
        fireBytes(1, 1, 0, kMetres, 5.0, nan),
        fireBytes(1, 1, 0, kMetres, 5.0, 50.0, 900.0),
        fireBytes(1, 1, 0, kMetres, 5.0, 50.0, nan),
        fireBytes(1, 1, 0, kMetres, 5.0, 50.0, 1500.0, 60.0),
        fireBytes(1, 1, 0, kMetres, 5.0, 50.0, 1500.0, -1.0),
    };
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres, 7.0));
    for (const auto& fire : bad) {
        const Reaction r = head.receive(fire);
        EXPECT_FALSE(r.ping);
        EXPECT_TRUE(r.messages.empty());
    }
    EXPECT_EQ(head.firesRefused(), bad.size());
    ASSERT_TRUE(head.pinging());
    const SimplePingResult p = answerOf(head.onFrame(quietFrame(o)));
    EXPECT_EQ(p.fire.range, 7.0);
}

TEST(OculusHead, OtherMessagesAreIgnored) {
    OculusHead head(Model::M750d);
    Bytes userConfig(28);
    userConfig.u16(0, 0x4F53).u16(6, 0x55).u32(10, 12);
    Bytes dummy(16);
    dummy.u16(0, 0x4F53).u16(6, 0xFF);
    Bytes unknown(20);
    unknown.u16(0, 0x4F53).u16(6, 0x1234).u32(10, 4);
    const Reaction r = head.receive(userConfig.b + dummy.b + unknown.b);
    EXPECT_FALSE(r.ping);
    EXPECT_TRUE(r.messages.empty());
    EXPECT_EQ(head.messagesIgnored(), 2u);
    EXPECT_EQ(head.parserCounters().rejected, 1u);  // no Oculus message: a false start
    EXPECT_TRUE(head.receive(fireBytes(1, 1, 0, kMetres, 5.0)).ping);
}

TEST(OculusHead, ResyncsPastJunkTruncationAndOversizedHeaders) {
    const std::string good = fireBytes(1, 2, 0, kMetres, 4.0);
    Bytes oversized(16);
    oversized.u16(0, 0x4F53).u16(6, 0x15).u32(10, 1u << 30);
    const std::string cut = fireBytes(1, 1, 0, kMetres, 9.0).substr(0, 30);
    const std::string stream = std::string("junk\x53\x00", 6) + oversized.b + cut + good;
    // Any split: the byte stream is the same.
    for (const std::size_t split : {std::size_t(1), std::size_t(17), stream.size()}) {
        OculusHead h(Model::M750d);
        std::optional<PingOrder> last;
        for (std::size_t at = 0; at < stream.size(); at += split) {
            const Reaction r = h.receive(std::string_view(stream).substr(at, split));
            if (r.ping) last = r.ping;
        }
        ASSERT_TRUE(last) << split;
        EXPECT_EQ(last->fan.maxRange, 4.0) << split;  // the good fire, not the cut one
        EXPECT_EQ(last->fan.frequency, 1.2e6) << split;
        EXPECT_EQ(h.firesRefused(), 1u) << split;
        EXPECT_EQ(h.parserCounters().oversized, 1u) << split;
    }
}

TEST(OculusHead, AFrameOfTheWrongShapeIsAnError) {
    OculusHead head(Model::M750d);
    PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres, 1.0));
    o.fan.beams = 128;
    EXPECT_THROW(head.onFrame(quietFrame(o)), std::invalid_argument);
}

TEST(OculusHead, LosingTheLineStopsThePings) {
    OculusHead head(Model::M750d);
    const PingOrder o = orderOf(head, fireBytes(1, 1, 0, kMetres, 1.0));
    head.onLineLost();
    EXPECT_FALSE(head.pinging());
    EXPECT_TRUE(head.onFrame(quietFrame(o)).messages.empty());
}
