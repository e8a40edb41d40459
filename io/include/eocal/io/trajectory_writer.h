// Writing a POS trajectory in either format TrajectoryReader reads
// (docs/command_line.md, sightings), one record at a time, atomically: what
// `eocal simulate --raw` writes, and the benchmarks' synthetic SBETs.
#pragma once

#include <memory>
#include <string>

#include "eocal/geo/trajectory.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/trajectory_file.h"

namespace eocal::io {

struct TrajectoryWriterOptions {
  /// SBET: the wander angle written in every record (rad); the platform
  /// heading is then the true heading plus it, as an Applanix wander-azimuth
  /// frame has it. CSV has no wander angle.
  double sbet_wander_rad = 0;
};

class TrajectoryWriter {
 public:
  /// Starts `path` (the file appears only at Commit). `format` is kCsv or
  /// kSbet; kDetect is std::invalid_argument. Throws InputError when the
  /// folder cannot be written.
  TrajectoryWriter(std::string path, TrajectoryFormat format, TrajectoryWriterOptions options = {});

  /// Appends a record. CSV: section 2 units, numbers in shortest round-trip
  /// form. SBET: 17 little-endian float64; the velocity, acceleration and
  /// angular-rate fields are 0 (eocal derives what it needs from the
  /// positions and attitudes).
  void Append(const geo::PoseRecord& record);

  /// Writes the file into place.
  void Commit();

  std::size_t records() const { return records_; }

 private:
  void Flush();

  AtomicOutputFile file_;
  TrajectoryFormat format_;
  TrajectoryWriterOptions options_;
  std::string pending_;
  std::size_t records_ = 0;
};

}  // namespace eocal::io
