#include "eocal/io/control_points.h"

#include <string_view>
#include <unordered_map>

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

using geo::kDegPerRad;
using geo::kRadPerDeg;

std::vector<ControlPoint> ReadControlPoints(const std::string& path) {
  CsvReader csv(path);
  const int id = csv.RequireColumn("id");
  const int lat = csv.RequireColumn("lat_deg");
  const int lon = csv.RequireColumn("lon_deg");
  const int height = csv.RequireColumn("height_m");
  const std::optional<int> sigma = csv.FindColumn("sigma_m");

  std::vector<ControlPoint> points;
  std::unordered_map<std::string, std::size_t> line_of_id;
  while (csv.Next()) {
    ControlPoint p;
    p.id = std::string(TrimBlanks(csv.field(id)));
    if (p.id.empty()) csv.Fail(id, "a control point needs an id");
    if (const auto it = line_of_id.find(p.id); it != line_of_id.end()) {
      csv.Fail(id, "duplicate id, first defined on line " + std::to_string(it->second));
    }
    const double lat_deg = csv.Number(lat);
    if (lat_deg < -90.0 || lat_deg > 90.0) csv.Fail(lat, "latitude outside [-90, 90] degrees");
    const double lon_deg = csv.Number(lon);
    if (lon_deg < -180.0 || lon_deg >= 360.0) {
      csv.Fail(lon, "longitude outside [-180, 360) degrees");
    }
    p.position = {lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, csv.Number(height)};
    if (sigma) {
      p.sigma_m = csv.OptionalNumber(*sigma);
      if (p.sigma_m && *p.sigma_m < 0.0) csv.Fail(*sigma, "sigma must be >= 0 metres");
    }
    p.line = csv.line_number();
    line_of_id.emplace(p.id, p.line);
    points.push_back(std::move(p));
  }
  return points;
}

}  // namespace eocal::io

namespace eocal::io {

void WriteControlPoints(const std::string& path, const std::vector<ControlPoint>& points) {
  AtomicOutputFile out(path);
  out.Write("id,lat_deg,lon_deg,height_m,sigma_m\n");
  std::string row;
  for (const ControlPoint& p : points) {
    row.clear();
    AppendCsvField(p.id, row);
    row.push_back(',');
    AppendDouble(p.position.lat_rad * kDegPerRad, row);
    row.push_back(',');
    AppendDouble(p.position.lon_rad * kDegPerRad, row);
    row.push_back(',');
    AppendDouble(p.position.height_m, row);
    row.push_back(',');
    if (p.sigma_m) AppendDouble(*p.sigma_m, row);
    row.push_back('\n');
    out.Write(row);
  }
  out.Commit();
}

}  // namespace eocal::io
