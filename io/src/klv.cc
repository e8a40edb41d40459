#include "eocal/io/klv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

// How a tag's integer maps to its unit (ST 0601's "mapping"): an unsigned
// integer of n bytes to [min, max] by min + (max - min) / (2^8n - 1) raw;
// a signed one to +/- range / 2 by range / (2^8n - 2) raw, its most
// negative value (0x80..00) the out-of-range marker; or the integer itself.
// Computed in the standard's order (its conversion formulas: LS_dec =
// (LS_range / int_range) LS_int), which other decoders may not follow to
// the last bits (klvdata's linear map differs by ~30 units in the last
// place).
enum class Kind { kUnsigned, kSigned, kMicroseconds, kInteger };
struct Mapping {
  int tag;
  KlvField field;
  Kind kind;
  int bytes;
  double min, max;
};

constexpr Mapping kMappings[] = {
    {2, KlvField::kTime, Kind::kMicroseconds, 8, 0, 0},
    {5, KlvField::kPlatformHeading, Kind::kUnsigned, 2, 0, 360},
    {6, KlvField::kPlatformPitch, Kind::kSigned, 2, -20, 20},
    {7, KlvField::kPlatformRoll, Kind::kSigned, 2, -50, 50},
    {13, KlvField::kSensorLat, Kind::kSigned, 4, -90, 90},
    {14, KlvField::kSensorLon, Kind::kSigned, 4, -180, 180},
    {15, KlvField::kSensorTrueAlt, Kind::kUnsigned, 2, -900, 19000},
    {16, KlvField::kSensorHfov, Kind::kUnsigned, 2, 0, 180},
    {17, KlvField::kSensorVfov, Kind::kUnsigned, 2, 0, 180},
    {18, KlvField::kSensorRelAzimuth, Kind::kUnsigned, 4, 0, 360},
    {19, KlvField::kSensorRelElevation, Kind::kSigned, 4, -180, 180},
    {20, KlvField::kSensorRelRoll, Kind::kUnsigned, 4, 0, 360},
    {21, KlvField::kSlantRange, Kind::kUnsigned, 4, 0, 5e6},
    {23, KlvField::kFrameCenterLat, Kind::kSigned, 4, -90, 90},
    {24, KlvField::kFrameCenterLon, Kind::kSigned, 4, -180, 180},
    {25, KlvField::kFrameCenterElevation, Kind::kUnsigned, 2, -900, 19000},
    {40, KlvField::kTargetLat, Kind::kSigned, 4, -90, 90},
    {41, KlvField::kTargetLon, Kind::kSigned, 4, -180, 180},
    {42, KlvField::kTargetElevation, Kind::kUnsigned, 2, -900, 19000},
    {47, KlvField::kGenericFlag, Kind::kInteger, 1, 0, 255},
    {65, KlvField::kLsVersion, Kind::kInteger, 1, 0, 255},
    {75, KlvField::kSensorEllipsoidHeight, Kind::kUnsigned, 2, -900, 19000},
    // The full-range attitude (ST 0601.5 on): preferred to 6 and 7.
    {90, KlvField::kPlatformPitch, Kind::kSigned, 4, -90, 90},
    {91, KlvField::kPlatformRoll, Kind::kSigned, 4, -90, 90},
};
constexpr int kFullPitchTag = 90, kFullRollTag = 91;

// Tags up to 127 take one byte; the table's largest is 91.
const Mapping* MappingOf(std::uint64_t tag) {
  static const auto table = [] {
    std::array<const Mapping*, 128> t{};
    for (const Mapping& m : kMappings) t[static_cast<std::size_t>(m.tag)] = &m;
    return t;
  }();
  return tag < table.size() ? table[tag] : nullptr;
}

double Counts(int bytes, Kind kind) {
  const double full = std::ldexp(1.0, 8 * bytes);
  return kind == Kind::kSigned ? full - 2 : full - 1;
}

constexpr KlvFieldInfo MakeInfo(KlvField f, const char* column) { return {f, column, 0}; }

std::array<KlvFieldInfo, kNumKlvFields> BuildInfo() {
  std::array<KlvFieldInfo, kNumKlvFields> info = {
      MakeInfo(KlvField::kTime, "time_s"),
      MakeInfo(KlvField::kPlatformHeading, "platform_heading_deg"),
      MakeInfo(KlvField::kPlatformPitch, "platform_pitch_deg"),
      MakeInfo(KlvField::kPlatformRoll, "platform_roll_deg"),
      MakeInfo(KlvField::kSensorLat, "sensor_lat_deg"),
      MakeInfo(KlvField::kSensorLon, "sensor_lon_deg"),
      MakeInfo(KlvField::kSensorTrueAlt, "sensor_true_alt_m"),
      MakeInfo(KlvField::kSensorHfov, "sensor_hfov_deg"),
      MakeInfo(KlvField::kSensorVfov, "sensor_vfov_deg"),
      MakeInfo(KlvField::kSensorRelAzimuth, "sensor_rel_azimuth_deg"),
      MakeInfo(KlvField::kSensorRelElevation, "sensor_rel_elevation_deg"),
      MakeInfo(KlvField::kSensorRelRoll, "sensor_rel_roll_deg"),
      MakeInfo(KlvField::kSlantRange, "slant_range_m"),
      MakeInfo(KlvField::kFrameCenterLat, "frame_center_lat_deg"),
      MakeInfo(KlvField::kFrameCenterLon, "frame_center_lon_deg"),
      MakeInfo(KlvField::kFrameCenterElevation, "frame_center_elevation_m"),
      MakeInfo(KlvField::kTargetLat, "target_lat_deg"),
      MakeInfo(KlvField::kTargetLon, "target_lon_deg"),
      MakeInfo(KlvField::kTargetElevation, "target_elevation_m"),
      MakeInfo(KlvField::kGenericFlag, "generic_flag"),
      MakeInfo(KlvField::kLsVersion, "ls_version"),
      MakeInfo(KlvField::kSensorEllipsoidHeight, "sensor_ellipsoid_height_m"),
  };
  // The step of the short tags (6 and 7 for pitch and roll: the full-range
  // 90 and 91 are finer, KlvStep).
  for (const Mapping& m : kMappings) {
    KlvFieldInfo& i = info[static_cast<std::size_t>(m.field)];
    if ((m.kind == Kind::kUnsigned || m.kind == Kind::kSigned) && m.tag < kFullPitchTag) {
      i.step = (m.max - m.min) / Counts(m.bytes, m.kind);
    }
  }
  return info;
}

// BER length at bytes[*p]; false when it is not one eocal can use (the
// indefinite form, or more than 8 bytes).
bool ReadBerLength(std::span<const std::uint8_t> bytes, std::size_t& p, std::uint64_t& length) {
  if (p >= bytes.size()) return false;
  const std::uint8_t first = bytes[p++];
  if (first < 0x80) {
    length = first;
    return true;
  }
  const int n = first & 0x7F;
  if (n == 0 || n > 8 || p + static_cast<std::size_t>(n) > bytes.size()) return false;
  length = 0;
  for (int k = 0; k < n; ++k) length = (length << 8) | bytes[p++];
  return true;
}

// A BER-OID tag: 7 bits per byte, the high bit set on every byte but the last.
bool ReadBerOid(std::span<const std::uint8_t> bytes, std::size_t& p, std::uint64_t& tag) {
  tag = 0;
  for (int k = 0; k < 9; ++k) {
    if (p >= bytes.size()) return false;
    const std::uint8_t b = bytes[p++];
    tag = (tag << 7) | (b & 0x7F);
    if (!(b & 0x80)) return true;
  }
  return false;
}

std::optional<double> Decode(const Mapping& m, std::span<const std::uint8_t> value) {
  std::uint64_t raw = 0;
  for (const std::uint8_t b : value) raw = (raw << 8) | b;
  switch (m.kind) {
    case Kind::kMicroseconds:
      return static_cast<double>(raw) * 1e-6;
    case Kind::kInteger:
      return static_cast<double>(raw);
    case Kind::kUnsigned:
      return m.min + (m.max - m.min) / Counts(m.bytes, m.kind) * static_cast<double>(raw);
    case Kind::kSigned: {
      const int bits = 8 * m.bytes;
      const std::uint64_t sign = std::uint64_t{1} << (bits - 1);
      if (raw == sign) return std::nullopt;  // the out-of-range marker
      const std::int64_t s = raw & sign ? static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(sign << 1)
                                        : static_cast<std::int64_t>(raw);
      return (m.max - m.min) / Counts(m.bytes, m.kind) * static_cast<double>(s);
    }
  }
  return std::nullopt;
}

// Decodes the items of one packet's value into `packet`; returns what is
// wrong with them, or "".
std::string DecodeItems(std::span<const std::uint8_t> value, KlvPacket& packet) {
  bool full_pitch = false, full_roll = false;
  std::size_t p = 0;
  while (p < value.size()) {
    std::uint64_t tag = 0, length = 0;
    if (!ReadBerOid(value, p, tag) || !ReadBerLength(value, p, length) || length > value.size() - p) {
      return "an item runs past the packet's end";
    }
    const std::span<const std::uint8_t> item = value.subspan(p, static_cast<std::size_t>(length));
    p += static_cast<std::size_t>(length);
    const Mapping* m = MappingOf(tag);
    if (m == nullptr) continue;  // a tag eocal does not read, or a nested set: skipped by its length
    if (static_cast<int>(item.size()) != m->bytes) {
      return "tag " + std::to_string(tag) + " has " + std::to_string(item.size()) + " bytes, not " +
             std::to_string(m->bytes);
    }
    // The full-range attitude wins over the short tag, whichever comes first.
    if ((m->tag == 6 && full_pitch) || (m->tag == 7 && full_roll)) continue;
    packet[m->field] = Decode(*m, item);
    full_pitch = full_pitch || m->tag == kFullPitchTag;
    full_roll = full_roll || m->tag == kFullRollTag;
    packet.full_range_pitch = full_pitch;
    packet.full_range_roll = full_roll;
  }
  return "";
}

void AppendBerLength(std::uint64_t length, std::vector<std::uint8_t>& out) {
  if (length < 0x80) {
    out.push_back(static_cast<std::uint8_t>(length));
    return;
  }
  int n = 0;
  for (std::uint64_t l = length; l > 0; l >>= 8) ++n;
  out.push_back(static_cast<std::uint8_t>(0x80 | n));
  for (int k = n - 1; k >= 0; --k) out.push_back(static_cast<std::uint8_t>(length >> (8 * k)));
}

void AppendBerOid(std::uint64_t tag, std::vector<std::uint8_t>& out) {
  std::uint8_t groups[10];
  int n = 0;
  do {
    groups[n++] = static_cast<std::uint8_t>(tag & 0x7F);
    tag >>= 7;
  } while (tag > 0);
  for (int k = n - 1; k >= 0; --k) out.push_back(static_cast<std::uint8_t>(groups[k] | (k > 0 ? 0x80 : 0)));
}

}  // namespace

const KlvFieldInfo& InfoOf(KlvField f) {
  static const std::array<KlvFieldInfo, kNumKlvFields> info = BuildInfo();
  return info[static_cast<std::size_t>(f)];
}

double KlvStep(KlvField f, bool full_range) {
  if (full_range && (f == KlvField::kPlatformPitch || f == KlvField::kPlatformRoll)) return 180 / Counts(4, Kind::kSigned);
  return InfoOf(f).step;
}

bool KlvPacket::LaserRangeOn() const {
  const std::optional<double>& flag = (*this)[KlvField::kGenericFlag];
  return flag && (static_cast<unsigned>(*flag) & 1U);
}


std::uint16_t KlvChecksum(std::span<const std::uint8_t> packet_without_value) {
  std::uint16_t sum = 0;
  for (std::size_t i = 0; i < packet_without_value.size(); ++i) {
    sum = static_cast<std::uint16_t>(sum + (packet_without_value[i] << (8 * ((i + 1) % 2))));
  }
  return sum;
}

void ScanKlv(std::span<const std::uint8_t> bytes, KlvScan& scan, std::uint64_t base_offset,
             std::optional<std::uint64_t> fixed_offset) {
  const std::uint8_t* key = kUasLocalSetKey.data();
  std::size_t p = 0;
  while (p < bytes.size()) {
    // The next key from p (its first byte by memchr, then the rest).
    const std::uint8_t* at = bytes.data() + p;
    const std::uint8_t* end = bytes.data() + bytes.size();
    const std::uint8_t* found = nullptr;
    while (at < end) {
      at = static_cast<const std::uint8_t*>(std::memchr(at, key[0], static_cast<std::size_t>(end - at)));
      if (at == nullptr) break;
      if (static_cast<std::size_t>(end - at) < kUasLocalSetKey.size()) {
        if (std::memcmp(at, key, static_cast<std::size_t>(end - at)) == 0) found = at;  // a key cut off at the end
        break;
      }
      if (std::memcmp(at, key, kUasLocalSetKey.size()) == 0) {
        found = at;
        break;
      }
      ++at;
    }
    if (found == nullptr) {
      scan.bytes_between_packets += bytes.size() - p;
      return;
    }
    const std::size_t start = static_cast<std::size_t>(found - bytes.data());
    scan.bytes_between_packets += start - p;
    const std::uint64_t offset = fixed_offset ? *fixed_offset : base_offset + start;
    std::size_t q = start + kUasLocalSetKey.size();
    std::uint64_t length = 0;
    if (q > bytes.size() || !ReadBerLength(bytes, q, length)) {
      scan.defects.push_back({offset, q > bytes.size() ? "truncated: the file ends inside its key" : "truncated or a length eocal cannot read"});
      p = start + 1;
      continue;
    }
    if (length > bytes.size() - q) {
      scan.defects.push_back({offset, "its length (" + std::to_string(length) + " bytes) runs past the end"});
      p = start + 1;
      continue;
    }
    const std::span<const std::uint8_t> value = bytes.subspan(q, static_cast<std::size_t>(length));
    const std::span<const std::uint8_t> packet = bytes.subspan(start, q - start + value.size());
    KlvPacket decoded;
    decoded.offset = offset;
    const std::string broken = DecodeItems(value, decoded);
    const bool has_checksum = value.size() >= 4 && value[value.size() - 4] == 0x01 && value[value.size() - 3] == 0x02;
    if (has_checksum) {
      const std::uint16_t stored = static_cast<std::uint16_t>(value[value.size() - 2] << 8 | value[value.size() - 1]);
      decoded.checksum_ok = KlvChecksum(packet.first(packet.size() - 2)) == stored && broken.empty();
    }
    if (!has_checksum) {
      scan.defects.push_back({offset, "no checksum (tag 1) at its end"});
    } else if (!broken.empty()) {
      scan.defects.push_back({offset, broken});
    } else if (!decoded.checksum_ok) {
      scan.defects.push_back({offset, "checksum"});
    }
    ++scan.framed;
    if (decoded.checksum_ok) ++scan.good_count;
    if (scan.on_packet) {
      scan.on_packet(decoded);
    } else {
      scan.packets.push_back(decoded);
    }
    p = start + packet.size();
  }
}

std::optional<KlvFormat> KlvFormatFromName(std::string_view name) {
  if (name == "klv") return KlvFormat::kRaw;
  if (name == "ts") return KlvFormat::kTransportStream;
  if (name == "detect") return KlvFormat::kDetect;
  return std::nullopt;
}

KlvScan WriteKlvPackets(const std::string& input, KlvFormat format, const std::string& output) {
  RefuseOutputOverInput(output, {input});
  AtomicOutputFile out(output);
  std::string text = "offset,checksum_ok";
  for (int f = 0; f < kNumKlvFields; ++f) text.append(",").append(InfoOf(static_cast<KlvField>(f)).column);
  text.push_back('\n');
  KlvScan scan = ReadKlvFile(input, format, [&](const KlvPacket& packet) {
    char number[24];
    const auto [end, error] = std::to_chars(number, number + sizeof number, packet.offset);
    text.append(number, end);
    text.append(packet.checksum_ok ? ",1" : ",0");
    for (const std::optional<double>& v : packet.fields) {
      text.push_back(',');
      if (v) AppendDouble(*v, text);
    }
    text.push_back('\n');
    if (text.size() > (1 << 16)) {
      out.Write(text);
      text.clear();
    }
  });
  if (scan.framed == 0) {
    throw InputError(input + ": no UAS Local Set packet (MISB ST 0601 key 06 0E 2B 34 02 0B 01 01 0E 01 03 01 01 00 00 "
                     "00) in it" + (scan.defects.empty() ? std::string() : ", " + std::to_string(scan.defects.size()) + " broken"));
  }
  out.Write(text);
  out.Commit();
  return scan;
}

KlvItem EncodeKlvField(KlvField f, double value) {
  const Mapping* m = nullptr;
  for (const Mapping& candidate : kMappings) {
    if (candidate.field != f) continue;
    m = &candidate;  // the last: for pitch and roll, the full-range tag
  }
  KlvItem item{m->tag, {}};
  std::uint64_t raw = 0;
  switch (m->kind) {
    case Kind::kMicroseconds:
      raw = static_cast<std::uint64_t>(std::llround(value * 1e6));
      break;
    case Kind::kInteger:
      raw = static_cast<std::uint64_t>(std::clamp(std::llround(value), 0LL, 255LL));
      break;
    case Kind::kUnsigned: {
      const double counts = Counts(m->bytes, m->kind);
      raw = static_cast<std::uint64_t>(std::clamp(std::round((value - m->min) * counts / (m->max - m->min)), 0.0, counts));
      break;
    }
    case Kind::kSigned: {
      const double half = Counts(m->bytes, m->kind) / 2;
      const double s = std::clamp(std::round(value * 2 * half / (m->max - m->min)), -half, half);
      raw = static_cast<std::uint64_t>(static_cast<std::int64_t>(s));
      break;
    }
  }
  for (int k = m->bytes - 1; k >= 0; --k) item.value.push_back(static_cast<std::uint8_t>(raw >> (8 * k)));
  return item;
}

std::vector<std::uint8_t> EncodeKlvPacket(const std::vector<KlvItem>& items) {
  std::vector<std::uint8_t> value;
  for (const KlvItem& item : items) {
    AppendBerOid(static_cast<std::uint64_t>(item.tag), value);
    AppendBerLength(item.value.size(), value);
    value.insert(value.end(), item.value.begin(), item.value.end());
  }
  value.push_back(0x01);
  value.push_back(0x02);
  std::vector<std::uint8_t> packet(kUasLocalSetKey.begin(), kUasLocalSetKey.end());
  AppendBerLength(value.size() + 2, packet);
  packet.insert(packet.end(), value.begin(), value.end());
  const std::uint16_t sum = KlvChecksum(packet);
  packet.push_back(static_cast<std::uint8_t>(sum >> 8));
  packet.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  return packet;
}

}  // namespace eocal::io
