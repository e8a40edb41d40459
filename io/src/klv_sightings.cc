#include "eocal/io/klv_sightings.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/input_error.h"
#include "eocal/geo/measured_quantity.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/number.h"
#include "eocal/io/sightings_file.h"

namespace eocal::io {
namespace {

using geo::kRadPerDeg;

constexpr double kGpsEpochPosixS = 315964800;  // 1980-01-06 00:00:00 UTC
constexpr double kMispMinusGpsS = 10.999918;   // ST 0603: MISP = TAI - 8.000082 s, GPS = TAI - 19 s
constexpr double kWeekS = 604800;

// When GPS - UTC grew by a second (POSIX UTC), from IERS Bulletin C (the
// leap seconds since GPS's epoch). A leap second announced after this
// table is given with --leap-seconds.
constexpr double kLeapSecondStarts[] = {362793600,  394329600,  425865600,  489024000,  567993600,  631152000,
                                        662688000,  709948800,  741484800,  773020800,  820454400,  867715200,
                                        915148800,  1136073600, 1230768000, 1341100800, 1435708800, 1483228800};

struct TargetWindow {
  double start_s, end_s;
  std::string id;
};

std::vector<TargetWindow> ReadTargetWindows(const std::string& path) {
  CsvReader csv(path);
  const int start = csv.RequireColumn("start_s"), end = csv.RequireColumn("end_s"), id = csv.RequireColumn("target_id");
  std::vector<TargetWindow> windows;
  while (csv.Next()) {
    TargetWindow w{csv.Number(start), csv.Number(end), std::string(csv.field(id))};
    if (!(w.end_s >= w.start_s)) csv.Fail(end, "end_s is before start_s");
    if (w.id.empty()) csv.Fail(id, "a target window needs a target_id");
    windows.push_back(std::move(w));
  }
  return windows;
}

// What a packet gives a sighting.
struct PacketSighting {
  double klv_time_s = 0;
  std::uint64_t offset = 0;
  geo::Sighting s;  // the pose only when it comes from the packet
  bool ranged = false;
  std::string target_id;
};

// The sighting of a good packet, or nothing when it lacks a field one
// needs. Throws InputError for a packet with only its MSL altitude.
std::optional<PacketSighting> SightingOfPacket(const KlvPacket& p, bool pose_from_packet, const std::string& path,
                                               const std::optional<double>& geoid_separation_m) {
  const auto time = p[KlvField::kTime], azimuth = p[KlvField::kSensorRelAzimuth],
             elevation = p[KlvField::kSensorRelElevation];
  if (!time || !azimuth || !elevation) return std::nullopt;
  PacketSighting out;
  out.klv_time_s = *time;
  out.offset = p.offset;
  out.s.gimbal_azimuth_rad = *azimuth * kRadPerDeg;
  // The sensor's relative elevation is -90 straight down; eocal's gimbal pitch is 0 there.
  out.s.gimbal_pitch_rad = (90 + *elevation) * kRadPerDeg;
  out.ranged = p.LaserRangeOn() && p[KlvField::kSlantRange].has_value();
  out.s.range_m = out.ranged ? *p[KlvField::kSlantRange] : 0;
  if (!pose_from_packet) return out;
  const auto lat = p[KlvField::kSensorLat], lon = p[KlvField::kSensorLon], heading = p[KlvField::kPlatformHeading],
             pitch = p[KlvField::kPlatformPitch], roll = p[KlvField::kPlatformRoll];
  if (!lat || !lon || !heading || !pitch || !roll) return std::nullopt;
  std::optional<double> height = p[KlvField::kSensorEllipsoidHeight];
  if (!height && p[KlvField::kSensorTrueAlt]) {
    if (!geoid_separation_m) {
      throw InputError(path + ": the packet at byte " + std::to_string(p.offset) +
                       " has only the sensor's altitude above mean sea level (tag 15), no ellipsoidal height (tag "
                       "75): give --geoid-separation-m (the geoid's height above the ellipsoid there)");
    }
    height = *p[KlvField::kSensorTrueAlt] + *geoid_separation_m;
  }
  if (!height) return std::nullopt;
  out.s.lat_rad = *lat * kRadPerDeg;
  out.s.lon_rad = *lon * kRadPerDeg;
  out.s.height_m = *height;
  out.s.roll_rad = *roll * kRadPerDeg;
  out.s.pitch_rad = *pitch * kRadPerDeg;
  out.s.yaw_rad = *heading * kRadPerDeg;
  return out;
}

// The control point the packet's uncorrected geo-location is within `gate_m`
// of: its ranged target's distance, or for an angle-only one the line of
// sight's closest approach. Empty when none; "?" when several.
std::string GatedTarget(const PacketSighting& p, const std::vector<ControlPoint>& points,
                        const std::vector<Eigen::Vector3d>& in_ecef, double gate_m) {
  const geo::Geolocator uncorrected;
  geo::Sighting s = p.s;
  s.range_m = 0;
  const Eigen::Vector3d origin = uncorrected.LocateInEcef(s);
  s.range_m = 1;
  const Eigen::Vector3d direction = uncorrected.LocateInEcef(s) - origin;
  const Eigen::Vector3d target = origin + direction * p.s.range_m;
  std::string found;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d to = in_ecef[k] - origin;
    const double along = to.dot(direction);
    const double miss = p.ranged ? (in_ecef[k] - target).norm() : (along > 0 ? (to - along * direction).norm() : INFINITY);
    if (miss > gate_m) continue;
    if (!found.empty()) return "?";
    found = points[k].id;
  }
  return found;
}

void AppendNumber(double v, std::string& row) {
  row.push_back(',');
  AppendDouble(v, row);
}

}  // namespace

int GpsMinusUtcSeconds(double utc_s) {
  return static_cast<int>(std::upper_bound(std::begin(kLeapSecondStarts), std::end(kLeapSecondStarts), utc_s) -
                          std::begin(kLeapSecondStarts));
}

double GpsSecondsOfWeek(double klv_time_s, KlvTimeBase base, std::optional<int> leap_seconds) {
  const double gps = base == KlvTimeBase::kMisp
                         ? klv_time_s - kGpsEpochPosixS - kMispMinusGpsS
                         : klv_time_s - kGpsEpochPosixS + leap_seconds.value_or(GpsMinusUtcSeconds(klv_time_s));
  return gps - kWeekS * std::floor(gps / kWeekS);
}

double MispTimeOf(double seconds_of_week, int gps_week) {
  return gps_week * kWeekS + seconds_of_week + kGpsEpochPosixS + kMispMinusGpsS;
}

geo::SightingNoise WithKlvQuantisation(const geo::SightingNoise& noise,
                                       const std::array<KlvQuantisation, geo::kNumNoisy>& quantisation) {
  geo::SightingNoise out = noise;
  for (int i = 0; i < geo::kNumNoisy; ++i) {
    const KlvQuantisation& q = quantisation[static_cast<std::size_t>(i)];
    if (q.step <= 0) continue;
    if (!q.steady) {
      out.sigma[i] = std::hypot(out.sigma[i], q.step / std::sqrt(12.0));
      continue;
    }
    // Up to half a step in every packet: where the true value sits near a
    // level's edge the noise flips it from one side to the other at random
    // (an error of +/- step / 2, sigma step / 2, which a simulated level
    // flight shows); near a level's middle it is a smaller, common bias. The
    // first is the larger and is what is added; the second cannot be told
    // from the packets (a real flight's height moves over many steps within
    // seconds, and is not steady).
    out.sigma[i] = std::hypot(out.sigma[i], q.step / 2);
  }
  return out;
}

namespace {

// The quantisation of each quantity a sighting takes from the packets,
// and whether it is steady over `sightings` (time order).
std::array<KlvQuantisation, geo::kNumNoisy> QuantisationOf(const std::vector<PacketSighting>& sightings,
                                                           bool pose_from_packets, bool full_range) {
  std::array<KlvQuantisation, geo::kNumNoisy> q{};
  auto set = [&](geo::Quantity quantity, double step_internal, double geo::Sighting::*field) {
    KlvQuantisation& k = q[static_cast<std::size_t>(geo::IndexOf(quantity))];
    k.step = step_internal;
    std::vector<double> changes;
    for (std::size_t i = 1; i < sightings.size(); ++i) {
      changes.push_back(std::abs(sightings[i].s.*field - sightings[i - 1].s.*field));
    }
    if (changes.empty()) return;
    std::nth_element(changes.begin(), changes.begin() + static_cast<long>(changes.size() / 2), changes.end());
    k.steady = changes[changes.size() / 2] < 2 * step_internal;
  };
  set(geo::Quantity::kGimbalAzimuth, KlvStep(KlvField::kSensorRelAzimuth) * kRadPerDeg, &geo::Sighting::gimbal_azimuth_rad);
  set(geo::Quantity::kGimbalPitch, KlvStep(KlvField::kSensorRelElevation) * kRadPerDeg, &geo::Sighting::gimbal_pitch_rad);
  set(geo::Quantity::kRange, KlvStep(KlvField::kSlantRange), &geo::Sighting::range_m);
  if (pose_from_packets) {
    set(geo::Quantity::kLat, KlvStep(KlvField::kSensorLat) * kRadPerDeg, &geo::Sighting::lat_rad);
    set(geo::Quantity::kLon, KlvStep(KlvField::kSensorLon) * kRadPerDeg, &geo::Sighting::lon_rad);
    set(geo::Quantity::kHeight, KlvStep(KlvField::kSensorEllipsoidHeight), &geo::Sighting::height_m);
    set(geo::Quantity::kRoll, KlvStep(KlvField::kPlatformRoll, full_range) * kRadPerDeg, &geo::Sighting::roll_rad);
    set(geo::Quantity::kPitch, KlvStep(KlvField::kPlatformPitch, full_range) * kRadPerDeg, &geo::Sighting::pitch_rad);
    set(geo::Quantity::kYaw, KlvStep(KlvField::kPlatformHeading) * kRadPerDeg, &geo::Sighting::yaw_rad);
  }
  return q;
}

}  // namespace

KlvSightingsSummary WriteKlvSightings(const std::string& klv_path, const std::string& output_path,
                                      const KlvSightingsOptions& options) {
  std::vector<std::string> inputs = {klv_path};
  for (const std::string* p :
       {&options.trajectory_path, &options.accuracy_path, &options.targets_path, &options.control_points_path}) {
    if (!p->empty()) inputs.push_back(*p);
  }
  RefuseOutputOverInput(output_path, inputs);
  if (!options.noise_out_path.empty()) RefuseOutputOverInput(options.noise_out_path, inputs);
  if (options.targets_path.empty() == options.control_points_path.empty()) {
    throw InputError("sightings --klv: give the targets either as --targets windows or as --control-points with --gate-m");
  }
  KlvSightingsSummary summary;
  summary.pose_from_trajectory = !options.trajectory_path.empty();
  const std::vector<TargetWindow> windows =
      options.targets_path.empty() ? std::vector<TargetWindow>{} : ReadTargetWindows(options.targets_path);
  const std::vector<ControlPoint> points =
      options.control_points_path.empty() ? std::vector<ControlPoint>{} : ReadControlPoints(options.control_points_path);
  std::vector<Eigen::Vector3d> points_in_ecef;
  for (const ControlPoint& p : points) points_in_ecef.push_back(geo::EcefFromGeodetic(p.position));
  // Gating uses the packets' own pose (the uncorrected geo-location), with
  // or without a trajectory; the rows take the trajectory's when there is one.
  const bool packet_pose = !summary.pose_from_trajectory || !points.empty();
  summary.scan = ReadKlvFile(klv_path, options.format);
  if (summary.scan.good() == 0) {
    throw InputError(klv_path + ": no UAS Local Set packet with a good checksum (" +
                     std::to_string(summary.scan.framed) + " framed, " +
                     std::to_string(summary.scan.defects.size()) + " defects)");
  }
  bool full_range = false;
  std::vector<PacketSighting> sightings;
  for (const KlvPacket& packet : summary.scan.packets) {
    if (!packet.checksum_ok) continue;  // a defect, listed
    std::optional<PacketSighting> s = SightingOfPacket(packet, packet_pose, klv_path, options.geoid_separation_m);
    if (!s) {
      ++summary.incomplete;
      continue;
    }
    if (!windows.empty()) {
      int in = 0;
      for (const TargetWindow& w : windows) {
        if (s->klv_time_s >= w.start_s && s->klv_time_s <= w.end_s && in++ == 0) s->target_id = w.id;
      }
      if (in > 1) s->target_id = "?";
    } else {
      s->target_id = GatedTarget(*s, points, points_in_ecef, options.gate_m);
    }
    if (s->target_id.empty()) {
      ++summary.outside_targets;
      continue;
    }
    if (s->target_id == "?") {
      ++summary.ambiguous;
      continue;
    }
    full_range = full_range || packet.full_range_pitch || packet.full_range_roll;
    sightings.push_back(std::move(*s));
  }
  if (sightings.empty()) {
    throw InputError(klv_path + ": none of its " + std::to_string(summary.scan.good()) +
                     " good packets is a sighting of a target (" + std::to_string(summary.incomplete) +
                     " lack a field, " + std::to_string(summary.outside_targets) + " see no target, " +
                     std::to_string(summary.ambiguous) + " more than one)");
  }
  // The rows: the events' columns first (what a trajectory join keeps), then the pose.
  std::string text = "time_s,klv_time_s,klv_offset,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,target_id";
  if (!summary.pose_from_trajectory) text += ",lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg";
  text += "\n";
  for (const PacketSighting& p : sightings) {
    AppendDouble(GpsSecondsOfWeek(p.klv_time_s, options.time_base, options.leap_seconds), text);
    AppendNumber(p.klv_time_s, text);
    text.append(",").append(std::to_string(p.offset));
    AppendNumber(p.s.gimbal_azimuth_rad * geo::kDegPerRad, text);
    AppendNumber(p.s.gimbal_pitch_rad * geo::kDegPerRad, text);
    text.push_back(',');
    if (p.ranged) AppendDouble(p.s.range_m, text);
    text.append(",").append(p.target_id);
    if (!summary.pose_from_trajectory) {
      for (const double v : {p.s.lat_rad * geo::kDegPerRad, p.s.lon_rad * geo::kDegPerRad, p.s.height_m,
                             p.s.roll_rad * geo::kDegPerRad, p.s.pitch_rad * geo::kDegPerRad,
                             p.s.yaw_rad * geo::kDegPerRad}) {
        AppendNumber(v, text);
      }
    }
    text.push_back('\n');
    summary.angle_only += p.ranged ? 0 : 1;
  }
  summary.written = sightings.size();
  if (!summary.pose_from_trajectory) {
    WriteFileAtomically(output_path, text);
  } else {
    // Joined with the trajectory as any events file is (sightings_file.h):
    // the events written beside the output, for as long as the join takes.
    const std::string events_path = output_path + ".klv-events.csv";
    RefuseOutputOverInput(events_path, inputs);
    WriteFileAtomically(events_path, text);
    SightingsOptions join;
    join.format = options.trajectory_format;
    join.max_gap_s = options.max_gap_s;
    join.skip_gaps = options.skip_gaps;
    join.accuracy_path = options.accuracy_path;
    try {
      const SightingsSummary joined = WriteSightings(options.trajectory_path, events_path, output_path, join);
      summary.written = joined.written;
    } catch (const InputError& e) {
      std::filesystem::remove(events_path);
      throw InputError(std::string(e.what()) + " (the events are " + klv_path +
                       "'s sightings: klv_time_s and klv_offset name each one's packet)");
    }
    std::filesystem::remove(events_path);
  }
  if (!options.noise_out_path.empty()) {
    const auto quantisation = QuantisationOf(sightings, !summary.pose_from_trajectory, full_range);
    std::string steady;
    for (const geo::QuantityInfo& info : geo::kQuantities) {
      if (!info.noisy || !quantisation[static_cast<std::size_t>(geo::IndexOf(info.quantity))].steady) continue;
      summary.steady_columns.emplace_back(info.column);
      steady += (steady.empty() ? "" : ", ") + std::string(info.column);
    }
    WriteFileAtomically(options.noise_out_path,
                        "# The noise of " + output_path + " (eocal sightings --klv " + klv_path +
                            "): the given or default sigmas with each KLV field's quantisation added in quadrature:\n"
                            "# step / sqrt(12) for a field that moves over many steps between packets" +
                            (steady.empty() ? std::string(".\n")
                                            : "; half a step for " + steady +
                                                  ", which stay within a step or two from packet to packet\n# (their "
                                                  "quantisation error is then up to half a step in every packet).\n") +
                            NoiseFileText(WithKlvQuantisation(options.noise, quantisation)));
  }
  return summary;
}

}  // namespace eocal::io
