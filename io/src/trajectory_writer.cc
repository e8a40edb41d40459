#include "eocal/io/trajectory_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "eocal/geo/units.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

// Bytes buffered before a write.
constexpr std::size_t kFlushBytes = 1 << 20;

void AppendLittleEndianDouble(double x, std::string& out) {
  unsigned char b[8];
  std::memcpy(b, &x, 8);
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + 8);
  out.append(reinterpret_cast<const char*>(b), 8);
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(std::string path, TrajectoryFormat format, TrajectoryWriterOptions options)
    : file_(std::move(path)), format_(format), options_(options) {
  if (format_ == TrajectoryFormat::kDetect) {
    throw std::invalid_argument("TrajectoryWriter: the format must be CSV or SBET");
  }
  if (format_ == TrajectoryFormat::kCsv) pending_ = "time_s,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg\n";
}

void TrajectoryWriter::Append(const geo::PoseRecord& r) {
  ++records_;
  if (format_ == TrajectoryFormat::kCsv) {
    const double fields[] = {r.time_s,
                             r.position.lat_rad * geo::kDegPerRad,
                             r.position.lon_rad * geo::kDegPerRad,
                             r.position.height_m,
                             r.roll_rad * geo::kDegPerRad,
                             r.pitch_rad * geo::kDegPerRad,
                             r.yaw_rad * geo::kDegPerRad};
    for (std::size_t k = 0; k < std::size(fields); ++k) {
      if (k > 0) pending_.push_back(',');
      AppendDouble(fields[k], pending_);
    }
    pending_.push_back('\n');
  } else {
    const double two_pi = 2 * std::numbers::pi;
    double heading = std::fmod(r.yaw_rad + options_.sbet_wander_rad, two_pi);
    if (heading < 0) heading += two_pi;
    const double fields[17] = {r.time_s,  r.position.lat_rad, r.position.lon_rad, r.position.height_m,
                               0,         0,                  0,                  r.roll_rad,
                               r.pitch_rad, heading,          options_.sbet_wander_rad};
    for (const double x : fields) AppendLittleEndianDouble(x, pending_);
  }
  if (pending_.size() >= kFlushBytes) Flush();
}

void TrajectoryWriter::Flush() {
  file_.Write(pending_);
  pending_.clear();
}

void TrajectoryWriter::Commit() {
  Flush();
  file_.Commit();
}

}  // namespace eocal::io
