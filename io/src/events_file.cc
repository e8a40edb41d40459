#include "eocal/io/events_file.h"

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

void WriteEvents(const std::string& path, const std::vector<Event>& events) {
  AtomicOutputFile out(path);
  std::string text = "time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,target_id,route\n";
  for (const Event& e : events) {
    for (const double x : {e.time_s, e.gimbal_azimuth_rad * geo::kDegPerRad, e.gimbal_pitch_rad * geo::kDegPerRad}) {
      AppendDouble(x, text);
      text.push_back(',');
    }
    if (e.range_m > 0) AppendDouble(e.range_m, text);  // empty: no laser range
    text.push_back(',');
    AppendCsvField(e.target_id, text);
    text.push_back(',');
    AppendCsvField(e.route, text);
    text.push_back('\n');
    if (text.size() >= (1 << 20)) {
      out.Write(text);
      text.clear();
    }
  }
  out.Write(text);
  out.Commit();
}

}  // namespace eocal::io
