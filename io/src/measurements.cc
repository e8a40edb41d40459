#include "eocal/io/measurements.h"

#include <GeographicLib/Ellipsoid.hpp>

#include <cmath>
#include <numbers>

#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

using geo::kDegPerRad;
using geo::kRadPerDeg;

namespace {

using geo::kQuantities;
using geo::QuantityGroup;

// The five angles the radians check looks at: the attitude's and the gimbal's.
static_assert(
    [] {
      int n = 0;
      for (const geo::QuantityInfo& q : kQuantities) n += IsCheckedAngle(q) ? 1 : 0;
      return n;
    }() == std::tuple_size_v<decltype(AngleSpread::max_abs)>,
    "AngleSpread holds one value per angle of the attitude and the gimbal");

}  // namespace

std::string MotionColumnList() {
  std::string list;
  for (int k = geo::kFirstMotion; k < geo::kNumQuantities; ++k) {
    list += (list.empty() ? "" : ", ") + std::string(kQuantities[k].column);
  }
  return list;
}

MeasurementReader::MeasurementReader(std::string path, MeasurementReaderOptions options)
    : csv_(std::move(path)), allow_angle_only_(options.allow_angle_only) {
  // Every missing column named at once (target_id first, as the file's).
  std::vector<std::string_view> required;
  if (options.require_target_id) required.push_back("target_id");
  for (int k = 0; k < geo::kFirstMotion; ++k) required.push_back(kQuantities[k].column);
  const std::vector<int> found = csv_.RequireColumns(required);
  const int first = options.require_target_id ? 1 : 0;
  for (int k = 0; k < geo::kFirstMotion; ++k) column_[k] = found[first + k];
  if (options.require_target_id) {
    target_id_ = found[0];
  } else {
    target_id_ = csv_.FindColumn("target_id");
  }
  time_s_ = csv_.FindColumn("time_s");
  route_ = csv_.FindColumn("route");
  // The motion columns come together or not at all: half of them would be
  // a latency applied to half the state.
  std::string present, missing;
  for (int k = geo::kFirstMotion; k < geo::kNumQuantities; ++k) {
    const std::optional<int> column = csv_.FindColumn(kQuantities[k].column);
    column_[k] = column.value_or(-1);
    std::string& list = column ? present : missing;
    if (!list.empty()) list += ", ";
    list += kQuantities[k].column;
  }
  if (!present.empty() && !missing.empty()) {
    throw InputError(csv_.path() + ":" + std::to_string(csv_.header_line_number()) + ": has " + present +
                     " but not " + missing +
                     ": the platform's velocity and attitude rates come together (all six or none)");
  }
  has_motion_ = missing.empty();
  for (std::size_t c = 0; c < kRowSigmaColumns.size(); ++c) {
    sigma_column_[c] = csv_.FindColumn(kRowSigmaColumns[c].column).value_or(-1);
    has_row_sigma_ = has_row_sigma_ || sigma_column_[c] >= 0;
  }
}

void AngleSpread::Add(const double (&deg)[5]) {
  for (int k = 0; k < 5; ++k) {
    max_abs[k] = std::max(max_abs[k], std::abs(deg[k]));
    min[k] = rows ? std::min(min[k], deg[k]) : deg[k];
    max[k] = rows ? std::max(max[k], deg[k]) : deg[k];
  }
  ++rows;
}

void AngleSpread::Merge(const AngleSpread& other) {
  if (other.rows == 0) return;
  for (int k = 0; k < 5; ++k) {
    max_abs[k] = std::max(max_abs[k], other.max_abs[k]);
    min[k] = rows ? std::min(min[k], other.min[k]) : other.min[k];
    max[k] = rows ? std::max(max[k], other.max[k]) : other.max[k];
  }
  rows += other.rows;
}

double MeasurementReader::FileValue(int k) const {
  const CsvRow& row = csv_.row();
  if (kQuantities[k].quantity == geo::Quantity::kRange && TrimBlanks(row.field(column_[k])).empty()) return 0;
  return row.Number(column_[k]);
}

bool MeasurementReader::Next(Measurement& m) {
  if (!csv_.Next()) return false;
  Parse(csv_.row(), m, spread_);
  return true;
}

void MeasurementReader::Parse(const CsvRow& row, Measurement& m, AngleSpread& spread) const {
  // Each quantity in its file unit, within what its row accepts, then in
  // internal units; the five angles kept for the radians check.
  geo::Sighting& s = m.sighting;
  double deg[5];
  int angle = 0;
  const int quantities = has_motion_ ? geo::kNumQuantities : geo::kFirstMotion;
  m.ranged = true;
  for (int k = 0; k < quantities; ++k) {
    const geo::QuantityInfo& q = kQuantities[k];
    if (q.quantity == geo::Quantity::kRange && TrimBlanks(row.field(column_[k])).empty()) {
      // No laser range: an angle-only sighting, which calibrate uses and a
      // command that places the target by its range cannot.
      if (!allow_angle_only_) {
        row.Fail(column_[k], "an empty range_m is an angle-only sighting (no laser range): calibrate uses its line "
                             "of sight, but this command places each target by its range");
      }
      m.ranged = false;
      s[q.quantity] = 0;
      continue;
    }
    const double value = row.Number(column_[k]);
    if (!q.accepted.Holds(value)) row.Fail(column_[k], q.accepted.outside);
    if (IsCheckedAngle(q)) deg[angle++] = value;
    s[q.quantity] = value * q.internal_per_file_unit;
  }
  if (!has_motion_) {
    for (int k = geo::kFirstMotion; k < geo::kNumQuantities; ++k) s[kQuantities[k].quantity] = 0;
  }

  m.target_id.assign(target_id_ ? TrimBlanks(row.field(*target_id_)) : std::string_view());
  m.time_s = time_s_ ? row.OptionalNumber(*time_s_) : std::nullopt;
  // Any order: files come sorted by target or route, or join two sorties
  // whose clocks both start at 0. What needs time order sorts within each
  // route (calib::InFlightOrder).
  m.route.assign(route_ ? TrimBlanks(row.field(*route_)) : std::string_view());
  if (has_row_sigma_) ParseRowSigma(row, m);
  m.line = row.line_number();
  m.target_id_column = target_id_ ? row.TextColumnOf(*target_id_) : 0;
  // Last: a row that fails is not counted.
  spread.Add(deg);
}

MetresPerRadian MetresPerRadianAt(double lat_rad, double height_m) {
  const GeographicLib::Ellipsoid& wgs84 = GeographicLib::Ellipsoid::WGS84();
  const double lat_deg = lat_rad * geo::kDegPerRad;
  return {wgs84.MeridionalCurvatureRadius(lat_deg) + height_m,
          (wgs84.TransverseCurvatureRadius(lat_deg) + height_m) * std::cos(lat_rad)};
}

void MeasurementReader::ParseRowSigma(const CsvRow& row, Measurement& m) const {
  m.row_sigma.setConstant(std::numeric_limits<double>::quiet_NaN());
  const geo::Sighting& s = m.sighting;
  const MetresPerRadian ground = MetresPerRadianAt(s.lat_rad, s.height_m);
  for (std::size_t c = 0; c < kRowSigmaColumns.size(); ++c) {
    if (sigma_column_[c] < 0) continue;
    const std::optional<double> value = row.OptionalNumber(sigma_column_[c]);
    if (!value) continue;  // an empty cell: the noise file's sigma for this row
    if (*value < 0) row.Fail(sigma_column_[c], "a standard deviation must be >= 0");
    const geo::Quantity q = kRowSigmaColumns[c].quantity;
    double sigma = *value * kQuantities[geo::IndexOf(q)].internal_per_file_unit;
    if (q == geo::Quantity::kLat) sigma = *value / ground.north;
    if (q == geo::Quantity::kLon) sigma = *value / ground.east;
    m.row_sigma[geo::IndexOf(q)] = sigma;
  }
}

void MeasurementReader::CheckAnglesLookLikeDegrees() const { io::CheckAnglesLookLikeDegrees(spread_, csv_.path()); }

void CheckAnglesLookLikeDegrees(const AngleSpread& angles, const std::string& source) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  constexpr std::size_t kMinRows = 10;
  if (angles.rows < kMinRows) return;
  double spread = 0;
  for (int k = 0; k < 5; ++k) {
    if (angles.max_abs[k] > kTwoPi + 1e-9) return;  // some angle is plainly degrees
    spread = std::max(spread, angles.max[k] - angles.min[k]);
  }
  if (spread > 1.0) {
    throw InputError(source +
                     ": every angle column stays within +/-6.2832 and varies by up to " +
                     FormatDouble(std::round(spread * 1000) / 1000) +
                     ": the values look like radians, but the columns are degrees (*_deg); convert "
                     "them (degrees = radians x 57.29578), eocal does not guess");
  }
}

void RequireMotionColumns(const MeasurementReader& reader, const std::string& why) {
  if (reader.has_motion()) return;
  throw InputError(reader.csv().path() + ":" + std::to_string(reader.csv().header_line_number()) + ": " + why +
                   ", which needs the platform's velocity and attitude rates, but the file has no " +
                   MotionColumnList() + " columns");
}

std::vector<Measurement> ReadMeasurements(const std::string& path,
                                          MeasurementReaderOptions options) {
  MeasurementReader reader(path, options);
  std::vector<Measurement> rows;
  Measurement m;
  while (reader.Next(m)) rows.push_back(m);
  reader.CheckAnglesLookLikeDegrees();
  return rows;
}

}  // namespace eocal::io

namespace eocal::io {

void WriteMeasurements(const std::string& path, const std::vector<Measurement>& rows,
                       bool with_motion) {
  AtomicOutputFile out(path);
  const int quantities = with_motion ? geo::kNumQuantities : geo::kFirstMotion;
  std::string header = "target_id,time_s,route";
  for (int k = 0; k < quantities; ++k) header.append(",").append(kQuantities[k].column);
  out.Write(header + "\n");
  std::string row;
  for (const Measurement& m : rows) {
    row.clear();
    AppendCsvField(m.target_id, row);
    row.push_back(',');
    if (m.time_s) AppendDouble(*m.time_s, row);
    row.push_back(',');
    AppendCsvField(m.route, row);
    for (int k = 0; k < quantities; ++k) {
      row.push_back(',');
      double value = m.sighting[kQuantities[k].quantity] * kQuantities[k].file_per_internal_unit;
      // A heading or an azimuth past a whole turn (a simulated one's noise
      // on 360) is written as the same direction within the turn, which the
      // reader accepts: the file never holds what eocal refuses.
      const bool periodic = kQuantities[k].quantity == geo::Quantity::kYaw ||
                            kQuantities[k].quantity == geo::Quantity::kGimbalAzimuth;
      if (periodic && std::abs(value) > 360) value = std::fmod(value, 360.0);
      // A sighting without a range has an empty range_m.
      if (kQuantities[k].quantity == geo::Quantity::kRange && !m.ranged) continue;
      AppendDouble(value, row);
    }
    row.push_back('\n');
    out.Write(row);
  }
  out.Commit();
}

}  // namespace eocal::io
