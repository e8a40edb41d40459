// eocal klv FILE -o packets.csv [--klv-format klv|ts|detect]

#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/klv.h"
#include "klv_defects.h"

namespace eocal::apps {
namespace {

struct KlvCommandOptions {
  std::string input_path;
  std::string output_path;
  std::string format = "detect";
};

int RunKlv(const KlvCommandOptions& options) {
  const std::optional<io::KlvFormat> format = io::KlvFormatFromName(options.format);
  if (!format) throw InputError("--klv-format '" + options.format + "': must be klv, ts or detect");
  const io::KlvScan scan = io::WriteKlvPackets(options.input_path, *format, options.output_path);
  std::cout << "decoded " << scan.framed << " UAS Local Set packets (" << scan.good()
            << " with a good checksum) -> " << options.output_path << "\n";
  ReportKlvDefects(options.input_path, scan, /*listed=*/true);
  return 0;
}

}  // namespace

Command AddKlvCommand(CLI::App& app) {
  auto options = std::make_shared<KlvCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "klv",
      "Decode the MISB ST 0601 (UAS Datalink Local Set) packets of a raw KLV file or of an MPEG-2\n"
      "transport stream's KLV data stream: one row per packet, in file order, good checksum or not\n"
      "(docs/formats.md, KLV).");
  sub->add_option("file", options->input_path, "raw KLV (.klv, .bin) or MPEG-2 TS / program stream (.ts, .mpg)")
      ->required();
  sub->add_option("-o,--output", options->output_path,
                  "packets CSV: offset, checksum_ok, time_s, then each decoded field in its unit (degrees, metres), "
                  "written atomically")
      ->required();
  sub->add_option("--klv-format", options->format,
                  "klv (raw packets), ts (demultiplexed with libavformat) or detect (default: a file that starts "
                  "with the key is raw; TS sync bytes or a program stream's pack header: demultiplexed)");
  return {sub, [options] { return RunKlv(*options); }};
}

}  // namespace eocal::apps
