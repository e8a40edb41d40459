#include "eocal/io/located_targets_file.h"

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

void WriteLocatedTargets(const std::string& path, const std::vector<LocatedTargetRow>& rows, bool with_errors) {
  AtomicOutputFile out(path);
  out.Write(std::string("target_id,lat_deg,lon_deg,height_m,sigma_east_m,sigma_north_m,sigma_up_m,ce90_m,le90_m,"
                        "sightings") +
            (with_errors ? ",error_east_m,error_north_m,error_up_m" : "") + ",chi2,chi2_dof,p_value,calibration_share\n");
  std::string row;
  for (const LocatedTargetRow& t : rows) {
    row.clear();
    AppendCsvField(t.id, row);
    for (const double v : {t.position.lat_rad * geo::kDegPerRad, t.position.lon_rad * geo::kDegPerRad,
                           t.position.height_m, t.sigma_enu_m.x(), t.sigma_enu_m.y(), t.sigma_enu_m.z(), t.ce90_m,
                           t.le90_m}) {
      row.push_back(',');
      AppendDouble(v, row);
    }
    row += ',' + std::to_string(t.sightings);
    if (with_errors && !t.error_enu_m) row += ",,,";
    if (with_errors && t.error_enu_m) {
      for (int k = 0; k < 3; ++k) {
        row.push_back(',');
        AppendDouble((*t.error_enu_m)[k], row);
      }
    }
    for (const double v : {t.chi2, static_cast<double>(t.chi2_dof), t.p_value, t.calibration_share}) {
      row.push_back(',');
      AppendDouble(v, row);
    }
    row.push_back('\n');
    out.Write(row);
  }
  out.Commit();
}

}  // namespace eocal::io
