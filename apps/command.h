// A sub-command of the eocal program: its CLI11 parser and what it runs.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace eocal::apps {

struct Command {
  CLI::App* parser = nullptr;  ///< owned by the top-level CLI::App
  std::function<int()> run;    ///< returns the exit status; runs after parsing
};

/// `eocal calibrate`.
Command AddCalibrateCommand(CLI::App& app);
/// `eocal geolocate`.
Command AddGeolocateCommand(CLI::App& app);
/// `eocal validate`.
Command AddValidateCommand(CLI::App& app);
/// `eocal simulate`.
Command AddSimulateCommand(CLI::App& app);
/// `eocal montecarlo`.
Command AddMonteCarloCommand(CLI::App& app);
/// `eocal plan`.
Command AddPlanCommand(CLI::App& app);
/// `eocal report`.
Command AddReportCommand(CLI::App& app);
/// eocal compare: two calibrations, the drift between them (compare_command.cc).
Command AddCompareCommand(CLI::App& app);
/// eocal locate: stationary targets from all their sightings (locate_command.cc).
Command AddLocateCommand(CLI::App& app);
/// eocal sightings: a trajectory joined with events (sightings_command.cc).
Command AddSightingsCommand(CLI::App& app);
/// eocal klv: the MISB ST 0601 packets of a recording (klv_command.cc).
Command AddKlvCommand(CLI::App& app);

}  // namespace eocal::apps
