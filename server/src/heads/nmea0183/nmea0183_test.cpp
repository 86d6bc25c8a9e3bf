// NMEA 0183 depth sentences and the depth sounder head: the exact strings of
// docs/wire-formats.md §4.3 (checked against pynmea2 1.19.0 there), checksums
// XORed independently (Python's functools.reduce over the body), the unit
// conversions, and the head's stream.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "heads/nmea0183/depth_sounder_head.hpp"
#include "heads/nmea0183/nmea_sentences.hpp"
#include "sonar/presets.hpp"

using namespace sonarsim;
using namespace sonarsim::heads::nmea0183;
using sonarsim::heads::PingOrder;
using sonarsim::heads::Reaction;

namespace {

// The frame a renderer gives for `order`: energy from bin `first` on (20 bins), 0 before.
sonar::SonarFrame stepFrame(const PingOrder& order, int first) {
    sonar::SonarFrame f;
    f.beamAzimuths = {0.0f};
    const double bin = (order.fan.maxRange - order.fan.minRange) / order.fan.bins;
    for (int i = 0; i < order.fan.bins; ++i) {
        f.binRanges.push_back(float(order.fan.minRange + (i + 0.5) * bin));
        f.data.push_back(i >= first && i < first + 20 ? 1e-3f : 0.0f);
    }
    return f;
}

DepthSounderSettings settings(double offset, double rate) {
    DepthSounderSettings s;
    s.offset = offset;
    s.rate = rate;
    return s;
}

}  // namespace

TEST(Nmea0183Sentences, TheChecksumIsTheXorBetweenDollarAndStar) {
    EXPECT_EQ(checksum("A"), "41");
    EXPECT_EQ(checksum("AB"), "03");  // 0x41 ^ 0x42
    EXPECT_EQ(checksum(""), "00");
    EXPECT_EQ(sentence("AB"), "$AB*03\r\n");
}

TEST(Nmea0183Sentences, DptIsTheReferenceString) {
    // docs/wire-formats.md §4.3: str(pynmea2.DPT('SD', 'DPT', ('3.75', '0.50', '100.0'))).
    EXPECT_EQ(dpt("SD", 3.75, 0.5, 100.0), "$SDDPT,3.75,0.50,100.0*50\r\n");
    EXPECT_EQ(dpt("II", 12.344, -0.3, 50.0), "$IIDPT,12.34,-0.30,50.0*6D\r\n");
}

TEST(Nmea0183Sentences, DbtGivesFeetMetresAndFathoms) {
    // 3.75 m = 12.303 ft (0.3048 m) = 2.0505 fathoms (1.8288 m). The reference's *00 is right:
    // the XOR of "SDDBT,12.30,f,3.75,M,2.05,F" is 0x00 (Python and pynmea2 agree).
    EXPECT_EQ(dbt("SD", 3.75), "$SDDBT,12.30,f,3.75,M,2.05,F*00\r\n");
    // 3 m = 9.8425 ft = 1.6404 fathoms.
    EXPECT_EQ(dbt("SD", 3.0), "$SDDBT,9.84,f,3.00,M,1.64,F*33\r\n");
    EXPECT_DOUBLE_EQ(kMetresPerFathom, 1.8288);
}

TEST(Nmea0183Sentences, NoDepthLeavesTheDepthFieldsEmpty) {
    EXPECT_EQ(dbt("SD", std::nullopt), "$SDDBT,,f,,M,,F*28\r\n");
    EXPECT_EQ(dpt("SD", std::nullopt, 0.5, 30.0), "$SDDPT,,0.50,30.0*7D\r\n");
}

TEST(Nmea0183Sentences, ATalkerIsTwoUpperCaseLetters) {
    EXPECT_TRUE(isTalker("SD"));
    EXPECT_TRUE(isTalker("II"));
    EXPECT_FALSE(isTalker("sd"));
    EXPECT_FALSE(isTalker("SDX"));
    EXPECT_FALSE(isTalker("S"));
    EXPECT_FALSE(isTalker("S1"));
}

TEST(Nmea0183Head, ItPingsFromTheStartAndSendsDbtAndDptPerPing) {
    DepthSounderHead head(sonar::echoSounderBeam(), settings(0.5, 5.0));
    const Reaction first = head.start();
    EXPECT_TRUE(first.messages.empty());
    ASSERT_TRUE(first.ping);
    EXPECT_EQ(first.ping->fan.beams, 1);
    EXPECT_EQ(first.ping->fan.bins, 200);
    EXPECT_DOUBLE_EQ(first.ping->fan.maxRange, 30.0);
    EXPECT_DOUBLE_EQ(first.ping->fan.frequency, 115e3);
    EXPECT_DOUBLE_EQ(first.ping->delay, 0.0);
    // 200 bins of 150 mm: a bottom from bin 20 is at 3.00 m.
    const Reaction r = head.onFrame(stepFrame(*first.ping, 20));
    ASSERT_EQ(r.messages.size(), 2u);
    EXPECT_EQ(r.messages[0], "$SDDBT,9.84,f,3.00,M,1.64,F*33\r\n");
    EXPECT_EQ(r.messages[1], "$SDDPT,3.00,0.50,30.0*60\r\n");
    ASSERT_TRUE(r.ping);
    EXPECT_DOUBLE_EQ(r.ping->interval, 0.2);  // 5 Hz
    // No bottom in range: the depth fields go empty, the stream goes on.
    const Reaction lost = head.onFrame(stepFrame(*r.ping, 1000));
    ASSERT_EQ(lost.messages.size(), 2u);
    EXPECT_EQ(lost.messages[0], "$SDDBT,,f,,M,,F*28\r\n");
    EXPECT_EQ(lost.messages[1], "$SDDPT,,0.50,30.0*7D\r\n");
    EXPECT_TRUE(lost.ping);
}

TEST(Nmea0183Head, InputIsIgnored) {
    DepthSounderHead head(sonar::echoSounderBeam(), settings(0.0, 1.0));
    const Reaction r = head.receive("$GPGGA,junk\r\n\x01\x02");
    EXPECT_TRUE(r.messages.empty());
    EXPECT_FALSE(r.ping);
    EXPECT_EQ(head.ignoredBytes(), 15u);
    // Before start() nothing was ordered: a frame gives nothing.
    EXPECT_TRUE(head.onFrame(stepFrame(PingOrder{sonar::echoSounderBeam()}, 20)).messages.empty());
}

TEST(Nmea0183Head, MaxRangeSetsTheSoundedRangeAndDptsField) {
    DepthSounderSettings s = settings(0.0, 1.0);
    s.maxRange = 12.5;
    s.talker = "II";
    DepthSounderHead head(sonar::echoSounderBeam(), s);
    const Reaction first = head.start();
    ASSERT_TRUE(first.ping);
    EXPECT_DOUBLE_EQ(first.ping->fan.maxRange, 12.5);
    // Bins of 62.5 mm: bin 48 is at 3.00 m.
    const Reaction r = head.onFrame(stepFrame(*first.ping, 48));
    ASSERT_EQ(r.messages.size(), 2u);
    EXPECT_EQ(r.messages[1], "$IIDPT,3.00,0.00,12.5*77\r\n");  // XOR of IIDPT,3.00,0.00,12.5, by hand
    EXPECT_DOUBLE_EQ(r.ping->interval, 1.0);
}

TEST(Nmea0183Head, SettingsOutOfRangeAreRefused) {
    const auto refused = [](DepthSounderSettings s, const std::string& field) {
        try {
            DepthSounderHead(sonar::echoSounderBeam(), s);
            ADD_FAILURE() << field << " was taken";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("nmea0183: " + field + " "), std::string::npos) << e.what();
        }
    };
    DepthSounderSettings s;
    s.talker = "sd";
    refused(s, "talker");
    s = {};
    s.rate = 0.0;
    refused(s, "rate");
    s = {};
    s.offset = std::numeric_limits<double>::quiet_NaN();
    refused(s, "offset");
    s = {};
    s.maxRange = 0.0;
    refused(s, "max_range");
}
