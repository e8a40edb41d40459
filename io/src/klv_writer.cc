#include "eocal/io/klv_writer.h"

#include <cmath>
#include <memory>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/mem.h>
}

#include "eocal/io/atomic_file.h"

namespace eocal::io {
namespace {

// libavformat writes through this callback into the atomic output file.
int WriteToAtomicFile(void* opaque, const std::uint8_t* buffer, int size) {
  auto* out = static_cast<AtomicOutputFile*>(opaque);
  try {
    out->Write(std::string_view(reinterpret_cast<const char*>(buffer), static_cast<std::size_t>(size)));
  } catch (...) {
    return AVERROR(EIO);
  }
  return size;
}
#if LIBAVFORMAT_VERSION_MAJOR < 61
using WriteCallback = int (*)(void*, std::uint8_t*, int);
int WriteCallbackShim(void* opaque, std::uint8_t* buffer, int size) { return WriteToAtomicFile(opaque, buffer, size); }
#endif

void Check(int status, const std::string& path, const char* what) {
  if (status >= 0) return;
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(status, text, sizeof text);
  throw std::runtime_error(path + ": libavformat could not " + what + ": " + text);
}

}  // namespace

void WriteRawKlv(const std::string& path, const std::vector<TimedKlvPacket>& packets) {
  AtomicOutputFile out(path);
  for (const TimedKlvPacket& p : packets) {
    out.Write(std::string_view(reinterpret_cast<const char*>(p.bytes.data()), p.bytes.size()));
  }
  out.Commit();
}

void WriteKlvTransportStream(const std::string& path, const std::vector<TimedKlvPacket>& packets,
                             KlvStreamFlag flag) {
  av_log_set_level(AV_LOG_ERROR);
  AtomicOutputFile out(path);
  AVFormatContext* raw = nullptr;
  Check(avformat_alloc_output_context2(&raw, nullptr, "mpegts", nullptr), path, "make an MPEG-2 TS muxer");
  const std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> muxer(raw, [](AVFormatContext* c) {
    if (c->pb != nullptr) {
      av_freep(&c->pb->buffer);
      avio_context_free(&c->pb);
    }
    avformat_free_context(c);
  });
  constexpr int kBufferSize = 1 << 16;
  auto* buffer = static_cast<std::uint8_t*>(av_malloc(kBufferSize));
#if LIBAVFORMAT_VERSION_MAJOR < 61
  muxer->pb = avio_alloc_context(buffer, kBufferSize, 1, &out, nullptr, &WriteCallbackShim, nullptr);
#else
  muxer->pb = avio_alloc_context(buffer, kBufferSize, 1, &out, nullptr, &WriteToAtomicFile, nullptr);
#endif
  if (muxer->pb == nullptr) throw std::runtime_error(path + ": libavformat could not allocate its output");
  AVStream* stream = avformat_new_stream(muxer.get(), nullptr);
  stream->codecpar->codec_type = AVMEDIA_TYPE_DATA;
  stream->codecpar->codec_id = AV_CODEC_ID_SMPTE_KLV;
  stream->codecpar->profile = flag == KlvStreamFlag::kSynchronous ? FF_PROFILE_KLVA_SYNC : FF_PROFILE_KLVA_ASYNC;
  stream->time_base = AVRational{1, 90000};
  Check(avformat_write_header(muxer.get(), nullptr), path, "write the stream's header");
  AVPacket* packet = av_packet_alloc();
  const std::unique_ptr<AVPacket, void (*)(AVPacket*)> owned(packet, [](AVPacket* p) { av_packet_free(&p); });
  // Synchronous metadata travels in metadata access-unit cells (ISO/IEC
  // 13818-1 2.12.4, ST 1402): a 5-byte cell header before each KLV packet,
  // which libavformat's muxer expects in the packet and its demuxer strips.
  const bool cells = flag == KlvStreamFlag::kSynchronous;
  std::uint8_t sequence = 0;
  for (const TimedKlvPacket& p : packets) {
    const std::size_t header = cells ? 5 : 0;
    Check(av_new_packet(packet, static_cast<int>(p.bytes.size() + header)), path, "allocate a packet");
    if (cells) {
      packet->data[0] = 0;           // metadata_service_id
      packet->data[1] = sequence++;  // sequence_number
      packet->data[2] = 0xDF;        // a whole cell (11), no decoder config (0), random access (1), reserved (1111)
      packet->data[3] = static_cast<std::uint8_t>(p.bytes.size() >> 8);  // AU_cell_data_length
      packet->data[4] = static_cast<std::uint8_t>(p.bytes.size() & 0xFF);
    }
    std::copy(p.bytes.begin(), p.bytes.end(), packet->data + header);
    packet->stream_index = stream->index;
    packet->pts = packet->dts = av_rescale_q(std::llround(p.time_s * 90000), AVRational{1, 90000}, stream->time_base);
    Check(av_write_frame(muxer.get(), packet), path, "write a KLV packet");
    av_packet_unref(packet);
  }
  Check(av_write_trailer(muxer.get()), path, "finish the stream");
  avio_flush(muxer->pb);
  out.Commit();
}

}  // namespace eocal::io
