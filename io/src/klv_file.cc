// Reading a KLV file: raw, or the KLV data stream of an MPEG-2 transport
// stream (or program stream) demultiplexed by FFmpeg's libavformat.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <memory>

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/error.h>
}

#include "eocal/geo/input_error.h"
#include "eocal/io/klv.h"

namespace eocal::io {
namespace {

// The file mapped read-only (no copy: the scan reads the page cache).
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    fd_ = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw InputError(path + ": cannot open it for reading: " + std::strerror(errno));
    struct stat st {};
    if (fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      close(fd_);
      throw InputError(path + ": not a regular file");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p == MAP_FAILED) {
        close(fd_);
        throw InputError(path + ": cannot map it for reading: " + std::strerror(errno));
      }
      data_ = static_cast<const std::uint8_t*>(p);
      madvise(p, size_, MADV_SEQUENTIAL);
    }
  }
  ~MappedFile() {
    if (data_ != nullptr) munmap(const_cast<std::uint8_t*>(data_), size_);
    close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  int fd_ = -1;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

constexpr std::size_t kTsPacket = 188;

// A transport stream: sync bytes 0x47 every 188 bytes (three of them); a
// program stream: its pack header's start code.
bool LooksMultiplexed(std::span<const std::uint8_t> head) {
  if (head.size() >= 3 * kTsPacket && head[0] == 0x47 && head[kTsPacket] == 0x47 && head[2 * kTsPacket] == 0x47) return true;
  return head.size() >= 4 && head[0] == 0 && head[1] == 0 && head[2] == 1 && head[3] == 0xBA;
}

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct InputCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};

// Every data stream's packets (the KLV ones flagged SMPTE KLV, by a KLVA
// registration descriptor or the metadata stream type, and any data stream
// flagged otherwise: their payload is scanned for the UAS key either way).
KlvScan ReadMultiplexed(const std::string& path, std::function<void(const KlvPacket&)> on_packet) {
  av_log_set_level(AV_LOG_ERROR);
  AVFormatContext* raw = nullptr;
  if (const int e = avformat_open_input(&raw, path.c_str(), nullptr, nullptr); e < 0) {
    throw InputError(path + ": libavformat cannot read it as a transport stream: " + AvError(e));
  }
  const std::unique_ptr<AVFormatContext, InputCloser> input(raw);
  if (const int e = avformat_find_stream_info(input.get(), nullptr); e < 0) {
    throw InputError(path + ": libavformat cannot read its streams: " + AvError(e));
  }
  std::vector<bool> is_data(input->nb_streams, false);
  bool any = false;
  for (unsigned k = 0; k < input->nb_streams; ++k) {
    const AVCodecParameters* c = input->streams[k]->codecpar;
    is_data[k] = c->codec_type == AVMEDIA_TYPE_DATA || c->codec_id == AV_CODEC_ID_SMPTE_KLV;
    any = any || is_data[k];
  }
  if (!any) throw InputError(path + ": the stream has no KLV data stream (no data or SMPTE KLV stream)");
  KlvScan scan;
  scan.on_packet = std::move(on_packet);
  const std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
  for (int e; (e = av_read_frame(input.get(), packet.get())) >= 0; av_packet_unref(packet.get())) {
    if (packet->stream_index < 0 || !is_data[static_cast<std::size_t>(packet->stream_index)]) continue;
    const std::uint64_t at = packet->pos >= 0 ? static_cast<std::uint64_t>(packet->pos) : 0;
    ScanKlv({packet->data, static_cast<std::size_t>(packet->size)}, scan, 0, at);
  }
  return scan;
}

}  // namespace

KlvScan ReadKlvFile(const std::string& path, KlvFormat format, std::function<void(const KlvPacket&)> on_packet) {
  if (format == KlvFormat::kTransportStream) return ReadMultiplexed(path, std::move(on_packet));
  bool multiplexed = false;
  {
    const MappedFile file(path);
    const std::span<const std::uint8_t> bytes = file.bytes();
    const bool starts_with_key = bytes.size() >= kUasLocalSetKey.size() &&
                                 std::equal(kUasLocalSetKey.begin(), kUasLocalSetKey.end(), bytes.begin());
    multiplexed = format == KlvFormat::kDetect && !starts_with_key && LooksMultiplexed(bytes);
    if (!multiplexed) {
      KlvScan scan;
      scan.on_packet = std::move(on_packet);
      ScanKlv(bytes, scan);
      return scan;
    }
  }
  return ReadMultiplexed(path, std::move(on_packet));
}

}  // namespace eocal::io
