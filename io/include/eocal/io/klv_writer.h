// Writing MISB ST 0601 packets (io/klv.h's EncodeKlvPacket) as a raw KLV
// file or as the KLV data stream of an MPEG-2 transport stream muxed by
// FFmpeg's libavformat: what `simulate --raw --klv` records.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace eocal::io {

struct TimedKlvPacket {
  double time_s = 0;  ///< the stream's presentation time (s from its start)
  std::vector<std::uint8_t> bytes;
};

/// The packets back to back, atomically.
void WriteRawKlv(const std::string& path, const std::vector<TimedKlvPacket>& packets);

/// How the transport stream flags its KLV stream (ST 1402): synchronous
/// metadata (stream type 0x15, metadata descriptors) or asynchronous
/// (private data 0x06 with a KLVA registration descriptor).
enum class KlvStreamFlag { kSynchronous, kAsynchronous };

/// An MPEG-2 transport stream with one KLV data stream holding `packets`,
/// each a PES at its time (90 kHz), written atomically through libavformat.
void WriteKlvTransportStream(const std::string& path, const std::vector<TimedKlvPacket>& packets,
                             KlvStreamFlag flag = KlvStreamFlag::kAsynchronous);

}  // namespace eocal::io
