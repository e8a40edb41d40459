// eocal: calibration of an airborne electro-optical platform's installation
// errors. main only dispatches to the sub-commands and maps errors to exit
// statuses: 0 success, 1 the work could not be done, 2 bad usage or input.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <vector>

#include "command.h"
#include "progress_line.h"
#include "verdict_output.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/ceres_logging.h"
#include "eocal/geo/input_error.h"
#include "eocal/version.h"

namespace {

constexpr int kExitWorkFailed = 1;
constexpr int kExitBadInput = 2;

}  // namespace

int main(int argc, char** argv) {
  eocal::calib::InitSolverLogging(argv[0]);
  eocal::apps::SetCommandLine(argc, argv);

  CLI::App app(
      "eocal calibrates the installation errors of an airborne electro-optical platform\n"
      "(POS yaw, pitch, roll; gimbal azimuth, pitch) from sightings of surveyed control\n"
      "points, and geo-locates targets with the calibration applied.",
      "eocal");
  app.footer(
      "Units, frames and the model: docs/geometry.md; every file format: docs/formats.md; every command:\n"
      "docs/command_line.md (in the source tree, and installed in share/doc/eocal). Exit status: 0 success,\n"
      "1 the work could not be done, 2 bad usage or bad input.");
  app.set_version_flag("--version", std::string(eocal::kVersion));
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet,
               "print no summary on standard output and no progress line (warnings and errors still go to "
               "standard error); before or after the sub-command");
  app.fallthrough();  // --quiet after the sub-command's name too
  app.require_subcommand(1);
  std::vector<eocal::apps::Command> commands;
  commands.push_back(eocal::apps::AddCalibrateCommand(app));
  commands.push_back(eocal::apps::AddGeolocateCommand(app));
  commands.push_back(eocal::apps::AddValidateCommand(app));
  commands.push_back(eocal::apps::AddSimulateCommand(app));
  commands.push_back(eocal::apps::AddMonteCarloCommand(app));
  commands.push_back(eocal::apps::AddPlanCommand(app));
  commands.push_back(eocal::apps::AddReportCommand(app));
  commands.push_back(eocal::apps::AddLocateCommand(app));
  commands.push_back(eocal::apps::AddCompareCommand(app));
  commands.push_back(eocal::apps::AddSightingsCommand(app));
  commands.push_back(eocal::apps::AddKlvCommand(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "eocal: error: " << e.what() << " (see eocal --help)\n";
    return kExitBadInput;
  }

  if (quiet) {
    eocal::apps::SetQuiet(true);
    std::fflush(stdout);
    if (std::freopen("/dev/null", "w", stdout) == nullptr) std::fclose(stdout);
  }
  try {
    for (const eocal::apps::Command& command : commands) {
      if (command.parser->parsed()) return command.run();
    }
  } catch (const eocal::InputError& e) {
    std::cerr << "eocal: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const eocal::calib::CalibrationError& e) {
    std::cerr << "eocal: cannot calibrate: " << e.what() << "\n";
    return kExitWorkFailed;
  } catch (const std::exception& e) {
    std::cerr << "eocal: failed: " << e.what() << "\n";
    return kExitWorkFailed;
  }
  return kExitBadInput;  // unreachable: require_subcommand(1)
}
