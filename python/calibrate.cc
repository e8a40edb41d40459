// eocal.calibrate (docs/python.md): the program's calibrate, step for step
// (apps/calibration_run.h), from files or from numpy arrays, returning the
// result instead of printing it; its to_yaml writes the program's file.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "calibration_run.h"
#include "columns.h"
#include "eocal/calib/problem.h"
#include "eocal/geo/input_error.h"
#include "eocal/geo/measured_quantity.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"

namespace py = pybind11;

namespace eocal::python {
namespace {

// The name a calibration from arrays gives its measurements (in errors and
// in the file's inputs, with the arrays' SHA-256).
constexpr const char* kArrays = "<arrays>";

// The rows of a dict of numpy arrays (the measurements file's columns, in
// its units), checked as the file's reader checks them.
class ArrayRows final : public apps::MeasurementRows {
 public:
  explicit ArrayRows(const py::dict& measurements) : name_(kArrays), columns_(ColumnsOf(measurements)) {
    if (!measurements.contains("target_id")) throw InputError("measurements: no 'target_id' column");
    target_id_ = measurements["target_id"].cast<std::vector<std::string>>();
    if (measurements.contains("route")) route_ = measurements["route"].cast<std::vector<std::string>>();
    if (measurements.contains("time_s")) {
      time_ = Column::ensure(measurements["time_s"]);
      if (!time_ || time_.ndim() != 1) throw InputError("measurements['time_s']: a 1-D array of numbers is required");
    }
    CheckLength("target_id", target_id_.size());
    if (!route_.empty()) CheckLength("route", route_.size());
    if (time_) CheckLength("time_s", static_cast<std::size_t>(time_.shape(0)));
  }
  const std::string& name() const override { return name_; }
  bool has_motion() const override { return columns_.data[geo::kFirstMotion] != nullptr; }
  bool has_time() const override { return static_cast<bool>(time_); }
  bool has_row_sigma() const override { return false; }
  void RequireMotion(const std::string& why) override {
    if (!has_motion()) {
      throw InputError("measurements: " + why + ", which needs the velocity and rate columns; the arrays have none");
    }
  }
  void CheckAnglesLookLikeDegrees() override { io::CheckAnglesLookLikeDegrees(spread_, "measurements"); }
  std::size_t ExpectedRows(std::size_t) const override { return columns_.rows; }

  bool Next(io::Measurement& m) override {
    if (row_ >= columns_.rows) return false;
    const std::size_t i = row_++;
    m = io::Measurement{};
    double deg[5];
    if (const int k = SightingOfRow(columns_, i, m.sighting, deg, &m.ranged); k >= 0) {
      throw InputError(RefusedValue(k, i, columns_.data[k][i]));
    }
    spread_.Add(deg);
    m.target_id = target_id_[i];
    if (!route_.empty()) m.route = route_[i];
    if (time_ && std::isfinite(time_.data()[i])) m.time_s = time_.data()[i];
    m.line = i;  // the row's index: what outliers name
    return true;
  }

  // The SHA-256 of the arrays, column after column, as the file's inputs record it.
  std::string Digest() const {
    std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
    EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
    for (const double* d : columns_.data) {
      if (d != nullptr) EVP_DigestUpdate(ctx.get(), d, columns_.rows * sizeof(double));
    }
    for (const std::string& id : target_id_) EVP_DigestUpdate(ctx.get(), id.c_str(), id.size() + 1);
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    EVP_DigestFinal_ex(ctx.get(), digest, &length);
    static const char* hex = "0123456789abcdef";
    std::string text;
    for (unsigned int k = 0; k < length; ++k) {
      text.push_back(hex[digest[k] >> 4]);
      text.push_back(hex[digest[k] & 15]);
    }
    return text;
  }

 private:
  void CheckLength(const std::string& column, std::size_t n) const {
    if (n != columns_.rows) {
      throw InputError("measurements['" + column + "']: " + std::to_string(n) + " values, the other columns " +
                       std::to_string(columns_.rows));
    }
  }
  std::string name_;
  SightingColumns columns_;
  std::vector<std::string> target_id_, route_;
  Column time_;
  io::AngleSpread spread_;
  std::size_t row_ = 0;
};

// A YAML document as Python values: maps as dicts, sequences as lists,
// scalars as int, float or bool where they read as one (as the file's
// readers take them), else str.
py::object ToPython(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = ToPython(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& item : node) l.append(ToPython(item));
      return l;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (text == "true") return py::bool_(true);
      if (text == "false") return py::bool_(false);
      if (text == ".inf") return py::float_(INFINITY);
      try {
        std::size_t used = 0;
        const long long i = std::stoll(text, &used);
        if (used == text.size()) return py::int_(i);
      } catch (...) {
      }
      if (const std::optional<double> v = io::ParseFiniteDouble(text)) return py::float_(*v);
      return py::str(text);
    }
    default:
      return py::none();
  }
}

// What eocal.calibrate returns: the run, its file's document, and the
// command line that reproduces it.
struct CalibrationResult {
  std::shared_ptr<const apps::CalibrationRun> run;
  std::vector<std::string> command;  // the calibrate command's arguments, without -o
  // The SHA-256 of each input (file or arrays), taken when it was read:
  // the files may be gone or changed when the document is asked for.
  std::map<std::string, std::string> digests;

  apps::InputDigests Digests() const {
    apps::InputDigests known({});
    for (const auto& [name, digest] : digests) known.Set(name, digest);
    return known;
  }
  apps::AdviceContext Advice(const std::string& output_path) const {
    std::vector<std::string> args = command;
    args.insert(args.end(), {"-o", output_path});
    return {run->options.measurements_path, run->options.control_points_path, args};
  }
  void RequireEstimate() const {
    if (run->result() == nullptr) throw CalibrationFailed("calibration failed: " + run->solve_error + ": nothing to write");
  }
};

CalibrationResult Calibrate(const py::object& measurements, const std::optional<std::string>& control_points,
                            const std::vector<std::string>& args) {
  // The program's parser reads the options: the same names, defaults and checks.
  apps::CalibrateCommandOptions options;
  CLI::App parser("calibrate");
  apps::AddCalibrateOptions(&parser, options);
  const bool from_arrays = py::isinstance<py::dict>(measurements);
  const std::string measurements_path = from_arrays ? kArrays : py::str(measurements).cast<std::string>();
  std::vector<std::string> command = {"calibrate", "--measurements", measurements_path};
  if (control_points) command.insert(command.end(), {"--control-points", *control_points});
  command.insert(command.end(), args.begin(), args.end());
  std::vector<std::string> parsed(command.begin() + 1, command.end());
  parsed.insert(parsed.end(), {"-o", "-"});  // required by the parser; to_yaml names the file
  std::reverse(parsed.begin(), parsed.end());  // CLI11 parses a vector from its back
  try {
    parser.parse(parsed);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string("calibrate: ") + e.what());
  }
  options.output_path.clear();
  apps::CheckCalibrateOptions(options);
  calib::CalibrateOptions calibrate = apps::CalibrateOptionsFrom(options);
  CalibrationResult result;
  result.command = command;
  // Each input file hashed on a thread of its own while it is read, as the program does.
  std::vector<std::string> files = {options.noise_path, options.model_path, options.prior_path};
  if (control_points) files.push_back(*control_points);
  if (!from_arrays) files.push_back(measurements_path);
  const apps::InputDigests file_digests(files);
  apps::CalibrationInputs in;
  std::optional<ArrayRows> rows;
  std::future<std::string> digest;  // of the arrays, hashed while they are solved from (as a file's is)
  if (from_arrays) {
    rows.emplace(measurements.cast<py::dict>());
    digest = std::async(std::launch::async, [&rows] { return rows->Digest(); });
    const std::vector<io::ControlPoint> points =
        control_points ? io::ReadControlPoints(*control_points) : std::vector<io::ControlPoint>{};
    in = apps::CalibrationInputsOf(*rows, points, control_points.value_or(""), apps::InputOptionsFor(options, calibrate));
  } else {
    in = apps::ReadCalibrationInputs(measurements_path, control_points.value_or(""),
                                     apps::InputOptionsFor(options, calibrate));
  }
  {
    const py::gil_scoped_release release;
    result.run = std::make_shared<apps::CalibrationRun>(
        apps::SolveCalibration(options, std::move(calibrate), std::move(in), false));
    if (digest.valid()) result.digests[kArrays] = digest.get();
    for (const std::string& file : files) {
      if (!file.empty()) result.digests[file] = file_digests.Of(file);
    }
  }
  return result;
}

py::dict Document(const CalibrationResult& r) {
  r.RequireEstimate();
  const apps::CalibrationDocument doc = apps::DocumentOf(*r.run, r.Advice("calibration.yaml"), r.Digests());
  YAML::Node node = YAML::Load(io::CalibrationYaml(doc.file, doc.extra));
  return ToPython(node).cast<py::dict>();
}

void ToYaml(const CalibrationResult& r, const std::string& path) {
  r.RequireEstimate();
  std::vector<std::string> inputs = {r.run->options.measurements_path};
  if (!r.run->options.control_points_path.empty()) inputs.push_back(r.run->options.control_points_path);
  for (const std::string& p : apps::InputPathsOf(r.run->options)) inputs.push_back(p);
  io::RefuseOutputOverInput(path, inputs);
  const apps::CalibrationDocument doc = apps::DocumentOf(*r.run, r.Advice(path), r.Digests());
  io::WriteCalibrationFile(path, doc.file, doc.extra);
}

}  // namespace

void BindCalibrate(py::module_& m) {
  py::class_<CalibrationResult>(m, "CalibrationResult",
                                "What eocal.calibrate found: the estimate, its verdict and the calibration file's "
                                "document (docs/formats.md).")
      .def_property_readonly("status", [](const CalibrationResult& r) { return std::string(calib::StatusName(r.run->verdict.status)); },
                             "the verdict: calibrated, calibrated with warnings, model failure or failed")
      .def_property_readonly("cause", [](const CalibrationResult& r) { return r.run->verdict.cause(); },
                             "why the verdict is what it is (empty when calibrated without a finding)")
      .def_property_readonly("usable", [](const CalibrationResult& r) { return r.run->usable(); },
                             "whether geolocate and the other commands use it without accept_status")
      .def_property_readonly("command", [](const CalibrationResult& r) { return r.command; },
                             "the eocal program's arguments that run the same calibration (add -o FILE)")
      .def_property_readonly("document", &Document,
                             "the calibration file as a dict (what to_yaml writes): values_deg or parameters, std, "
                             "correlation, warnings, outliers, verdict, fit, holdout, model_check, ...")
      .def("to_yaml", &ToYaml, py::arg("path"),
           "Writes the calibration file (atomically), exactly as `eocal calibrate ... -o PATH` with the arguments\n"
           "of `command` writes it. Raises eocal.CalibrationFailed when the solve failed (nothing estimated).");
  m.def("_calibrate", &Calibrate, py::arg("measurements"), py::arg("control_points"), py::arg("args"));
}

}  // namespace eocal::python
