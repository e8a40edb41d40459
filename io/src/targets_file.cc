#include "eocal/io/targets_file.h"

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

void WriteTargets(const std::string& path, const std::vector<TargetRow>& rows) {
  AtomicOutputFile out(path);
  out.Write("id,lat_deg,lon_deg,height_m,std_east_m,std_north_m,std_up_m,sightings,outliers\n");
  std::string row;
  for (const TargetRow& t : rows) {
    row.clear();
    AppendCsvField(t.id, row);
    for (const double v : {t.position.lat_rad * geo::kDegPerRad, t.position.lon_rad * geo::kDegPerRad,
                           t.position.height_m, t.std_enu_m.x(), t.std_enu_m.y(), t.std_enu_m.z()}) {
      row.push_back(',');
      AppendDouble(v, row);
    }
    row += ',' + std::to_string(t.sightings) + ',' + std::to_string(t.outliers) + '\n';
    out.Write(row);
  }
  out.Commit();
}

}  // namespace eocal::io
