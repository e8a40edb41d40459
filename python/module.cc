// The Python module `eocal` (python/README.md): the library's readers and
// geo-location over numpy arrays, thin over the C++ code the program runs.
// Inputs are read in place (a float64 C-contiguous array is not copied);
// the work runs with the GIL released, on the threads the CLI uses.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/input_error.h"
#include "eocal/geo/measured_quantity.h"
#include "eocal/geo/sensor_model.h"
#include "eocal/geo/units.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"
#include "columns.h"
#include "verdict_output.h"

namespace py = pybind11;

namespace eocal::python {
namespace {


// ---- Readers ----

// Every row of a measurements file, as the program reads it (the same
// checks, the same InputError), into numpy arrays in the file's units.
py::dict ReadMeasurements(const std::string& path) {
  io::MeasurementReaderOptions options;
  options.allow_angle_only = true;
  io::MeasurementReader reader(path, options);
  std::vector<std::vector<double>> values(geo::kNumQuantities);
  std::vector<double> time_s;
  std::vector<std::string> target_id, route;
  std::vector<std::uint8_t> ranged;
  io::Measurement m;
  const int quantities = reader.has_motion() ? geo::kNumQuantities : geo::kFirstMotion;
  while (reader.Next(m)) {
    for (int k = 0; k < quantities; ++k) values[k].push_back(reader.FileValue(k));
    time_s.push_back(m.time_s.value_or(NAN));
    target_id.push_back(m.target_id);
    route.push_back(m.route);
    ranged.push_back(m.ranged ? 1 : 0);
  }
  reader.CheckAnglesLookLikeDegrees();  // as every command that reads the file
  py::dict out;
  for (int k = 0; k < quantities; ++k) {
    out[py::str(std::string(geo::kQuantities[k].column))] = py::array_t<double>(values[k].size(), values[k].data());
  }
  if (reader.has_time()) out["time_s"] = py::array_t<double>(time_s.size(), time_s.data());
  out["target_id"] = py::cast(target_id);
  out["route"] = py::cast(route);
  out["ranged"] = py::array_t<bool>(ranged.size(), reinterpret_cast<const bool*>(ranged.data()));
  return out;
}

py::list ReadControlPoints(const std::string& path) {
  py::list out;
  for (const io::ControlPoint& p : io::ReadControlPoints(path)) {
    py::dict d;
    d["id"] = p.id;
    d["lat_deg"] = p.position.lat_rad * geo::kDegPerRad;
    d["lon_deg"] = p.position.lon_rad * geo::kDegPerRad;
    d["height_m"] = p.position.height_m;
    d["sigma_m"] = p.sigma_m;
    out.append(d);
  }
  return out;
}

// A calibration file, as geolocate and locate read it.
struct Calibration {
  std::string path;
  io::CalibrationFile file;
};

Calibration ReadCalibration(const std::string& path) { return {path, io::ReadCalibrationFile(path)}; }

py::dict TermValues(const geo::SensorVector& v, const std::vector<geo::Term>* only) {
  py::dict out;
  for (const geo::TermInfo& t : geo::kTerms) {
    if (only != nullptr && std::find(only->begin(), only->end(), t.term) == only->end()) continue;
    out[py::str(std::string(t.key))] = geo::At(v, t.term) / t.internal_per_file_unit;
  }
  return out;
}

// ---- geolocate ----

}  // namespace

SightingColumns ColumnsOf(const py::dict& measurements) {
  SightingColumns c;
  c.data.assign(geo::kNumQuantities, nullptr);
  bool any_motion = false, all_motion = true;
  for (int k = 0; k < geo::kNumQuantities; ++k) {
    const geo::QuantityInfo& q = geo::kQuantities[k];
    const py::str key(std::string(q.column));
    if (!measurements.contains(key)) {
      if (k < geo::kFirstMotion) throw InputError("measurements: no '" + std::string(q.column) + "' column");
      all_motion = false;
      continue;
    }
    Column a = Column::ensure(measurements[key]);
    if (!a || a.ndim() != 1) throw InputError("measurements['" + std::string(q.column) + "']: a 1-D array of numbers is required");
    if (c.arrays.empty()) c.rows = static_cast<std::size_t>(a.shape(0));
    if (static_cast<std::size_t>(a.shape(0)) != c.rows) {
      throw InputError("measurements['" + std::string(q.column) + "']: " + std::to_string(a.shape(0)) +
                       " values, the other columns " + std::to_string(c.rows));
    }
    c.data[k] = a.data();
    c.arrays.push_back(std::move(a));
    if (k >= geo::kFirstMotion) any_motion = true;
  }
  if (any_motion && !all_motion) {
    throw InputError("measurements: the velocity and rate columns come all or none (docs/formats.md, measurements)");
  }
  return c;
}

int SightingOfRow(const SightingColumns& columns, std::size_t row, geo::Sighting& s, double* deg, bool* ranged) {
  int angle = 0;
  for (int k = 0; k < geo::kNumQuantities; ++k) {
    if (columns.data[k] == nullptr) continue;
    const geo::QuantityInfo& q = geo::kQuantities[k];
    const double v = columns.data[k][row];
    if (ranged != nullptr && q.quantity == geo::Quantity::kRange && std::isnan(v)) {
      *ranged = false;  // no range: an angle-only sighting
      continue;
    }
    if (!q.accepted.Holds(v)) return k;
    if (io::IsCheckedAngle(q)) deg[angle++] = v;
    s[q.quantity] = v * q.internal_per_file_unit;
  }
  return -1;
}

std::string RefusedValue(int quantity, std::size_t row, double value) {
  const geo::QuantityInfo& q = geo::kQuantities[quantity];
  return "measurements['" + std::string(q.column) + "'][" + std::to_string(row) + "] = " + io::FormatDouble(value) +
         ": " + std::string(q.accepted.outside);
}

namespace {

// The first bad value a thread met, as the reader would report it.
struct BadValue {
  std::size_t row = 0;
  int quantity = -1;
  double value = 0;
};

void RefuseFailed(const Calibration& calibration, const std::string& accept_status) {
  try {
    apps::RefuseFailedCalibration(calibration.path, calibration.file, apps::StatusGate{accept_status});
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw CalibrationFailed(e.what());
  }
}

py::dict Geolocate(const py::dict& measurements, const std::optional<Calibration>& calibration, int threads,
                   const std::string& accept_status) {
  geo::SensorVector terms = geo::SensorVector::Zero();
  if (calibration) {
    RefuseFailed(*calibration, accept_status);
    terms = calibration->file.values;
  }
  const SightingColumns columns = ColumnsOf(measurements);
  const std::size_t n = columns.rows;
  py::array_t<double> lat(n), lon(n), height(n);
  double* out[3] = {lat.mutable_data(), lon.mutable_data(), height.mutable_data()};
  const geo::Geolocator geolocator(terms);
  std::vector<BadValue> bad(static_cast<std::size_t>(std::max(1, threads)));
  std::vector<io::AngleSpread> spreads(bad.size());
  {
    const py::gil_scoped_release release;
    const int workers = std::max(1, threads);
    auto work = [&](int w) {
      const std::size_t begin = n * w / workers, end = n * (w + 1) / workers;
      for (std::size_t i = begin; i < end; ++i) {
        geo::Sighting s;
        double deg[5];
        if (const int k = SightingOfRow(columns, i, s, deg); k >= 0) {
          bad[w] = {i, k, columns.data[k][i]};
          return;
        }
        spreads[w].Add(deg);
        const geo::Geodetic t = geolocator.Locate(s);
        out[0][i] = t.lat_rad * geo::kDegPerRad;
        out[1][i] = t.lon_rad * geo::kDegPerRad;
        out[2][i] = t.height_m;
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& t : pool) t.join();
  }
  // The first bad row of the file, whichever thread met it.
  const BadValue* first = nullptr;
  for (const BadValue& b : bad) {
    if (b.quantity >= 0 && (first == nullptr || b.row < first->row)) first = &b;
  }
  if (first != nullptr) {
    throw InputError(RefusedValue(first->quantity, first->row, first->value));
  }
  // Radians in degree columns are refused, as the program refuses them.
  io::AngleSpread spread;
  for (const io::AngleSpread& part : spreads) spread.Merge(part);
  io::CheckAnglesLookLikeDegrees(spread, "measurements");
  py::dict result;
  result["target_lat_deg"] = lat;
  result["target_lon_deg"] = lon;
  result["target_height_m"] = height;
  return result;
}

int DefaultThreads() { return static_cast<int>(std::max(1u, std::min(2u, std::thread::hardware_concurrency()))); }

}  // namespace
}  // namespace eocal::python

PYBIND11_MODULE(_eocal, m) {
  using namespace eocal::python;
  m.doc() = "eocal: calibration of an airborne electro-optical platform's installation errors (docs/python.md)";
  // The program's one-line messages, as the exceptions' text.
  py::register_exception<eocal::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<CalibrationFailed>(m, "CalibrationFailed", PyExc_RuntimeError);
  BindCalibrate(m);
  BindSimulate(m);
  BindRun(m);

  m.def("read_measurements", &ReadMeasurements, py::arg("path"),
        "Every row of a measurements file (docs/formats.md), as the eocal program reads it: a dict of numpy\n"
        "arrays keyed by column in the file's units (lat_deg, lon_deg, height_m (m), roll_deg, pitch_deg,\n"
        "yaw_deg, gimbal_azimuth_deg, gimbal_pitch_deg, range_m (m, 0 where empty), the six motion columns\n"
        "when present, time_s (s) when present), target_id and route (lists of str) and ranged (bool: False\n"
        "for an empty range_m). Raises eocal.InputError with the program's message (file:line:column).");
  m.def("read_control_points", &ReadControlPoints, py::arg("path"),
        "The control points of a file: a list of dicts with id, lat_deg, lon_deg, height_m (m) and sigma_m (m).");
  py::class_<Calibration>(m, "Calibration", "A calibration file (docs/formats.md), as geolocate reads it.")
      .def_readonly("path", &Calibration::path)
      .def_property_readonly("status", [](const Calibration& c) { return c.file.status; },
                             "the verdict: calibrated, calibrated with warnings, model failure or failed")
      .def_property_readonly("values", [](const Calibration& c) { return TermValues(c.file.values, nullptr); },
                             "every term's value, keyed as in the file, in its file unit (deg, m, ppm, s)")
      .def_property_readonly(
          "std",
          [](const Calibration& c) -> py::object {
            if (!c.file.std) return py::none();
            return TermValues(*c.file.std, &c.file.estimated);
          },
          "the estimated terms' 1-sigma, in their file units; None when the file gives none")
      .def_property_readonly("estimated", [](const Calibration& c) {
        std::vector<std::string> keys;
        for (const eocal::geo::Term t : c.file.estimated) keys.emplace_back(eocal::geo::KeyOf(t));
        return keys;
      }, "the estimated terms, in the order of the file's correlation");
  m.def("read_calibration", &ReadCalibration, py::arg("path"),
        "A calibration file (formats 1 and 2). Raises eocal.InputError naming the line and column of a bad key.");
  m.def("geolocate", &Geolocate, py::arg("measurements"), py::arg("calibration") = py::none(),
        py::arg("threads") = DefaultThreads(), py::arg("accept_status") = "",
        "Each sighting's target, as `eocal geolocate` writes it: a dict of numpy arrays target_lat_deg,\n"
        "target_lon_deg (deg) and target_height_m (m, WGS-84 ellipsoidal).\n"
        "  measurements: a dict of equal-length 1-D arrays keyed by the measurements file's columns (deg, m;\n"
        "    read_measurements gives one); float64 C-contiguous arrays are read in place, others converted.\n"
        "  calibration: an eocal.Calibration (read_calibration), or None: before correction. One whose\n"
        "    verdict is 'failed' or 'model failure' is refused (eocal.CalibrationFailed) unless accept_status\n"
        "    says so ('model-failure' or 'failed', as the program's --accept-status).\n"
        "  threads: how many threads share the rows (default: as the program, up to 2).\n"
        "The GIL is released while it runs. A value outside what the file format accepts raises\n"
        "eocal.InputError naming the column and the row.");
}
