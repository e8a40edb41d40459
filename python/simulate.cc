// eocal.simulate (docs/python.md): the program's simulate, its files written
// where the caller says, what it prints returned as text.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "columns.h"
#include "eocal/geo/input_error.h"
#include "eocal/geo/sensor_model.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/truth_file.h"
#include "simulate_command.h"

namespace py = pybind11;

namespace eocal::python {
namespace {

// std::cout into a string while it lives (the program's summary lines).
class CapturedOutput {
 public:
  CapturedOutput() : previous_(std::cout.rdbuf(text_.rdbuf())) {}
  ~CapturedOutput() { std::cout.rdbuf(previous_); }
  CapturedOutput(const CapturedOutput&) = delete;
  CapturedOutput& operator=(const CapturedOutput&) = delete;
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::streambuf* previous_;
};

// A scenario given as a dict, as YAML: dicts as maps, lists as sequences,
// numbers written exactly (the shortest text that reads back the same).
YAML::Node ToYaml(const py::handle& value) {
  if (py::isinstance<py::dict>(value)) {
    YAML::Node node(YAML::NodeType::Map);
    for (const auto& kv : value.cast<py::dict>()) node[py::str(kv.first).cast<std::string>()] = ToYaml(kv.second);
    return node;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node node(YAML::NodeType::Sequence);
    for (const auto& item : value) node.push_back(ToYaml(item));
    return node;
  }
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) return YAML::Node(io::FormatDouble(value.cast<double>()));
  return YAML::Node(py::str(value).cast<std::string>());
}

std::string Simulate(const py::object& scenario, const std::string& output, const std::vector<std::string>& args) {
  apps::SimulateOptions options;
  CLI::App parser("simulate");
  apps::AddSimulateOptions(&parser, options);
  std::string scenario_path;
  if (py::isinstance<py::dict>(scenario)) {
    // Written beside the flight's files: the scenario that made them.
    YAML::Emitter out;
    out << ToYaml(scenario);
    std::filesystem::create_directories(output);
    scenario_path = (std::filesystem::path(output) / "scenario.yaml").string();
    io::WriteFileAtomically(scenario_path, std::string(out.c_str()) + "\n");
  } else {
    scenario_path = py::str(scenario).cast<std::string>();
  }
  std::vector<std::string> parsed = {scenario_path, "-o", output};
  parsed.insert(parsed.end(), args.begin(), args.end());
  std::reverse(parsed.begin(), parsed.end());  // CLI11 parses a vector from its back
  try {
    parser.parse(parsed);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string("simulate: ") + e.what());
  }
  const py::gil_scoped_release release;
  const CapturedOutput captured;
  apps::RunSimulate(options);
  return captured.text();
}

py::dict ReadTruth(const std::string& path) {
  const geo::SensorVector values = io::ReadTruthFile(path);
  py::dict out;
  for (const geo::TermInfo& t : geo::kTerms) out[py::str(std::string(t.key))] = geo::At(values, t.term) / t.internal_per_file_unit;
  return out;
}

}  // namespace

void BindSimulate(py::module_& m) {
  m.def("_simulate", &Simulate, py::arg("scenario"), py::arg("output"), py::arg("args"));
  m.def("read_truth", &ReadTruth, py::arg("path"),
        "A truth file (simulate's truth.yaml): every term's true value, keyed as in a calibration file, in its\n"
        "file unit (deg, m, ppm, s).");
}

}  // namespace eocal::python
