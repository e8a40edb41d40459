#include "eocal/io/klv.h"
#include "fuzz_reader.h"

// The input as an MPEG-2 transport stream: demultiplexed by libavformat,
// its data streams' payloads scanned as KLV; a stream it cannot read is an
// InputError.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eocal::fuzz::FuzzReader(data, size, [&](const std::string& path) {
    (void)eocal::io::ReadKlvFile(path, eocal::io::KlvFormat::kTransportStream);
  });
}
