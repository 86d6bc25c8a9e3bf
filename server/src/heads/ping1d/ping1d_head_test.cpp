// The Ping1D's messages and head: byte-exact frames from docs/wire-formats.md
// §1.1/§1.5 (checksums summed by hand), legacy and general requests,
// measurements from rendered-like frames, the continuous stream, each set_*
// range check, auto range, and resync after junk.
#include "heads/ping1d/ping1d_head.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "heads/head_bytes_test.hpp"
#include "sonar/presets.hpp"

using namespace sonarsim;
using sonarsim::test::bytesOf;
using sonarsim::test::hex;
using namespace sonarsim::heads::ping1d;
using sonarsim::heads::PingOrder;
using sonarsim::heads::Reaction;

namespace {

// A frame from the host, laid out by hand (§1.1): 'B' 'R', u16 length, u16 id, src 0, dst 0,
// payload, u16 byte sum.
std::string frame(std::uint16_t messageId, const std::string& payload = {}) {
    std::string f = "BR";
    f += char(payload.size() & 0xFF);
    f += char(payload.size() >> 8);
    f += char(messageId & 0xFF);
    f += char(messageId >> 8);
    f += std::string(2, '\0');
    f += payload;
    unsigned sum = 0;
    for (const char c : f) sum += std::uint8_t(c);
    f += char(sum & 0xFF);
    f += char((sum >> 8) & 0xFF);
    return f;
}

std::string u16le(unsigned v) { return {char(v & 0xFF), char(v >> 8)}; }
std::string u32le(std::uint32_t v) { return u16le(v & 0xFFFF) + u16le(v >> 16); }

std::vector<Message> parseAll(const std::string& bytes) {
    Parser parser{kMaxPayload};
    parser.feed(bytes.data(), bytes.size());
    std::vector<Message> out;
    while (auto m = parser.next()) out.push_back(*m);
    return out;
}

// The single message of a reply, from device `src` to host 0, decoded as T.
template <typename T>
T replyAs(const Reaction& r, std::uint8_t src = 1) {
    const auto all = parseAll(bytesOf(r));
    EXPECT_EQ(all.size(), 1u);
    if (all.empty()) return T{};
    EXPECT_EQ(all.front().id, T::id);
    EXPECT_EQ(all.front().src, src);
    EXPECT_EQ(all.front().dst, 0);
    return T::decode(all.front().payload);
}

std::string nackText(const Reaction& r, std::uint16_t nacked) {
    const auto n = replyAs<Nack>(r);
    EXPECT_EQ(n.nackedId, nacked);
    return n.text;
}

void expectAck(const Reaction& r, std::uint16_t acked, std::uint8_t src = 1) {
    EXPECT_EQ(replyAs<Ack>(r, src).ackedId, acked);
    EXPECT_FALSE(r.ping);
}

// The Ping1D beam at 1500 m/s (30 m at most); profile codes span −100..−20 dB.
Ping1DHead makeHead() {
    sonar::FlsConfig beam = sonar::echoSounderBeam();
    beam.soundSpeed = 1500.0;
    return Ping1DHead(beam, -100.0, -20.0);
}

// The frame a renderer gives for `order`: bins centred as sonar::ForwardLookingSonar
// centres them, energy `level` from bin `first` to the end, 0 before.
sonar::SonarFrame stepFrame(const PingOrder& order, int first, float level = 1e-3f) {
    sonar::SonarFrame f;
    f.beamAzimuths = {0.0f};
    const double bin = (order.fan.maxRange - order.fan.minRange) / order.fan.bins;
    for (int i = 0; i < order.fan.bins; ++i) {
        f.binRanges.push_back(float(order.fan.minRange + (i + 0.5) * bin));
        f.data.push_back(i >= first && i < first + 20 ? level : 0.0f);
    }
    return f;
}

// The legacy request for `messageId`: its id and no payload (§1.5).
Reaction ask(Ping1DHead& head, std::uint16_t messageId) { return head.receive(frame(messageId)); }

}  // namespace

TEST(Ping1DMessages, LayoutsAreTheSpecs) {
    // set_range: u32 scan_start, u32 scan_length (mm).
    EXPECT_EQ((SetRange{1000, 2000}.encode()), hex("e8030000 d0070000"));
    EXPECT_EQ(SetRange::decode(hex("e8030000 d0070000")).scanLength, 2000u);
    // distance: u32 distance, u16 confidence, u16 transmit_duration, u32 ping_number,
    // u32 scan_start, u32 scan_length, u32 gain_setting.
    Distance d;
    d.distance = 0x01020304;
    d.confidence = 0x0506;
    d.transmitDuration = 0x0708;
    d.pingNumber = 9;
    d.scanStart = 10;
    d.scanLength = 11;
    d.gainSetting = 12;
    EXPECT_EQ(d.encode(), hex("04030201 0605 0807 09000000 0a000000 0b000000 0c000000"));
    // profile: the same 24 bytes, then a u16 count and the points.
    Profile p{d, hex("aabbcc")};
    EXPECT_EQ(p.encode(), d.encode() + hex("0300 aabbcc"));
    EXPECT_EQ(Profile::decode(p.encode()).profileData, hex("aabbcc"));
    EXPECT_THROW(Profile::decode(d.encode() + hex("0400 aabbcc")), LayoutError);
    // general_info: u16 ×4, u8 ×2; distance_simple: u32, u8; firmware_version: u8 ×2, u16 ×2.
    EXPECT_EQ((GeneralInfo{3, 29, 5000, 100, 6, 1}.encode()), hex("0300 1d00 8813 6400 06 01"));
    EXPECT_EQ((DistanceSimple{3000, 99}.encode()), hex("b80b0000 63"));
    EXPECT_EQ((FirmwareVersion{1, 1, 3, 29}.encode()), hex("01 01 0300 1d00"));
    EXPECT_EQ(GainSetting{6}.encode(), hex("06000000"));  // u32 in gain_setting
    EXPECT_THROW(SetSpeedOfSound::decode(hex("00")), LayoutError);
}

TEST(Ping1D, InitializeIsAProtocolVersionThenALegacyGeneralInfo) {
    Ping1DHead head = makeHead();
    // general_request(protocol_version) as brping sends it (§1.1): protocol_version 1.0.0.
    EXPECT_EQ(bytesOf(head.receive(hex("42 52 02 00 06 00 00 00 05 00 a1 00"))),
              hex("42 52 04 00 05 00 01 00 | 01 00 00 00 | 9f 00"));
    // The legacy request of general_info captured from brping (§1.1): firmware 3.29,
    // 5000 mV, 100 ms, gain 6, auto; from device 1 to host 0.
    EXPECT_EQ(bytesOf(head.receive(hex("42 52 00 00 ba 04 00 00 52 01"))),
              hex("42 52 0a 00 ba 04 01 00 | 0300 1d00 8813 6400 06 01 | 83 02"));
}

TEST(Ping1D, AGeneralRequestIsAnsweredAsTheLegacyOne) {
    Ping1DHead head = makeHead();
    for (const std::uint16_t getId : {1200, 1201, 1202, 1203, 1204, 1205, 1206, 1207, 1208, 1210, 1213, 1214, 1215}) {
        const std::string legacy = bytesOf(ask(head, getId));
        EXPECT_FALSE(legacy.empty()) << getId;
        EXPECT_EQ(bytesOf(head.receive(frame(6, u16le(getId)))), legacy) << getId;
    }
}

TEST(Ping1D, GetRepliesReportTheBootSettings) {
    Ping1DHead head = makeHead();
    const auto fw = replyAs<FirmwareVersion>(ask(head, 1200));
    EXPECT_EQ(fw.deviceType, 1);   // echosounder
    EXPECT_EQ(fw.deviceModel, 1);  // Ping1D
    EXPECT_EQ(fw.firmwareVersionMajor, 3);
    EXPECT_EQ(fw.firmwareVersionMinor, 29);
    const auto info = replyAs<DeviceInformation>(head.receive(frame(6, u16le(4))));
    EXPECT_EQ(info.deviceType, 1);  // Ping1D (§1.2)
    EXPECT_EQ(replyAs<DeviceId>(ask(head, 1201)).value, 1);
    EXPECT_EQ(replyAs<Voltage5>(ask(head, 1202)).value, 5000);
    EXPECT_EQ(replyAs<SpeedOfSound>(ask(head, 1203)).value, 1500000u);
    const auto range = replyAs<Range>(ask(head, 1204));
    EXPECT_EQ(range.scanStart, 0u);
    EXPECT_EQ(range.scanLength, 5000u);
    EXPECT_EQ(replyAs<ModeAuto>(ask(head, 1205)).value, 1);
    EXPECT_EQ(replyAs<PingInterval>(ask(head, 1206)).value, 100);
    EXPECT_EQ(replyAs<GainSetting>(ask(head, 1207)).value, 6u);
    // 4.8 % of 5000 mm over 1500000 / 115000 mm a cycle: 18 cycles, 18 / 115 kHz = 156.5 µs.
    EXPECT_EQ(replyAs<TransmitDuration>(ask(head, 1208)).value, 156);
    EXPECT_EQ(replyAs<ProcessorTemperature>(ask(head, 1213)).value, 3400);
    EXPECT_EQ(replyAs<PcbTemperature>(ask(head, 1214)).value, 3870);
    EXPECT_EQ(replyAs<PingEnable>(ask(head, 1215)).value, 1);
}

TEST(Ping1D, ADistanceRequestPingsAndTheFrameAnswersIt) {
    Ping1DHead head = makeHead();
    const Reaction r = head.receive(hex("42 52 00 00 bc 04 00 00 54 01"));  // legacy distance, by hand
    EXPECT_TRUE(r.messages.empty());
    ASSERT_TRUE(r.ping);
    const PingOrder& o = *r.ping;
    EXPECT_EQ(o.fan.beams, 1);
    EXPECT_EQ(o.fan.bins, 200);
    EXPECT_DOUBLE_EQ(o.fan.minRange, 0.0);
    EXPECT_DOUBLE_EQ(o.fan.maxRange, 5.0);
    EXPECT_DOUBLE_EQ(o.fan.soundSpeed, 1500.0);
    EXPECT_DOUBLE_EQ(o.fan.frequency, 115e3);
    EXPECT_NEAR(o.fan.fovHorizontal, 30.0 * M_PI / 180.0, 1e-12);
    EXPECT_NEAR(o.fan.apertureVertical, 30.0 * M_PI / 180.0, 1e-12);
    EXPECT_DOUBLE_EQ(o.fan.gainDb, 0.0);  // gain 6, the reference
    EXPECT_DOUBLE_EQ(o.interval, 0.0);
    // 200 bins of 25 mm: a bottom from bin 120 begins at 3000 mm.
    const auto d = replyAs<Distance>(head.onFrame(stepFrame(o, 120)));
    EXPECT_EQ(d.distance, 3000u);
    EXPECT_EQ(d.confidence, 100);
    EXPECT_EQ(d.pingNumber, 1u);
    EXPECT_EQ(d.scanStart, 0u);
    EXPECT_EQ(d.scanLength, 5000u);
    EXPECT_EQ(d.gainSetting, 6u);
    // 4.8 % of the 5 m far end in 13.04 mm cycles (1500 m/s at 115 kHz): 18 cycles, 156.5 µs.
    EXPECT_EQ(d.transmitDuration, 156);
    // Answered, the order is done: a frame again gives nothing.
    EXPECT_TRUE(head.onFrame(stepFrame(o, 120)).messages.empty());
}

TEST(Ping1D, AProfileCarriesTwoHundredStrengths) {
    Ping1DHead head = makeHead();
    head.receive(frame(1003, hex("00")));                                   // manual: the range stays
    const Reaction r = head.receive(hex("42 52 00 00 14 05 00 00 ad 00"));  // legacy profile, by hand
    ASSERT_TRUE(r.ping);
    const auto p = replyAs<Profile>(head.onFrame(stepFrame(*r.ping, 40)));
    ASSERT_EQ(p.profileData.size(), 200u);
    EXPECT_EQ(p.distance, 1000u);  // bin 40 of 25 mm
    // 1e-3 is −30 dB: (−30 + 100) · 255 / 80 = 223.1 → 223; no echo → 0.
    EXPECT_EQ(std::uint8_t(p.profileData[39]), 0);
    EXPECT_EQ(std::uint8_t(p.profileData[40]), 223);
    EXPECT_EQ(std::uint8_t(p.profileData[59]), 223);
    EXPECT_EQ(std::uint8_t(p.profileData[60]), 0);
    // distance_simple by general_request: the next ping, the same bottom.
    const Reaction again = head.receive(frame(6, u16le(1211)));
    ASSERT_TRUE(again.ping);
    const auto simple = replyAs<DistanceSimple>(head.onFrame(stepFrame(*again.ping, 40)));
    EXPECT_EQ(simple.distance, 1000u);
    EXPECT_EQ(simple.confidence, 100);
}

TEST(Ping1D, RequestsBeforeTheFrameShareIt) {
    Ping1DHead head = makeHead();
    const Reaction first = ask(head, 1212);
    ASSERT_TRUE(first.ping);
    EXPECT_FALSE(ask(head, 1300).ping);  // the ping in flight answers it too
    const auto all = parseAll(bytesOf(head.onFrame(stepFrame(*first.ping, 100))));
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].id, id::Distance);
    EXPECT_EQ(all[1].id, id::Profile);
    EXPECT_EQ(Distance::decode(all[0].payload).pingNumber, Profile::decode(all[1].payload).pingNumber);
}

TEST(Ping1D, ASettingChangedUnderAPingOrdersItAgain) {
    Ping1DHead head = makeHead();
    ASSERT_TRUE(ask(head, 1212).ping);
    const Reaction r = head.receive(frame(1001, u32le(1000) + u32le(2000)));
    expectAck(Reaction{r.messages, std::nullopt}, 1001);
    ASSERT_TRUE(r.ping);
    EXPECT_DOUBLE_EQ(r.ping->fan.minRange, 1.0);
    EXPECT_DOUBLE_EQ(r.ping->fan.maxRange, 3.0);
    const auto d = replyAs<Distance>(head.onFrame(stepFrame(*r.ping, 50)));  // 50 bins of 10 mm past 1 m
    EXPECT_EQ(d.distance, 1500u);
    EXPECT_EQ((std::pair{d.scanStart, d.scanLength}), (std::pair{1000u, 2000u}));
}

TEST(Ping1D, ContinuousStartStreamsAtThePingIntervalUntilStopped) {
    Ping1DHead head = makeHead();
    expectAck(head.receive(frame(1004, u16le(250))), 1004);
    const Reaction start = head.receive(hex("42 52 02 00 78 05 00 00 14 05 2c 01"));  // continuous_start(1300)
    EXPECT_TRUE(start.messages.empty());                                              // the stream is the answer
    ASSERT_TRUE(start.ping);
    EXPECT_DOUBLE_EQ(start.ping->interval, 0.25);
    EXPECT_EQ(head.streaming(), std::optional<std::uint16_t>(1300));
    PingOrder next = *start.ping;
    for (std::uint32_t n = 1; n <= 3; ++n) {
        const Reaction r = head.onFrame(stepFrame(next, 80));
        EXPECT_EQ(replyAs<Profile>(r).pingNumber, n);
        ASSERT_TRUE(r.ping);
        EXPECT_DOUBLE_EQ(r.ping->interval, 0.25);
        next = *r.ping;
    }
    // A request during the stream: pinged at once, one frame answers both.
    const Reaction asked = ask(head, 1211);
    ASSERT_TRUE(asked.ping);
    EXPECT_DOUBLE_EQ(asked.ping->interval, 0.0);
    const auto both = parseAll(bytesOf(head.onFrame(stepFrame(*asked.ping, 80))));
    ASSERT_EQ(both.size(), 2u);
    EXPECT_EQ(both[0].id, id::DistanceSimple);
    EXPECT_EQ(both[1].id, id::Profile);
    // continuous_stop(1300): no reply; the ping in flight then gives nothing and orders nothing.
    EXPECT_TRUE(head.receive(hex("42 52 02 00 79 05 00 00 14 05 2d 01")).messages.empty());
    EXPECT_FALSE(head.streaming());
    const Reaction after = head.onFrame(stepFrame(next, 80));
    EXPECT_TRUE(after.messages.empty());
    EXPECT_FALSE(after.ping);
}

TEST(Ping1D, TheStreamMayBeOfDistancesAndStopsWithTheLine) {
    Ping1DHead head = makeHead();
    const Reaction start = head.receive(frame(1400, u16le(1212)));
    ASSERT_TRUE(start.ping);
    const Reaction r = head.onFrame(stepFrame(*start.ping, 80));
    EXPECT_EQ(replyAs<Distance>(r).distance, 2000u);
    // A stop for another id leaves the stream alone.
    head.receive(frame(1401, u16le(1300)));
    EXPECT_EQ(head.streaming(), std::optional<std::uint16_t>(1212));
    head.onLineLost();
    EXPECT_FALSE(head.streaming());
    EXPECT_TRUE(head.onFrame(stepFrame(*r.ping, 80)).messages.empty());
    // Only measurements stream.
    EXPECT_EQ(nackText(head.receive(frame(1400, u16le(1210))), 1400),
              "continuous_start: cannot stream message id 1210 (1211 distance_simple, 1212 distance or 1300 profile)");
}

TEST(Ping1D, EachSetIsRangeCheckedAndAcked) {
    Ping1DHead head = makeHead();
    // set_range: scan_length at least 1000 mm, the scan's far end within the 30 m of the beam.
    EXPECT_EQ(nackText(head.receive(frame(1001, u32le(0) + u32le(999))), 1001),
              "set_range: scan_length 999 outside 1000..30000");
    EXPECT_EQ(nackText(head.receive(frame(1001, u32le(20000) + u32le(10001))), 1001),
              "set_range: scan_start + scan_length 30001 outside 1000..30000");
    EXPECT_EQ(nackText(head.receive(frame(1001, u32le(0xFFFFFFFF) + u32le(1000))), 1001),
              "set_range: scan_start + scan_length 4294968295 outside 1000..30000");
    // The ack of set_range, summed by hand.
    EXPECT_EQ(bytesOf(head.receive(frame(1001, u32le(20000) + u32le(10000)))),
              hex("42 52 02 00 01 00 01 00 | e9 03 | 84 01"));
    const auto range = replyAs<Range>(ask(head, 1204));
    EXPECT_EQ((std::pair{range.scanStart, range.scanLength}), (std::pair{20000u, 10000u}));

    EXPECT_EQ(nackText(head.receive(frame(1002, u32le(343000))), 1002),
              "set_speed_of_sound: speed_of_sound 343000 outside 1300000..1800000");
    EXPECT_EQ(nackText(head.receive(frame(1002, u32le(1800001))), 1002),
              "set_speed_of_sound: speed_of_sound 1800001 outside 1300000..1800000");
    expectAck(head.receive(frame(1002, u32le(1480000))), 1002);
    EXPECT_EQ(replyAs<SpeedOfSound>(ask(head, 1203)).value, 1480000u);

    EXPECT_EQ(nackText(head.receive(frame(1003, hex("02"))), 1003), "set_mode_auto: mode_auto 2 outside 0..1");
    expectAck(head.receive(frame(1003, hex("00"))), 1003);
    EXPECT_EQ(replyAs<ModeAuto>(ask(head, 1205)).value, 0);

    // set_ping_interval: any u16 is a minimum the device may exceed.
    for (const unsigned ms : {0u, 65535u, 36u}) {
        expectAck(head.receive(frame(1004, u16le(ms))), 1004);
        EXPECT_EQ(replyAs<PingInterval>(ask(head, 1206)).value, ms);
    }

    EXPECT_EQ(nackText(head.receive(frame(1005, hex("07"))), 1005), "set_gain_setting: gain_setting 7 outside 0..6");
    expectAck(head.receive(frame(1005, hex("03"))), 1005);
    EXPECT_EQ(replyAs<GainSetting>(ask(head, 1207)).value, 3u);

    EXPECT_EQ(nackText(head.receive(frame(1006, hex("02"))), 1006), "set_ping_enable: ping_enabled 2 outside 0..1");
    expectAck(head.receive(frame(1006, hex("00"))), 1006);
    EXPECT_EQ(replyAs<PingEnable>(ask(head, 1215)).value, 0);

    // set_device_id: 255 is broadcast. The ack comes from the new id.
    EXPECT_EQ(nackText(head.receive(frame(1000, hex("ff"))), 1000), "set_device_id: device_id 255 outside 0..254");
    expectAck(head.receive(frame(1000, hex("2a"))), 1000, 42);
    EXPECT_EQ(replyAs<DeviceId>(ask(head, 1201), 42).value, 42);
    expectAck(head.receive(frame(100, hex("07"))), 100, 7);  // common.json's set_device_id
}

TEST(Ping1D, TheOrderCarriesTheSettings) {
    Ping1DHead head = makeHead();
    head.receive(frame(1001, u32le(500) + u32le(2500)));
    head.receive(frame(1002, u32le(1450000)));
    head.receive(frame(1005, hex("03")));
    const Reaction r = ask(head, 1212);
    ASSERT_TRUE(r.ping);
    EXPECT_DOUBLE_EQ(r.ping->fan.minRange, 0.5);
    EXPECT_DOUBLE_EQ(r.ping->fan.maxRange, 3.0);
    EXPECT_DOUBLE_EQ(r.ping->fan.soundSpeed, 1450.0);
    EXPECT_NEAR(r.ping->fan.gainDb, 20.0 * std::log10(12.9 / 144.0), 1e-9);  // −20.96 dB
}

TEST(Ping1D, TruncatedAndMisfitPayloadsAreNacked) {
    Ping1DHead head = makeHead();
    EXPECT_EQ(nackText(head.receive(frame(1001, u32le(1000))), 1001), "set_range: payload is 4 bytes, expected 8");
    EXPECT_EQ(nackText(head.receive(frame(1004, hex("05"))), 1004),
              "set_ping_interval: payload is 1 bytes, expected 2");
    EXPECT_EQ(nackText(head.receive(frame(6)), 6), "general_request: payload is 0 bytes, expected 2");
    // A get id with a payload is no request.
    EXPECT_EQ(nackText(head.receive(frame(1212, hex("00"))), 1212), "distance: payload is 1 bytes, expected 0");
    // Nothing was changed or ordered.
    EXPECT_EQ(replyAs<PingInterval>(ask(head, 1206)).value, 100);
}

TEST(Ping1D, UnknownAndDeviceOnlyIdsAreNacked) {
    Ping1DHead head = makeHead();
    EXPECT_EQ(nackText(head.receive(frame(4242)), 4242), "unknown message id 4242");
    // set_oss_profile_configuration: the open-source firmware's, not the stock firmware's.
    EXPECT_EQ(nackText(head.receive(frame(1007, hex("c800 00 00"))), 1007), "unknown message id 1007");
    EXPECT_EQ(nackText(head.receive(frame(1, u16le(5))), 1), "message id 1 is sent by the device, not to it");
    EXPECT_EQ(nackText(head.receive(frame(6, u16le(1001))), 6), "general_request: cannot send message id 1001");
    EXPECT_EQ(nackText(head.receive(frame(6, u16le(1209))), 6), "general_request: cannot send message id 1209");
}

TEST(Ping1D, ItResyncsAfterJunkBadChecksumsAndOversizedLengths) {
    Ping1DHead head = makeHead();
    std::string badSum = frame(1210);
    badSum.back() ^= 0x01;
    const std::string oversized = hex("42 52 ff ff ba 04 00 00");  // 65535 bytes announced, over profile's 226
    const std::string truncated = frame(1001, u32le(0) + u32le(2000)).substr(0, 9);
    const std::string bytes =
        std::string("UUUU\0\xff junk B", 13) + badSum + oversized + truncated + frame(1210) + frame(1201);
    // Fed a byte at a time: the answers to the two good requests only.
    std::vector<std::uint16_t> ids;
    for (const char c : bytes)
        for (const auto& m : parseAll(bytesOf(head.receive(std::string(1, c))))) ids.push_back(m.id);
    EXPECT_EQ(ids, (std::vector<std::uint16_t>{id::GeneralInfo, id::DeviceId}));
    // Two bad sums: the flipped one, and the truncated set_range's, read over the 8 bytes after
    // it (a sum of 0x02da against "00 52").
    EXPECT_EQ(head.parserCounters().badChecksums, 2u);
    EXPECT_EQ(head.parserCounters().overlong, 1u);
}

TEST(Ping1D, WithPingsDisabledARequestGetsTheLastMeasurement) {
    Ping1DHead head = makeHead();
    const Reaction first = ask(head, 1212);
    ASSERT_TRUE(first.ping);
    head.onFrame(stepFrame(*first.ping, 120));
    head.receive(frame(1006, hex("00")));
    const Reaction r = ask(head, 1212);
    EXPECT_FALSE(r.ping);
    const auto d = replyAs<Distance>(r);
    EXPECT_EQ(d.pingNumber, 1u);  // no new ping
    // A stream started while disabled waits for set_ping_enable 1.
    EXPECT_FALSE(head.receive(frame(1400, u16le(1300))).ping);
    const Reaction enabled = head.receive(frame(1006, hex("01")));
    expectAck(Reaction{enabled.messages, std::nullopt}, 1006);
    ASSERT_TRUE(enabled.ping);
    EXPECT_EQ(replyAs<Profile>(head.onFrame(stepFrame(*enabled.ping, 120))).pingNumber, 2u);
}

TEST(Ping1D, AutoModeKeepsTheBottomAtSeventyPercent) {
    Ping1DHead head = makeHead();
    const auto ping = [&](int firstBin) {
        const Reaction r = ask(head, 1212);
        EXPECT_TRUE(r.ping);
        const auto d = replyAs<Distance>(head.onFrame(stepFrame(*r.ping, firstBin)));
        return std::pair{d, replyAs<Range>(ask(head, 1204)).scanLength};
    };
    // 0..5 m: the bottom from bin 120 is at 3000 mm; the range becomes 3000 / 0.7 = 4285.7 mm,
    // to be kept while the bottom stays within 3000 ± 10 % of 4286 mm.
    auto [d, length] = ping(120);
    EXPECT_EQ(d.distance, 3000u);
    EXPECT_EQ(length, 4286u);
    // Bins of 21.43 mm now: bin 144 is at 3086 mm, inside: the range stays.
    std::tie(d, length) = ping(144);
    EXPECT_EQ(d.distance, 3086u);
    EXPECT_EQ(length, 4286u);
    // Bin 165 is at 3536 mm, past 3428.6: re-ranged to 3536 / 0.7 = 5051.4.
    std::tie(d, length) = ping(165);
    EXPECT_EQ(d.distance, 3536u);
    EXPECT_EQ(length, 5051u);
    // Lost (nothing in range): the sweep 5 m, 25 m, then 45 m is past 30 m: 5 m again.
    for (const std::uint32_t expected : {5000u, 25000u, 5000u, 25000u}) {
        std::tie(d, length) = ping(1000);
        EXPECT_EQ(d.distance, 0u);
        EXPECT_EQ(d.confidence, 0);
        EXPECT_EQ(length, expected);
    }
    // Manual mode leaves the range alone.
    head.receive(frame(1003, hex("00")));
    std::tie(d, length) = ping(1000);
    EXPECT_EQ(length, 25000u);
}

TEST(Ping1D, GotoBootloaderRebootsSilently) {
    Ping1DHead head = makeHead();
    head.receive(frame(1001, u32le(1000) + u32le(2000)));
    head.receive(frame(1000, hex("05")));
    const Reaction stream = head.receive(frame(1400, u16le(1300)));
    ASSERT_TRUE(stream.ping);
    const Reaction r = head.receive(frame(1100));
    EXPECT_TRUE(r.messages.empty());
    EXPECT_FALSE(head.streaming());
    EXPECT_TRUE(head.onFrame(stepFrame(*stream.ping, 10)).messages.empty());
    const auto range = replyAs<Range>(ask(head, 1204), 5);
    EXPECT_EQ((std::pair{range.scanStart, range.scanLength}), (std::pair{0u, 5000u}));
}

TEST(Ping1D, AFrameOfTheWrongShapeIsRefused) {
    Ping1DHead head = makeHead();
    const Reaction r = ask(head, 1212);
    ASSERT_TRUE(r.ping);
    PingOrder wrong = *r.ping;
    wrong.fan.bins = 100;
    EXPECT_THROW(head.onFrame(stepFrame(wrong, 10)), std::invalid_argument);
}

TEST(Ping1D, ABeamItCannotPingWithIsRefused) {
    sonar::FlsConfig air = sonar::echoSounderBeam();
    air.soundSpeed = 343.0;
    EXPECT_THROW(Ping1DHead(air, -100.0, -20.0), std::invalid_argument);
    EXPECT_THROW(Ping1DHead(sonar::echoSounderBeam(), -20.0, -100.0), std::invalid_argument);
    sonar::FlsConfig tiny = sonar::echoSounderBeam();
    tiny.maxRange = 0.5;
    EXPECT_THROW(Ping1DHead(tiny, -100.0, -20.0), std::invalid_argument);
}
