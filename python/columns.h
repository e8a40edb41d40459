// What the module's functions share: numpy columns of sightings, read in
// place, and the exception of a calibration the program would refuse.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "eocal/geo/sighting.h"

namespace eocal::python {

using Column = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;

/// The columns of `measurements` a sighting needs, each a float64 array
/// read in place, all of one length.
struct SightingColumns {
  std::vector<Column> arrays;       ///< keeps each alive
  std::vector<const double*> data;  ///< per quantity (geo::kQuantities); null: absent (motion)
  std::size_t rows = 0;
};

/// Those of a dict keyed by the measurements file's columns; InputError
/// naming a column missing, not 1-D, of another length, or motion columns
/// given in part.
SightingColumns ColumnsOf(const pybind11::dict& measurements);

/// Row `row` of `columns` as a sighting (internal units), its five checked
/// angles in degrees into `deg` for the radians check. With `ranged` given,
/// a NaN range_m is no range (an angle-only sighting: *ranged false).
/// Returns the first quantity whose value the file format refuses (its
/// index in geo::kQuantities), -1 when every value is accepted.
int SightingOfRow(const SightingColumns& columns, std::size_t row, geo::Sighting& s, double* deg, bool* ranged = nullptr);
/// The message for row `row`'s refused `value` of quantity `quantity`:
/// "measurements['lat_deg'][7] = 95: latitude outside [-90, 90] degrees".
std::string RefusedValue(int quantity, std::size_t row, double value);

/// A calibration the program would refuse to use (its verdict), raised as
/// eocal.CalibrationFailed with the program's message.
class CalibrationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Registers eocal.calibrate's C++ side (calibrate.cc).
void BindCalibrate(pybind11::module_& m);
/// Registers eocal.simulate's C++ side and read_truth (simulate.cc).
void BindSimulate(pybind11::module_& m);
/// Registers eocal.run (run.cc).
void BindRun(pybind11::module_& m);

}  // namespace eocal::python
