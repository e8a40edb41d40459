// eocal.run (docs/python.md): any of the program's sub-commands, run in
// this process exactly as the program runs it (the same parser and code),
// its summary returned as text; what locate, compare and plan are built on.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "columns.h"
#include "command.h"
#include "eocal/calib/pipeline/solve.h"
#include "eocal/geo/input_error.h"
#include "verdict_output.h"

namespace py = pybind11;

namespace eocal::python {
namespace {

std::string Run(const std::vector<std::string>& args) {
  CLI::App app("eocal", "eocal");
  app.require_subcommand(1);
  std::vector<apps::Command> commands = {
      apps::AddCalibrateCommand(app), apps::AddGeolocateCommand(app), apps::AddValidateCommand(app),
      apps::AddSimulateCommand(app),  apps::AddMonteCarloCommand(app), apps::AddPlanCommand(app),
      apps::AddReportCommand(app),    apps::AddLocateCommand(app),     apps::AddCompareCommand(app),
      apps::AddSightingsCommand(app), apps::AddKlvCommand(app)};
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a vector from its back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError((args.empty() ? std::string("eocal") : args.front()) + ": " + e.what());
  }
  // The command line advice reruns (as main records argv).
  std::vector<std::string> argv_text = {"eocal"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  apps::SetCommandLine(static_cast<int>(argv.size()), argv.data());
  for (const apps::Command& command : commands) {
    if (!command.parser->parsed()) continue;
    const py::gil_scoped_release release;
    std::ostringstream text;
    std::streambuf* previous = std::cout.rdbuf(text.rdbuf());
    int status = 0;
    try {
      status = command.run();
    } catch (const calib::CalibrationError& e) {
      std::cout.rdbuf(previous);
      throw CalibrationFailed(e.what());
    } catch (...) {
      std::cout.rdbuf(previous);
      throw;
    }
    std::cout.rdbuf(previous);
    if (status != 0) throw CalibrationFailed(args.front() + " could not be done (exit " + std::to_string(status) + "):\n" + text.str());
    return text.str();
  }
  throw InputError("eocal: a sub-command is required");
}

}  // namespace

void BindRun(py::module_& m) {
  m.def("run", &Run, py::arg("args"),
        "Runs one of the eocal program's sub-commands in this process, exactly as the program runs it:\n"
        "args are its arguments after `eocal` (['plan', 'scenario.yaml', '--json', 'p.json']). Returns what\n"
        "it prints. Bad usage or input raises eocal.InputError with the program's message; work that\n"
        "cannot be done (exit 1) raises eocal.CalibrationFailed with the reason.");
}

}  // namespace eocal::python
