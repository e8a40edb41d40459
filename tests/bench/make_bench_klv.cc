// Writes N MISB ST 0601 packets as raw KLV and as an MPEG-2 TS, for timing
// `eocal klv` (tests/bench/klv_process.sh): an aircraft on a line at 30 Hz,
// each packet the tags eocal reads plus the platform and mission strings a
// producer sends (a mission id, a tail number, an image source), ~160 bytes.
//
//   make_bench_klv N OUT_PREFIX    -> OUT_PREFIX.klv, OUT_PREFIX.ts
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "eocal/io/klv.h"
#include "eocal/io/klv_writer.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_bench_klv N OUT_PREFIX\n");
    return 2;
  }
  const long n = std::atol(argv[1]);
  const std::string prefix = argv[2];
  using eocal::io::KlvField;
  using eocal::io::EncodeKlvField;
  std::vector<eocal::io::TimedKlvPacket> packets;
  packets.reserve(static_cast<std::size_t>(n));
  auto text = [](int tag, const std::string& s) { return eocal::io::KlvItem{tag, {s.begin(), s.end()}}; };
  for (long k = 0; k < n; ++k) {
    const double t = k / 30.0;
    std::vector<eocal::io::KlvItem> items = {
        EncodeKlvField(KlvField::kTime, 1.7675e9 + t),
        text(3, "MISSION 0601"),
        text(4, "TAIL-601"),
        EncodeKlvField(KlvField::kPlatformHeading, 90 + std::fmod(t, 3.0)),
        EncodeKlvField(KlvField::kPlatformPitch, 1.5),
        EncodeKlvField(KlvField::kPlatformRoll, std::fmod(t, 5.0) - 2.5),
        text(11, "EO Nose"),
        text(12, "Geodetic WGS84"),
        EncodeKlvField(KlvField::kSensorLat, 45.0 + 1e-6 * std::fmod(t, 100.0)),
        EncodeKlvField(KlvField::kSensorLon, 10.0 + 5e-6 * std::fmod(t, 1000.0)),
        EncodeKlvField(KlvField::kSensorTrueAlt, 3000),
        EncodeKlvField(KlvField::kSensorHfov, 2.5),
        EncodeKlvField(KlvField::kSensorVfov, 1.4),
        EncodeKlvField(KlvField::kSensorRelAzimuth, std::fmod(30 + t, 360.0)),
        EncodeKlvField(KlvField::kSensorRelElevation, -40),
        EncodeKlvField(KlvField::kSensorRelRoll, 0),
        EncodeKlvField(KlvField::kSlantRange, 4500 + std::fmod(t, 50.0)),
        EncodeKlvField(KlvField::kFrameCenterLat, 45.02),
        EncodeKlvField(KlvField::kFrameCenterLon, 10.03),
        EncodeKlvField(KlvField::kFrameCenterElevation, 250),
        EncodeKlvField(KlvField::kGenericFlag, 1),
        EncodeKlvField(KlvField::kLsVersion, 17),
        EncodeKlvField(KlvField::kSensorEllipsoidHeight, 3047),
    };
    packets.push_back({t, eocal::io::EncodeKlvPacket(items)});
  }
  eocal::io::WriteRawKlv(prefix + ".klv", packets);
  eocal::io::WriteKlvTransportStream(prefix + ".ts", packets);
  std::printf("%ld packets of %zu bytes -> %s.klv, %s.ts\n", n, packets.empty() ? 0 : packets[0].bytes.size(),
              prefix.c_str(), prefix.c_str());
  return 0;
}
