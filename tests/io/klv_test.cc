// MISB ST 0601 KLV decoding (io/klv.h) against public vectors (see
// tests/io/data/klv/README.md), and the reader's behaviour on broken packets.
#include "eocal/io/klv.h"
#include "eocal/io/klv_sightings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "testing/examples.h"

namespace eocal::io {
namespace {

std::vector<std::uint8_t> Bytes(std::initializer_list<int> b) { return std::vector<std::uint8_t>(b.begin(), b.end()); }

std::vector<std::uint8_t> ReadVector(const std::string& name) {
  std::ifstream in(std::string(EOCAL_SOURCE_DIR) + "/tests/io/data/klv/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

KlvScan Scan(const std::vector<std::uint8_t>& bytes) {
  KlvScan scan;
  ScanKlv(bytes, scan);
  return scan;
}

// The "Dynamic Only" sample: its checksum (0xC850) is the standard's sum
// over its bytes.
TEST(KlvDecoding, TheSt0902SamplePacketDecodesToItsValues) {
  const KlvScan scan = Scan(ReadVector("st0902_dynamic_only.bin"));
  ASSERT_EQ(scan.packets.size(), 1U);
  EXPECT_TRUE(scan.defects.empty());
  const KlvPacket& p = scan.packets[0];
  EXPECT_TRUE(p.checksum_ok);
  EXPECT_EQ(p.offset, 0U);
  // klvdata's interpretations of the same bytes (decoded values). eocal
  // computes the standard's (range / counts) * raw; klvdata maps the
  // integer's domain onto the range, which rounds differently in the last
  // few bits: equal within 1e-14 relative, far below a count.
  EXPECT_DOUBLE_EQ(*p[KlvField::kTime], 1231798102.0);  // 2009-01-12 22:08:22 UTC
  auto same = [](double a, double b) { EXPECT_NEAR(a, b, 1e-14 * std::abs(b)); };
  same(*p[KlvField::kPlatformHeading], 159.97436484321355);
  same(*p[KlvField::kPlatformPitch], -0.4315317239905987);
  same(*p[KlvField::kPlatformRoll], 3.4058656575212893);
  same(*p[KlvField::kSensorLat], 60.176822966978335);
  same(*p[KlvField::kSensorLon], 128.42675904204452);
  // The standard's example values, which the bytes encode to within half a count.
  auto near = [&](KlvField f, double value) { EXPECT_NEAR(*p[f], value, KlvStep(f) / 2) << InfoOf(f).column; };
  near(KlvField::kSensorTrueAlt, 14190.72);
  near(KlvField::kSensorHfov, 144.5713);
  near(KlvField::kSensorVfov, 152.6436);
  near(KlvField::kSensorRelAzimuth, 160.719211474396);
  near(KlvField::kSensorRelElevation, -168.792324833941);
  EXPECT_EQ(*p[KlvField::kSensorRelRoll], 0);  // this sample's tag 20 is 00 00 00 00
  near(KlvField::kSlantRange, 68590.9832);
  near(KlvField::kFrameCenterLat, -10.5423886331461);
  near(KlvField::kFrameCenterLon, 29.157890122923);
  near(KlvField::kFrameCenterElevation, 3216.037);
  EXPECT_EQ(*p[KlvField::kLsVersion], 6);
  EXPECT_FALSE(p[KlvField::kTargetLat]);  // not in the packet: empty
}

// The "Dynamic and Constant" sample as klvdata keeps it was edited by hand
// (its test says so: a nested security set and tag 94 inserted): its stored
// checksum 0xAA43, which klvdata's test_checksum quotes, is not the sum of
// its bytes (0x3E1E; without tag 94 0xC64D). klvdata does not verify
// checksums; eocal does, and follows the standard: the packet is a row with
// checksum_ok 0, its fields decoded and its nested set skipped.
TEST(KlvDecoding, TheHandEditedSamplePacketFailsItsChecksumAndStillDecodes) {
  const std::vector<std::uint8_t> bytes = ReadVector("st0902_dynamic_constant.bin");
  EXPECT_EQ(KlvChecksum({bytes.data(), bytes.size() - 2}), 0x3E1E);
  const KlvScan scan = Scan(bytes);
  ASSERT_EQ(scan.packets.size(), 1U);
  EXPECT_FALSE(scan.packets[0].checksum_ok);
  ASSERT_EQ(scan.defects.size(), 1U);
  EXPECT_EQ(scan.defects[0].what, "checksum");
  EXPECT_DOUBLE_EQ(*scan.packets[0][KlvField::kPlatformHeading], 159.97436484321355);
  EXPECT_EQ(*scan.packets[0][KlvField::kLsVersion], 6);  // after the nested set (tag 48)
}

// klvdata's single items: each decodes to the standard's value within half
// a count, and the value encodes back to the same bytes (klvdata asserts
// both directions).
struct ItemVector {
  KlvField field;
  std::vector<std::uint8_t> item;  // tag, length, value
  double value;
};
class KlvItemVectors : public ::testing::TestWithParam<ItemVector> {};

TEST_P(KlvItemVectors, DecodesToTheStandardsValueAndEncodesBackToItsBytes) {
  const ItemVector& v = GetParam();
  const KlvScan scan = Scan(EncodeKlvPacket({{v.item[0], {v.item.begin() + 2, v.item.end()}}}));
  ASSERT_EQ(scan.packets.size(), 1U);
  ASSERT_TRUE(scan.packets[0].checksum_ok);
  ASSERT_TRUE(scan.packets[0][v.field]);
  EXPECT_NEAR(*scan.packets[0][v.field], v.value, KlvStep(v.field) / 2);
  const KlvItem encoded = EncodeKlvField(v.field, v.value);
  EXPECT_EQ(encoded.tag, v.item[0]);
  EXPECT_EQ(encoded.value, std::vector<std::uint8_t>(v.item.begin() + 2, v.item.end()));
}

INSTANTIATE_TEST_SUITE_P(
    Klvdata, KlvItemVectors,
    ::testing::Values(ItemVector{KlvField::kPlatformHeading, Bytes({0x05, 0x02, 0x71, 0xC2}), 159.9744},
                      ItemVector{KlvField::kSensorLat, Bytes({0x0D, 0x04, 0x55, 0x95, 0xB6, 0x6D}), 60.1768229669783},
                      ItemVector{KlvField::kSensorLon, Bytes({0x0E, 0x04, 0x5B, 0x53, 0x60, 0xC4}), 128.426759042045},
                      ItemVector{KlvField::kSensorTrueAlt, Bytes({0x0F, 0x02, 0xC2, 0x21}), 14190.72},
                      ItemVector{KlvField::kSensorHfov, Bytes({0x10, 0x02, 0xCD, 0x9C}), 144.5713},
                      ItemVector{KlvField::kSensorVfov, Bytes({0x11, 0x02, 0xD9, 0x17}), 152.6436},
                      ItemVector{KlvField::kSensorRelAzimuth, Bytes({0x12, 0x04, 0x72, 0x4A, 0x0A, 0x20}), 160.719211474396},
                      ItemVector{KlvField::kSensorRelElevation, Bytes({0x13, 0x04, 0x87, 0xF8, 0x4B, 0x86}), -168.792324833941},
                      ItemVector{KlvField::kSensorRelRoll, Bytes({0x14, 0x04, 0x7D, 0xC5, 0x5E, 0xCE}), 176.865437690572},
                      ItemVector{KlvField::kSlantRange, Bytes({0x15, 0x04, 0x03, 0x83, 0x09, 0x26}), 68590.9832},
                      ItemVector{KlvField::kFrameCenterLat, Bytes({0x17, 0x04, 0xF1, 0x01, 0xA2, 0x29}), -10.5423886331461},
                      ItemVector{KlvField::kFrameCenterLon, Bytes({0x18, 0x04, 0x14, 0xBC, 0x08, 0x2B}), 29.157890122923},
                      ItemVector{KlvField::kFrameCenterElevation, Bytes({0x19, 0x02, 0x34, 0xF3}), 3216.037},
                      ItemVector{KlvField::kTargetLat, Bytes({0x28, 0x04, 0x8F, 0x69, 0x52, 0x62}), -79.1638500518929},
                      ItemVector{KlvField::kTargetLon, Bytes({0x29, 0x04, 0x76, 0x54, 0x57, 0xF2}), 166.400812960416},
                      ItemVector{KlvField::kTargetElevation, Bytes({0x2A, 0x02, 0xF8, 0x23}), 18389.05},
                      ItemVector{KlvField::kGenericFlag, Bytes({0x2F, 0x01, 0x31}), 49}));

// WestRidgeSystems/jmisb's ST 0601 tests: the full-range attitude (tags 90
// and 91, PlatformPitchAngleFullTest and PlatformRollAngleFullTest, the
// standard's examples) and the ellipsoidal height (tag 75,
// UasDatalinkAltitudeTest's SensorEllipsoidHeight).
INSTANTIATE_TEST_SUITE_P(
    Jmisb, KlvItemVectors,
    ::testing::Values(ItemVector{KlvField::kPlatformPitch, Bytes({90, 0x04, 0xFF, 0x62, 0xE2, 0xF2}), -0.43152510208614414},
                      ItemVector{KlvField::kPlatformRoll, Bytes({91, 0x04, 0x04, 0xD8, 0x04, 0xDF}), 3.4058139815022304},
                      ItemVector{KlvField::kPlatformPitch, Bytes({90, 0x04, 0x80, 0x00, 0x00, 0x01}), -90},
                      ItemVector{KlvField::kPlatformRoll, Bytes({91, 0x04, 0x7F, 0xFF, 0xFF, 0xFF}), 90},
                      ItemVector{KlvField::kSensorEllipsoidHeight, Bytes({75, 0x02, 0xC2, 0x21}), 14190.7195}));

TEST(KlvDecoding, JmisbsFullRangeAttitudeDecodesToItsValuesAndMarksOutOfRange) {
  // jmisb decodes FF 62 E2 F2 to -0.43152510208614414 deg and 04 D8 04 DF
  // to 3.4058139815022304 exactly; eocal's standard-order product agrees to
  // the last bits or within 1e-14 relative; 80 00 00 00 is out of range.
  const KlvScan scan = Scan(EncodeKlvPacket({{90, {0xFF, 0x62, 0xE2, 0xF2}}, {91, {0x04, 0xD8, 0x04, 0xDF}}}));
  EXPECT_NEAR(*scan.packets[0][KlvField::kPlatformPitch], -0.43152510208614414, 1e-14);
  EXPECT_NEAR(*scan.packets[0][KlvField::kPlatformRoll], 3.4058139815022304, 1e-13);
  EXPECT_FALSE(Scan(EncodeKlvPacket({{90, {0x80, 0, 0, 0}}})).packets[0][KlvField::kPlatformPitch]);
}

TEST(KlvDecoding, ShortAttitudeTagsMapTheirRangesAndMarkOutOfRange) {
  // klvdata: 06 02 FD 3D is -0.4315317239905987 deg of pitch, 07 02 08 B8 3.4058656575212893 of roll.
  KlvScan scan = Scan(EncodeKlvPacket({{6, {0xFD, 0x3D}}, {7, {0x08, 0xB8}}, {19, {0x80, 0, 0, 0}}}));
  ASSERT_EQ(scan.packets.size(), 1U);
  EXPECT_NEAR(*scan.packets[0][KlvField::kPlatformPitch], -0.4315317239905987, 1e-14);
  EXPECT_NEAR(*scan.packets[0][KlvField::kPlatformRoll], 3.4058656575212893, 1e-14);
  EXPECT_FALSE(scan.packets[0][KlvField::kSensorRelElevation]);  // 0x80000000: out of range
  // The full-range tags win over the short ones, in either order; -90 and +90 are the ends.
  scan = Scan(EncodeKlvPacket({{90, {0x80, 0, 0, 1}}, {6, {0xFD, 0x3D}}, {91, {0x7F, 0xFF, 0xFF, 0xFF}}}));
  EXPECT_DOUBLE_EQ(*scan.packets[0][KlvField::kPlatformPitch], -90);
  EXPECT_DOUBLE_EQ(*scan.packets[0][KlvField::kPlatformRoll], 90);
  EXPECT_TRUE(scan.packets[0].full_range_pitch);
}

TEST(KlvDecoding, BerLengthsAndTwoByteTagsAreRead) {
  // A 300-byte unknown item (long-form length 82 01 2C) with a two-byte
  // BER-OID tag (81 01 = 129), then the heading: skipped, then read.
  std::vector<KlvItem> items = {{129, std::vector<std::uint8_t>(300, 0xAB)}, {5, {0x71, 0xC2}}};
  const std::vector<std::uint8_t> packet = EncodeKlvPacket(items);
  EXPECT_EQ(packet[16], 0x82);  // the packet's own length is long-form too
  EXPECT_EQ(packet[19], 0x81);
  EXPECT_EQ(packet[20], 0x01);
  const KlvScan scan = Scan(packet);
  ASSERT_EQ(scan.packets.size(), 1U);
  EXPECT_TRUE(scan.packets[0].checksum_ok);
  EXPECT_DOUBLE_EQ(*scan.packets[0][KlvField::kPlatformHeading], 159.97436484321355);
}

TEST(KlvDecoding, BrokenPacketsAreListedAndTheScanGoesOn) {
  const std::vector<std::uint8_t> good = EncodeKlvPacket({{5, {0x71, 0xC2}}});
  std::vector<std::uint8_t> corrupt = good;
  corrupt[20] ^= 0x01;  // a value byte: the checksum no longer matches
  std::vector<std::uint8_t> stream = {0x00, 0x11, 0x22};  // garbage before the first key
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), corrupt.begin(), corrupt.end());
  const std::size_t truncated_at = stream.size();
  stream.insert(stream.end(), good.begin(), good.end() - 5);  // cut off: its length runs past the end
  const KlvScan scan = Scan(stream);
  ASSERT_EQ(scan.packets.size(), 2U);
  EXPECT_EQ(scan.packets[0].offset, 3U);
  EXPECT_TRUE(scan.packets[0].checksum_ok);
  EXPECT_FALSE(scan.packets[1].checksum_ok);
  EXPECT_EQ(scan.good(), 1U);
  ASSERT_EQ(scan.defects.size(), 2U);
  EXPECT_EQ(scan.defects[0].what, "checksum");
  EXPECT_EQ(scan.defects[1].offset, truncated_at);
  EXPECT_THAT(scan.defects[1].what, ::testing::HasSubstr("runs past the end"));
  EXPECT_GE(scan.bytes_between_packets, 3U);
}

TEST(KlvDecoding, TheChecksumIsTheStandardsRunningSum) {
  // ST 0601: bcc += byte << (8 * ((i + 1) % 2)) over key through the checksum's length.
  const std::vector<std::uint8_t> bytes = {0x06, 0x0E, 0x2B};
  EXPECT_EQ(KlvChecksum(bytes), static_cast<std::uint16_t>((0x06 << 8) + 0x0E + (0x2B << 8)));
}

}  // namespace
}  // namespace eocal::io

namespace eocal::io {
namespace {

TEST(KlvTime, MispTimeIsGpsTimePlus10Point999918Seconds) {
  // GPS week 2400 starts 2026-01-04 00:00:00 GPS; 1000.5 s into it.
  const double misp = MispTimeOf(1000.5, 2400);
  EXPECT_DOUBLE_EQ(misp, 2400 * 604800.0 + 1000.5 + 315964800 + 10.999918);
  EXPECT_NEAR(GpsSecondsOfWeek(misp, KlvTimeBase::kMisp), 1000.5, 1e-6);
}

TEST(KlvTime, UtcTakesTheLeapSecondsOfItsDate) {
  // IERS Bulletin C: GPS - UTC became 17 s on 2015-07-01 and 18 s on 2017-01-01 (POSIX 1483228800).
  EXPECT_EQ(GpsMinusUtcSeconds(1483228799), 17);
  EXPECT_EQ(GpsMinusUtcSeconds(1483228800), 18);
  EXPECT_EQ(GpsMinusUtcSeconds(315964800), 0);  // GPS's epoch
  // 2026-01-04 00:00:00 UTC is GPS week 2400 day 0 at 18 s.
  const double utc = 1767484800;
  EXPECT_NEAR(GpsSecondsOfWeek(utc, KlvTimeBase::kUtc), 18, 1e-6);
  EXPECT_NEAR(GpsSecondsOfWeek(utc, KlvTimeBase::kUtc, 19), 19, 1e-6);  // --leap-seconds
}

}  // namespace
}  // namespace eocal::io

#include "eocal/io/klv_writer.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

// A transport stream whose KLV stream is flagged either way (ST 1402:
// synchronous metadata, stream type 0x15, in metadata access-unit cells;
// asynchronous, private data with a KLVA registration: what simulate
// writes) demultiplexes to the packets muxed, in order.
class KlvTransportStreams : public ::testing::TestWithParam<KlvStreamFlag> {};

TEST_P(KlvTransportStreams, GiveBackEveryPacketMuxedInOrder) {
  testing::TempDir dir;
  std::vector<TimedKlvPacket> packets;
  for (int k = 0; k < 50; ++k) {
    packets.push_back({k / 30.0, EncodeKlvPacket({EncodeKlvField(KlvField::kTime, 1.7e9 + k / 30.0),
                                                  EncodeKlvField(KlvField::kSensorRelAzimuth, k * 7.0)})});
  }
  WriteKlvTransportStream(dir / "s.ts", packets, GetParam());
  const KlvScan scan = ReadKlvFile(dir / "s.ts", KlvFormat::kDetect);
  ASSERT_EQ(scan.packets.size(), packets.size());
  EXPECT_EQ(scan.good(), packets.size());
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(*scan.packets[static_cast<std::size_t>(k)][KlvField::kSensorRelAzimuth], k * 7.0,
                KlvStep(KlvField::kSensorRelAzimuth));
  }
}

INSTANTIATE_TEST_SUITE_P(BothFlags, KlvTransportStreams,
                         ::testing::Values(KlvStreamFlag::kSynchronous, KlvStreamFlag::kAsynchronous));

}  // namespace
}  // namespace eocal::io
