// eocal klv FILE -o packets.csv [--klv-format klv|ts|detect]

#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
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
  io::RefuseOutputOverInput(options.output_path, {options.input_path});
  const io::KlvScan scan = io::ReadKlvFile(options.input_path, *format);
  if (scan.packets.empty()) {
    throw InputError(options.input_path + ": no UAS Local Set packet (MISB ST 0601 key 06 0E 2B 34 02 0B 01 01 0E 01 "
                     "03 01 01 00 00 00) in it" +
                     (scan.defects.empty() ? std::string() : ", " + std::to_string(scan.defects.size()) + " broken"));
  }
  io::WriteKlvPackets(scan, options.output_path);
  std::cout << "decoded " << scan.packets.size() << " UAS Local Set packets (" << scan.good()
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
