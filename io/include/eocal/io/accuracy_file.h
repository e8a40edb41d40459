// A trajectory's own accuracy over time (`eocal sightings --accuracy`),
// read into the measurements' per-row sigma columns (docs/formats.md):
//
//   - Applanix POSPac's smoothed RMS file ("smrmsg"): records of 10
//     little-endian float64, no header: time (s); north, east, down
//     position RMS (m); north, east, down velocity RMS (m/s); roll, pitch,
//     heading RMS (arc-minutes). The layout PDAL's readers.smrmsg reads.
//   - or a CSV with `time_s` and any of the sigma columns
//     (io::kRowSigmaColumns: sigma_north_m ... sigma_yaw_deg).
//
// Times strictly increasing; every sigma finite and >= 0.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace eocal::io {

/// One record: its time (s) and the six sigmas in the per-row columns'
/// units (metres north, east, down; degrees roll, pitch, yaw), NaN where a
/// CSV has no column.
struct AccuracyRecord {
  double time_s = 0;
  std::array<double, 6> sigma{};
};

/// The bytes of one smrmsg record.
inline constexpr std::size_t kSmrmsgRecordBytes = 10 * sizeof(double);

/// Reads an smrmsg or accuracy CSV (a file whose first line names time_s is
/// a CSV). Throws InputError naming the file and the record (its number
/// and byte offset) or line and column of a bad value.
std::vector<AccuracyRecord> ReadAccuracyFile(const std::string& path);

/// The sigmas at `time_s`, linear between the records around it; false when
/// it is outside their span.
bool AccuracyAt(const std::vector<AccuracyRecord>& records, double time_s, std::array<double, 6>& sigma);

/// Writes `records` as an smrmsg (velocity RMS 0), atomically.
void WriteSmrmsg(const std::string& path, const std::vector<AccuracyRecord>& records);

}  // namespace eocal::io
