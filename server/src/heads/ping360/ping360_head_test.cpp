// The Ping protocol codec and the Ping360 head: captured brping bytes,
// parser resync, and the head's replies, sweep and refusals.
#include "heads/ping360/ping360_head.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "heads/head_bytes_test.hpp"

using namespace sonarsim;
using sonarsim::test::bytesOf;
using sonarsim::test::hex;
using namespace sonarsim::heads::ping360;
using sonarsim::heads::PingOrder;
using sonarsim::heads::Reaction;

namespace {

// A Ping360 at 1500 m/s whose codes span −90..−5 dB.
Ping360Head makeHead() {
    sonar::FlsConfig beam;
    beam.soundSpeed = 1500.0;
    return Ping360Head(beam, -90.0, -5.0);
}

// Exact bytes sent by brping 0.2.5 (reference §1.1).
const std::string kGeneralRequest5 = hex("42 52 02 00 06 00 00 00 05 00 a1 00");
const std::string kGeneralRequest2300 = hex("42 52 02 00 06 00 00 00 fc 08 a0 01");
const std::string kGeneralRequest4 = hex("42 52 02 00 06 00 00 00 04 00 a0 00");
const std::string kSetNumberOfSamples = hex("42 52 0e 00 29 0a 00 00 | 01 00 0000 2000 5000 e402 c800 00 00 | f4 02");
const std::string kTransmitAngle360 = hex("42 52 0e 00 29 0a 00 00 | 00 00 6801 2000 5000 e402 c800 01 00 | 5d 03");
const std::string kAutoTransmit = hex("42 52 10 00 2a 0a 00 00 | 01 01 2000 5000 e402 2c01 0000 8f01 01 00 | ee 02");
const std::string kMotorOff = hex("42 52 00 00 57 0b 00 00 f6 00");

std::vector<Message> parseAll(const std::string& bytes) {
    Parser parser(kMaxPayload);
    parser.feed(bytes.data(), bytes.size());
    std::vector<Message> out;
    while (auto m = parser.next()) out.push_back(*m);
    return out;
}

Message only(const std::string& bytes) {
    const auto all = parseAll(bytes);
    EXPECT_EQ(all.size(), 1u);
    return all.empty() ? Message{} : all.front();
}

// The single message a reply holds, checked to come from device 1 to host 0.
template <typename T>
T replyAs(const Reaction& r) {
    const Message m = only(bytesOf(r));
    EXPECT_EQ(m.id, T::id);
    EXPECT_EQ(m.src, 1);
    EXPECT_EQ(m.dst, 0);
    return T::decode(m.payload);
}

Nack nackOf(const Reaction& r) { return replyAs<Nack>(r); }

sonar::SonarFrame oneBeam(const std::vector<float>& energy) {
    sonar::SonarFrame f;
    f.beamAzimuths = {0.0f};
    for (std::size_t i = 0; i < energy.size(); ++i) f.binRanges.push_back(float(i));
    f.data = energy;
    return f;
}

sonar::SonarFrame silent(const PingOrder& order) {
    return oneBeam(std::vector<float>(std::size_t(order.fan.bins), 0.0f));
}

int gradiansOf(double azimuth) { return (int(std::lround(azimuth * 400.0 / (2.0 * M_PI))) + 400) % 400; }

Transducer transducer(std::uint16_t angle, std::uint16_t samples, std::uint8_t transmit) {
    Transducer t;
    t.mode = 1;
    t.angle = angle;
    t.transmitDuration = 32;
    t.samplePeriod = 80;
    t.transmitFrequency = 740;
    t.numberOfSamples = samples;
    t.transmit = transmit;
    return t;
}

AutoTransmit autoTransmit(std::uint16_t start, std::uint16_t stop, std::uint8_t steps, std::uint8_t delay = 0) {
    AutoTransmit a;
    a.mode = 1;
    a.transmitDuration = 32;
    a.samplePeriod = 80;
    a.transmitFrequency = 740;
    a.numberOfSamples = 200;
    a.startAngle = start;
    a.stopAngle = stop;
    a.numSteps = steps;
    a.delay = delay;
    return a;
}

// The angles of `count` pings of the sweep the head has just started with
// `first`, as its auto_device_data report them; each order agrees.
std::vector<int> sweepAngles(Ping360Head& head, PingOrder first, int count) {
    std::vector<int> angles;
    PingOrder order = first;
    for (int i = 0; i < count; ++i) {
        const Reaction r = head.onFrame(silent(order));
        const auto data = replyAs<AutoDeviceData>(r);
        EXPECT_EQ(gradiansOf(order.azimuth), data.angle);
        angles.push_back(data.angle);
        if (!r.ping) {
            ADD_FAILURE() << "the sweep stopped after " << i + 1 << " pings";
            break;
        }
        order = *r.ping;
    }
    return angles;
}

}  // namespace

TEST(PingProtocol, CapturedRequestsDecodeAndReencode) {
    const Message r5 = only(kGeneralRequest5);
    EXPECT_EQ(r5.id, id::GeneralRequest);
    EXPECT_EQ(r5.src, 0);
    EXPECT_EQ(r5.dst, 0);
    EXPECT_EQ(GeneralRequest::decode(r5.payload).requestedId, 5);
    EXPECT_EQ(GeneralRequest::decode(only(kGeneralRequest2300).payload).requestedId, 2300);
    EXPECT_EQ(GeneralRequest::decode(only(kGeneralRequest4).payload).requestedId, 4);
    for (const auto& bytes : {kGeneralRequest5, kGeneralRequest2300, kGeneralRequest4})
        EXPECT_EQ(encode(message(GeneralRequest::decode(only(bytes).payload))), bytes);

    const Message motorOff = only(kMotorOff);
    EXPECT_EQ(motorOff.id, id::MotorOff);
    MotorOff::decode(motorOff.payload);
    EXPECT_EQ(encode(message(MotorOff{})), kMotorOff);
}

TEST(PingProtocol, CapturedTransducerAndAutoTransmitDecodeAndReencode) {
    const auto n = Transducer::decode(only(kSetNumberOfSamples).payload);
    EXPECT_EQ(n.mode, 1);
    EXPECT_EQ(n.gainSetting, 0);
    EXPECT_EQ(n.angle, 0);
    EXPECT_EQ(n.transmitDuration, 32);
    EXPECT_EQ(n.samplePeriod, 80);
    EXPECT_EQ(n.transmitFrequency, 740);
    EXPECT_EQ(n.numberOfSamples, 200);
    EXPECT_EQ(n.transmit, 0);
    EXPECT_EQ(encode(message(n)), kSetNumberOfSamples);

    const auto t = Transducer::decode(only(kTransmitAngle360).payload);
    EXPECT_EQ(t.mode, 0);  // brping's transmitAngle() sends mode 0
    EXPECT_EQ(t.angle, 360);
    EXPECT_EQ(t.numberOfSamples, 200);
    EXPECT_EQ(t.transmit, 1);
    EXPECT_EQ(encode(message(t)), kTransmitAngle360);

    const auto a = AutoTransmit::decode(only(kAutoTransmit).payload);
    EXPECT_EQ(a.mode, 1);
    EXPECT_EQ(a.gainSetting, 1);
    EXPECT_EQ(a.transmitDuration, 32);
    EXPECT_EQ(a.samplePeriod, 80);
    EXPECT_EQ(a.transmitFrequency, 740);
    EXPECT_EQ(a.numberOfSamples, 300);
    EXPECT_EQ(a.startAngle, 0);
    EXPECT_EQ(a.stopAngle, 399);
    EXPECT_EQ(a.numSteps, 1);
    EXPECT_EQ(a.delay, 0);
    EXPECT_EQ(encode(message(a)), kAutoTransmit);
}

TEST(PingProtocol, DeviceDataCarriesItsDataLength) {
    DeviceData d;
    d.mode = 1;
    d.angle = 0x0102;
    d.numberOfSamples = 3;
    d.data = hex("0a 0b 0c");
    const std::string payload = d.encode();
    EXPECT_EQ(payload, hex("01 00 0201 0000 0000 0000 0300 0300 0a0b0c"));
    EXPECT_EQ(DeviceData::decode(payload).data, d.data);
    try {
        DeviceData::decode(payload.substr(0, payload.size() - 1));
        ADD_FAILURE() << "a short vector was taken";
    } catch (const LayoutError& e) {
        EXPECT_STREQ(e.what(), "device_data: data_length is 3, but 2 bytes follow");
    }
}

TEST(PingProtocol, WrongPayloadLengthNamesTypeAndLengths) {
    try {
        Transducer::decode(std::string(13, '\0'));
        ADD_FAILURE() << "13 bytes were taken for a transducer";
    } catch (const LayoutError& e) {
        EXPECT_STREQ(e.what(), "transducer: payload is 13 bytes, expected 14");
    }
    EXPECT_THROW(AutoTransmit::decode(std::string(17, '\0')), LayoutError);
    EXPECT_THROW(MotorOff::decode("x"), LayoutError);
    EXPECT_THROW(GeneralRequest::decode(""), LayoutError);
    EXPECT_THROW(AutoDeviceData::decode(std::string(19, '\0')), LayoutError);
}

TEST(PingProtocol, ParserSkipsJunkAndResyncsAfterABadChecksum) {
    std::string badChecksum = kGeneralRequest4;
    badChecksum[10] = char(0xa1);
    const std::string stream = "xyz" + std::string(10, 'U') + kGeneralRequest5 + badChecksum + kMotorOff;

    // Whole, and a byte at a time: the same frames and counts.
    for (const bool byteAtATime : {false, true}) {
        Parser parser(kMaxPayload);
        std::vector<Message> got;
        if (byteAtATime) {
            for (const char c : stream) {
                parser.feed(&c, 1);
                while (auto m = parser.next()) got.push_back(*m);
            }
        } else {
            parser.feed(stream.data(), stream.size());
            while (auto m = parser.next()) got.push_back(*m);
        }
        ASSERT_EQ(got.size(), 2u);
        EXPECT_EQ(got[0].id, id::GeneralRequest);
        EXPECT_EQ(GeneralRequest::decode(got[0].payload).requestedId, 5);
        EXPECT_EQ(got[1].id, id::MotorOff);
        // 3 + 10 before the first frame, then all 12 bytes of the bad one
        // (which holds no other 'B').
        EXPECT_EQ(parser.counters().junkBytes, 25u);
        EXPECT_EQ(parser.counters().badChecksums, 1u);
        EXPECT_EQ(parser.counters().overlong, 0u);
        EXPECT_EQ(parser.counters().autobaudRuns, 1u);
    }
}

TEST(PingProtocol, ParserSkipsAnAbsurdLengthAndAFalseStart) {
    // 'B' 'R' with length 0xFFFF is refused at once, without waiting for 64 KiB.
    const auto afterOverlong = parseAll(hex("42 52 ff ff 06 00") + kGeneralRequest5);
    ASSERT_EQ(afterOverlong.size(), 1u);
    EXPECT_EQ(GeneralRequest::decode(afterOverlong[0].payload).requestedId, 5);

    Parser parser(kMaxPayload);
    const std::string overlong = hex("42 52 ff ff");
    parser.feed(overlong.data(), overlong.size());
    EXPECT_FALSE(parser.next());
    EXPECT_EQ(parser.counters().overlong, 1u);

    // A false start whose claimed length swallows the start of a good frame:
    // its checksum fails and the good frame is still found.
    const auto afterFalseStart = parseAll(hex("42 52 05 00") + kGeneralRequest5);
    ASSERT_EQ(afterFalseStart.size(), 1u);
    EXPECT_EQ(afterFalseStart[0].payload, GeneralRequest{5}.encode());
}

TEST(Ping360, InitializeGetsProtocolVersionThenDeviceData) {
    Ping360Head head = makeHead();
    // protocol_version 1.0.0 from device 1: sum 42+52+04+05+01+01 = 0x9f.
    const Reaction version = head.handle(only(kGeneralRequest5));
    EXPECT_EQ(bytesOf(version), hex("42 52 04 00 05 00 01 00 | 01 00 00 00 | 9f 00"));
    EXPECT_FALSE(version.ping);

    const Reaction data = head.handle(only(kGeneralRequest2300));
    EXPECT_FALSE(data.ping);
    const auto d = replyAs<DeviceData>(data);
    // The boot defaults, before any ping.
    EXPECT_EQ(d.mode, 1);
    EXPECT_EQ(d.gainSetting, 0);
    EXPECT_EQ(d.angle, 0);
    EXPECT_EQ(d.transmitDuration, 32);
    EXPECT_EQ(d.samplePeriod, 80);
    EXPECT_EQ(d.transmitFrequency, 740);
    EXPECT_EQ(d.numberOfSamples, 1024);
    EXPECT_TRUE(d.data.empty());

    const auto info = replyAs<DeviceInformation>(head.handle(only(kGeneralRequest4)));
    EXPECT_EQ(info.deviceType, 2);
    EXPECT_EQ(info.firmwareMajor, 3);
    EXPECT_EQ(info.firmwareMinor, 3);
    EXPECT_EQ(info.firmwarePatch, 1);
}

TEST(Ping360, TransducerWithoutTransmitRepliesAtOnce) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(only(kSetNumberOfSamples));
    EXPECT_FALSE(r.ping);
    const auto d = replyAs<DeviceData>(r);
    EXPECT_EQ(d.mode, 1);
    EXPECT_EQ(d.numberOfSamples, 200);
    EXPECT_TRUE(d.data.empty());
    EXPECT_EQ(head.settings().numberOfSamples, 200);
}

TEST(Ping360, TransducerTransmitOrdersAPingAndRepliesWithItsData) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(only(kTransmitAngle360));  // mode 0, as brping sends it
    EXPECT_TRUE(r.messages.empty());
    ASSERT_TRUE(r.ping);
    EXPECT_NEAR(r.ping->azimuth, -40.0 * 2.0 * M_PI / 400.0, 1e-12);  // 360 grad: 36° to port
    EXPECT_EQ(r.ping->fan.bins, 200);
    EXPECT_NEAR(r.ping->fan.maxRange, 80 * 25e-9 * 200 * 1500.0 / 2.0, 1e-12);  // 0.3 m
    EXPECT_DOUBLE_EQ(r.ping->fan.frequency, 740e3);
    EXPECT_DOUBLE_EQ(r.ping->delay, 0.0);

    // Window [-90, -5] dB over 255 codes: 3 codes a dB.
    std::vector<float> energy(200, 0.0f);
    energy[1] = 1e-9f;  // -90 dB → 0
    energy[2] = 1e-6f;  // -60 dB → 30 · 3 = 90
    energy[3] = 1e-3f;  // -30 dB → 60 · 3 = 180
    energy[4] = 1.0f;   //   0 dB → clamped to 255
    energy[5] = -1.0f;  // no echo → 0
    const Reaction done = head.onFrame(oneBeam(energy));
    EXPECT_FALSE(done.ping);
    const auto d = replyAs<DeviceData>(done);
    EXPECT_EQ(d.angle, 360);
    EXPECT_EQ(d.mode, 1);
    ASSERT_EQ(d.data.size(), 200u);
    EXPECT_EQ(d.data.substr(0, 6), hex("00 00 5a b4 ff 00"));
    EXPECT_EQ(d.data.find_first_not_of('\0', 6), std::string::npos);

    // The order is answered once.
    EXPECT_TRUE(head.onFrame(oneBeam(energy)).messages.empty());
}

TEST(Ping360, OrderRangeFollowsTheSamplePeriodFormula) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(message(transducer(100, 1200, 1)));
    ASSERT_TRUE(r.ping);
    // sample_period · 25 ns · number_of_samples · c / 2 (reference §1.3).
    EXPECT_NEAR(r.ping->fan.maxRange, 80 * 25e-9 * 1200 * 1500.0 / 2.0, 1e-12);
    EXPECT_NEAR(r.ping->fan.maxRange, 1.8, 1e-12);
    EXPECT_NEAR(r.ping->azimuth, M_PI / 2.0, 1e-12);  // 100 grad: starboard
}

TEST(Ping360, RejectsAFrameOfTheWrongShape) {
    Ping360Head head = makeHead();
    head.handle(message(transducer(0, 200, 1)));
    EXPECT_THROW(head.onFrame(oneBeam(std::vector<float>(199, 0.0f))), std::invalid_argument);
}

TEST(Ping360, AutoTransmitSweepsTheFullCircle) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(only(kAutoTransmit));  // 0..399, 1 step
    EXPECT_TRUE(r.messages.empty());
    ASSERT_TRUE(r.ping);
    EXPECT_EQ(r.ping->fan.bins, 300);
    EXPECT_TRUE(head.autoTransmitting());
    EXPECT_EQ(sweepAngles(head, *r.ping, 3), (std::vector<int>{0, 1, 2}));

    // start == stop is a full circle too; it wraps past 399.
    const Reaction wrap = head.handle(message(autoTransmit(390, 390, 4, 7)));
    ASSERT_TRUE(wrap.ping);
    EXPECT_DOUBLE_EQ(wrap.ping->delay, 0.0);
    const Reaction second = head.onFrame(silent(*wrap.ping));
    const auto first = replyAs<AutoDeviceData>(second);
    EXPECT_EQ(first.angle, 390);
    EXPECT_EQ(first.startAngle, 390);
    EXPECT_EQ(first.stopAngle, 390);
    EXPECT_EQ(first.numSteps, 4);
    EXPECT_EQ(first.delay, 7);
    EXPECT_EQ(first.numberOfSamples, 200);
    EXPECT_EQ(first.data.size(), 200u);
    ASSERT_TRUE(second.ping);
    EXPECT_NEAR(second.ping->delay, 0.007, 1e-12);
    EXPECT_EQ(sweepAngles(head, *second.ping, 4), (std::vector<int>{394, 398, 2, 6}));
}

TEST(Ping360, AutoTransmitBouncesInASector) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(message(autoTransmit(10, 20, 4)));
    ASSERT_TRUE(r.ping);
    EXPECT_EQ(sweepAngles(head, *r.ping, 8), (std::vector<int>{10, 14, 18, 20, 16, 12, 10, 14}));

    // A sector through 0, from 395 clockwise to 5.
    const Reaction across = head.handle(message(autoTransmit(395, 5, 3)));
    ASSERT_TRUE(across.ping);
    EXPECT_EQ(sweepAngles(head, *across.ping, 10), (std::vector<int>{395, 398, 1, 4, 5, 2, 399, 396, 395, 398}));
}

TEST(Ping360, MotorOffAcksAndStopsTheSweep) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(only(kAutoTransmit));
    ASSERT_TRUE(r.ping);
    const Reaction off = head.handle(only(kMotorOff));
    // ack(2903) from device 1: sum 42+52+02+01+01+57+0b = 0xfa.
    EXPECT_EQ(bytesOf(off), hex("42 52 02 00 01 00 01 00 | 57 0b | fa 00"));
    EXPECT_FALSE(head.autoTransmitting());
    // The ping in flight is not reported.
    EXPECT_TRUE(head.onFrame(silent(*r.ping)).messages.empty());
}

TEST(Ping360, LineBreakStopsTheSweep) {
    Ping360Head head = makeHead();
    const Reaction r = head.handle(only(kAutoTransmit));
    ASSERT_TRUE(r.ping);
    head.onBreak();
    EXPECT_FALSE(head.autoTransmitting());
    const Reaction after = head.onFrame(silent(*r.ping));
    EXPECT_TRUE(after.messages.empty());
    EXPECT_FALSE(after.ping);
}

TEST(Ping360, NacksUnknownIdsAndBadLengths) {
    Ping360Head head = makeHead();
    const auto unknown = nackOf(head.handle(Message{1234, 0, 0, ""}));
    EXPECT_EQ(unknown.nackedId, 1234);
    EXPECT_EQ(unknown.text, "unknown message id 1234");

    const auto shortTransducer = nackOf(head.handle(Message{id::Transducer, 0, 0, std::string(13, '\0')}));
    EXPECT_EQ(shortTransducer.nackedId, id::Transducer);
    EXPECT_EQ(shortTransducer.text, "transducer: payload is 13 bytes, expected 14");

    const auto request = nackOf(head.handle(message(GeneralRequest{id::AutoDeviceData})));
    EXPECT_EQ(request.nackedId, id::GeneralRequest);
    EXPECT_EQ(request.text, "general_request: cannot send message id 2301");
}

TEST(Ping360, NacksOutOfRangeValuesNamingTheField) {
    Ping360Head head = makeHead();
    const auto nackFor = [&](Transducer t) { return nackOf(head.handle(message(t))); };

    const auto many = nackFor(transducer(0, 1300, 0));
    EXPECT_EQ(many.nackedId, id::Transducer);
    EXPECT_EQ(many.text, "transducer: number_of_samples 1300 outside 200..1200");
    EXPECT_EQ(nackFor(transducer(0, 199, 0)).text, "transducer: number_of_samples 199 outside 200..1200");
    EXPECT_EQ(nackFor(transducer(400, 200, 0)).text, "transducer: angle 400 outside 0..399");
    Transducer fast = transducer(0, 200, 0);
    fast.samplePeriod = 79;
    EXPECT_EQ(nackFor(fast).text, "transducer: sample_period 79 outside 80..40000");
    Transducer loud = transducer(0, 200, 0);
    loud.gainSetting = 3;
    EXPECT_EQ(nackFor(loud).text, "transducer: gain_setting 3 outside 0..2");
    const auto steps = nackOf(head.handle(message(autoTransmit(0, 399, 11))));
    EXPECT_EQ(steps.nackedId, id::AutoTransmit);
    EXPECT_EQ(steps.text, "auto_transmit: num_steps 11 outside 1..10");
    EXPECT_FALSE(head.autoTransmitting());

    // A refused message changes nothing.
    EXPECT_EQ(head.settings().numberOfSamples, 1024);
    EXPECT_EQ(head.settings().angle, 0);
}

TEST(Ping360, SetDeviceIdChangesTheSource) {
    Ping360Head head = makeHead();
    const Message ack = only(bytesOf(head.handle(message(SetDeviceId{7}))));
    EXPECT_EQ(ack.id, id::Ack);
    EXPECT_EQ(Ack::decode(ack.payload).ackedId, id::SetDeviceId);
    EXPECT_EQ(only(bytesOf(head.handle(only(kGeneralRequest5)))).src, 7);
    const Message refused = only(bytesOf(head.handle(message(SetDeviceId{0}))));
    EXPECT_EQ(refused.id, id::Nack);
    EXPECT_EQ(Nack::decode(refused.payload).text, "set_device_id: id 0 outside 1..254");
}

TEST(Ping360, ResetRestoresBootSettingsSilently) {
    Ping360Head head = makeHead();
    head.handle(only(kAutoTransmit));
    const Reaction r = head.handle(message(Reset{}));
    EXPECT_TRUE(r.messages.empty());
    EXPECT_FALSE(r.ping);
    EXPECT_FALSE(head.autoTransmitting());
    EXPECT_EQ(head.settings().numberOfSamples, 1024);
    EXPECT_EQ(head.settings().gainSetting, 0);
}
