// `eocal simulate`'s options and run, which the Python module's simulate
// calls (python/simulate.cc): the same parser, the same files.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace eocal::apps {

struct SimulateOptions {
  std::string scenario_path, output_dir;
  std::optional<std::uint64_t> seed;
  /// Also the raw logs: the POS trajectory and the gimbal and laser events.
  bool raw = false;
  std::string trajectory_format = "csv";
  double trajectory_rate_hz = 50;
  /// With raw: also the recording an EO system makes, as MISB ST 0601 KLV.
  bool klv = false;
};

/// Registers every option of `eocal simulate` on `sub`, bound to `options`.
void AddSimulateOptions(CLI::App* sub, SimulateOptions& options);

/// Flies the scenario and writes the flight's files into options.output_dir
/// (docs/command_line.md, simulate); prints what it wrote. Returns 0.
int RunSimulate(const SimulateOptions& options);

}  // namespace eocal::apps
