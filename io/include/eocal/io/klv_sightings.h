// `eocal sightings --klv`: the sightings in a MISB ST 0601 recording
// (docs/command_line.md, sightings; docs/formats.md, KLV).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "eocal/geo/sighting_noise.h"
#include "eocal/io/klv.h"
#include "eocal/io/trajectory_file.h"

namespace eocal::io {

/// What the packets' time (tag 2) counts.
enum class KlvTimeBase {
  kMisp,  ///< MISP time (ST 0603): seconds since 1970 without leap seconds, GPS + 10.999918 s
  kUtc,   ///< POSIX UTC, as older producers wrote it
};

/// GPS time less UTC (s) at the POSIX UTC time `utc_s`: the leap seconds
/// since GPS's epoch (IERS Bulletin C; 18 since 2017-01-01).
int GpsMinusUtcSeconds(double utc_s);

/// A packet's time as seconds of the GPS week (what an SBET records). With
/// kUtc, `leap_seconds` (GPS - UTC) when given, else the table's at that
/// time.
double GpsSecondsOfWeek(double klv_time_s, KlvTimeBase base, std::optional<int> leap_seconds = std::nullopt);
/// The inverse, for a producer (simulate --klv): MISP time of `seconds_of_week`
/// in GPS week `gps_week`.
double MispTimeOf(double seconds_of_week, int gps_week);

struct KlvSightingsOptions {
  KlvFormat format = KlvFormat::kDetect;
  /// Not empty: the pose from this trajectory at each packet's time (GPS
  /// seconds of the week) instead of from the packets.
  std::string trajectory_path;
  TrajectoryFormat trajectory_format = TrajectoryFormat::kDetect;
  double max_gap_s = 0.1;
  bool skip_gaps = false;
  /// Not empty (with trajectory_path): the trajectory's accuracy file,
  /// each row's POS sigmas interpolated to its time (as for an events file).
  std::string accuracy_path;
  KlvTimeBase time_base = KlvTimeBase::kMisp;
  std::optional<int> leap_seconds;
  /// Added to tag 15 (above mean sea level) when a packet has no tag 75.
  std::optional<double> geoid_separation_m;
  /// One of the two: windows (start_s, end_s, target_id in the packets'
  /// time) or control points with a gate.
  std::string targets_path;
  std::string control_points_path;
  double gate_m = 150;
  /// Not empty: the noise file to write, `noise` with each field's
  /// quantisation added in quadrature.
  std::string noise_out_path;
  geo::SightingNoise noise;
};

struct KlvSightingsSummary {
  KlvScan scan;                     ///< the packets and the defects
  std::size_t written = 0;          ///< sightings written
  std::size_t angle_only = 0;       ///< of them without a laser range
  std::size_t incomplete = 0;       ///< good packets without the fields a sighting needs
  std::size_t outside_targets = 0;  ///< good packets in no target window, or gated to no control point
  std::size_t ambiguous = 0;        ///< gated to two control points or more
  bool pose_from_trajectory = false;
  /// The quantities steady between packets, whose quantisation --noise-out
  /// took as half a step, by column name.
  std::vector<std::string> steady_columns;
};

/// Reads `klv_path` and writes its sightings to `output_path` (atomically):
/// time_s (GPS seconds of the week), klv_time_s, klv_offset, the pose
/// columns, gimbal_azimuth_deg, gimbal_pitch_deg, range_m (empty without a
/// laser range), target_id. Throws InputError for no good packet, a packet
/// with only its MSL altitude without geoid_separation_m, or a bad targets
/// or control points file.
KlvSightingsSummary WriteKlvSightings(const std::string& klv_path, const std::string& output_path,
                                      const KlvSightingsOptions& options);

/// How a quantity's KLV quantisation behaves over a recording.
struct KlvQuantisation {
  double step = 0;  ///< internal units
  /// The field barely changes from packet to packet (the median change is
  /// under two steps: a level flight's height): its quantisation error is
  /// nearly the same in every packet, a bias of up to half a step, not a
  /// uniform error of step / sqrt(12) independent per packet.
  bool steady = false;
};

/// `noise` with the quantisation of the KLV fields a sighting takes from
/// the packets added in quadrature: step / sqrt(12) (uniform) for a field
/// that moves over many steps between packets, half a step (its largest)
/// for a steady one. `quantisation` is indexed by geo::IndexOf(Quantity);
/// zero steps add nothing.
geo::SightingNoise WithKlvQuantisation(const geo::SightingNoise& noise,
                                       const std::array<KlvQuantisation, geo::kNumNoisy>& quantisation);

}  // namespace eocal::io
