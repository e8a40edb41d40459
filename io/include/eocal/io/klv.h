// MISB ST 0601 (the UAS Datalink Local Set) in SMPTE ST 336 KLV: the
// metadata an airborne EO system records beside its video (docs/formats.md,
// "KLV"). Decoding by the standard's own rules, written here: a 16-byte
// universal key, a BER length, tag-length-value items whose tags are
// BER-OID, each mapped from its integer to its unit by the standard's
// linear mapping, the standard's out-of-range markers, and the packet's
// 16-bit checksum (tag 1).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace eocal::io {

/// The UAS Datalink Local Set's universal key (ST 0601).
inline constexpr std::array<std::uint8_t, 16> kUasLocalSetKey = {0x06, 0x0E, 0x2B, 0x34, 0x02, 0x0B, 0x01, 0x01,
                                                                 0x0E, 0x01, 0x03, 0x01, 0x01, 0x00, 0x00, 0x00};

/// The fields eocal decodes, in `eocal klv`'s column order after offset
/// and checksum_ok.
enum class KlvField : int {
  kTime,                    ///< tag 2: microseconds since 1970, as seconds
  kPlatformHeading,         ///< 5
  kPlatformPitch,           ///< 6, or 90 (full range) where present
  kPlatformRoll,            ///< 7, or 91
  kSensorLat,               ///< 13
  kSensorLon,               ///< 14
  kSensorTrueAlt,           ///< 15 (above mean sea level)
  kSensorHfov,              ///< 16
  kSensorVfov,              ///< 17
  kSensorRelAzimuth,        ///< 18
  kSensorRelElevation,      ///< 19
  kSensorRelRoll,           ///< 20
  kSlantRange,              ///< 21
  kFrameCenterLat,          ///< 23
  kFrameCenterLon,          ///< 24
  kFrameCenterElevation,    ///< 25
  kTargetLat,               ///< 40
  kTargetLon,               ///< 41
  kTargetElevation,         ///< 42
  kGenericFlag,             ///< 47 (bit 0: laser range on)
  kLsVersion,               ///< 65
  kSensorEllipsoidHeight,   ///< 75
  kCount
};
inline constexpr int kNumKlvFields = static_cast<int>(KlvField::kCount);

/// A field's column name in `eocal klv`'s output and its quantisation step
/// (the value of one count of its integer, in its unit; 0 for time, the
/// flag and the version).
struct KlvFieldInfo {
  KlvField field;
  const char* column;
  double step;
};
/// Indexed by KlvField; `step` is the short tags' for pitch and roll.
const KlvFieldInfo& InfoOf(KlvField f);
/// The quantisation step of field `f` as read (`full_range`: pitch or roll
/// from tag 90 or 91).
double KlvStep(KlvField f, bool full_range = false);

/// One packet as framed: where its key starts in the file (or its TS
/// packet), whether its checksum matched, and each field, empty where the
/// packet has no such item or the item is the out-of-range marker.
struct KlvPacket {
  std::uint64_t offset = 0;
  bool checksum_ok = false;
  std::array<std::optional<double>, kNumKlvFields> fields;
  /// Pitch and roll came from the full-range tags 90 and 91.
  bool full_range_pitch = false, full_range_roll = false;
  const std::optional<double>& operator[](KlvField f) const { return fields[static_cast<int>(f)]; }
  std::optional<double>& operator[](KlvField f) { return fields[static_cast<int>(f)]; }
  /// Tag 47's bit 0: the slant range is the laser's.
  bool LaserRangeOn() const;
};

/// What is wrong with a packet that cannot be used.
struct KlvDefect {
  std::uint64_t offset = 0;
  std::string what;  ///< "checksum", "truncated", "length past the end", "no checksum", ...
};

/// Everything a byte stream holds: the packets it can frame, in order
/// (good checksum or not), and the defects (a packet with a wrong checksum
/// is both a packet, checksum_ok false, and a defect; one that cannot be
/// framed only a defect). Bytes between packets that are not a key are
/// counted.
struct KlvScan {
  std::vector<KlvPacket> packets;  ///< unless on_packet is set
  std::vector<KlvDefect> defects;
  std::uint64_t bytes_between_packets = 0;
  std::size_t framed = 0;      ///< packets framed (good checksum or not)
  std::size_t good_count = 0;  ///< of them with a good checksum
  /// When set, each framed packet is handed to it in order instead of
  /// being kept in `packets` (a file of any size in fixed memory).
  std::function<void(const KlvPacket&)> on_packet;
  std::size_t good() const { return good_count; }
};

/// Decodes every UAS Local Set packet in `bytes`; offsets are `base_offset`
/// plus the position in `bytes` unless `fixed_offset` (a TS packet's
/// position, for every packet of its payload). Never throws for the
/// content: a broken packet is a defect and the scan resumes at the next
/// key.
void ScanKlv(std::span<const std::uint8_t> bytes, KlvScan& scan, std::uint64_t base_offset = 0,
             std::optional<std::uint64_t> fixed_offset = std::nullopt);

/// The packet's 16-bit checksum (ST 0601: a running sum over every byte
/// from the key through the checksum item's length, even bytes into the
/// high half): over `packet` without its last two bytes.
std::uint16_t KlvChecksum(std::span<const std::uint8_t> packet_without_value);

/// The source formats `eocal klv` reads.
enum class KlvFormat { kRaw, kTransportStream, kDetect };
std::optional<KlvFormat> KlvFormatFromName(std::string_view name);  // "klv", "ts", "detect"

/// Reads `path` (raw KLV, mapped into memory; or an MPEG-2 transport
/// stream whose KLV data stream libavformat demultiplexes). With
/// `on_packet`, each packet goes to it (KlvScan::on_packet). Throws
/// InputError naming the file when it cannot be read, or a transport stream
/// has no KLV data stream.
KlvScan ReadKlvFile(const std::string& path, KlvFormat format = KlvFormat::kDetect,
                    std::function<void(const KlvPacket&)> on_packet = {});

/// `eocal klv`: every packet of `input` as a CSV row (docs/formats.md),
/// streamed into `output` (atomically; nothing is written when the input
/// has no packet at all, which is an InputError). Returns the scan's
/// counts and defects (its `packets` empty).
KlvScan WriteKlvPackets(const std::string& input, KlvFormat format, const std::string& output);

// --- Encoding (simulate --klv, and the tests' packets) ---

/// The integer a field's value encodes to (rounded to the nearest count,
/// clamped to its range): what a producer writes.
struct KlvItem {
  int tag;
  std::vector<std::uint8_t> value;
};
/// The item of field `f` at `value` (in its unit); for kPlatformPitch and
/// kPlatformRoll the full-range tags 90 and 91.
KlvItem EncodeKlvField(KlvField f, double value);
/// A complete UAS Local Set packet of `items` (tag 2 first if present is the
/// caller's order), with its checksum.
std::vector<std::uint8_t> EncodeKlvPacket(const std::vector<KlvItem>& items);

}  // namespace eocal::io
