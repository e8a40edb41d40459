#include "eocal/io/accuracy_file.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"

namespace eocal::io {

namespace {

constexpr double kDegPerArcMinute = 1.0 / 60.0;

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File Open(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) throw InputError(path + ": cannot open for reading: " + std::strerror(errno));
  return f;
}

// A CSV when the first line names time_s (an smrmsg's first bytes are a
// double's: never that text).
bool IsCsv(const std::string& path) {
  File f = Open(path);
  char head[512];
  const std::size_t n = std::fread(head, 1, sizeof head, f.get());
  const std::string_view text(head, n);
  return text.substr(0, text.find('\n')).find("time_s") != std::string_view::npos;
}

double LittleEndianDouble(const unsigned char* bytes) {
  std::uint64_t bits = 0;
  for (int b = 7; b >= 0; --b) bits = (bits << 8) | bytes[b];
  return std::bit_cast<double>(bits);
}

std::vector<AccuracyRecord> ReadSmrmsg(const std::string& path) {
  File f = Open(path);
  std::vector<AccuracyRecord> records;
  unsigned char record[kSmrmsgRecordBytes];
  std::size_t n = 0;
  while ((n = std::fread(record, 1, kSmrmsgRecordBytes, f.get())) == kSmrmsgRecordBytes) {
    const std::size_t index = records.size();
    const std::string where = path + ": record " + std::to_string(index + 1) + " (byte " +
                              std::to_string(index * kSmrmsgRecordBytes) + ")";
    AccuracyRecord r;
    r.time_s = LittleEndianDouble(record);
    const double rms[6] = {LittleEndianDouble(record + 8), LittleEndianDouble(record + 16),
                           LittleEndianDouble(record + 24), LittleEndianDouble(record + 56),
                           LittleEndianDouble(record + 64), LittleEndianDouble(record + 72)};
    if (!std::isfinite(r.time_s)) throw InputError(where + ": time " + FormatDouble(r.time_s) + " is not finite");
    if (index > 0 && !(r.time_s > records.back().time_s)) {
      throw InputError(where + ": time " + FormatDouble(r.time_s) + " s is not after the record before's (" +
                       FormatDouble(records.back().time_s) + " s)");
    }
    for (int k = 0; k < 6; ++k) {
      if (!(rms[k] >= 0) || !std::isfinite(rms[k])) {
        throw InputError(where + ": " + std::string(kRowSigmaColumns[k].column) + " RMS " + FormatDouble(rms[k]) +
                         " is not a finite value >= 0");
      }
      r.sigma[k] = k < 3 ? rms[k] : rms[k] * kDegPerArcMinute;
    }
    records.push_back(r);
  }
  if (n != 0) {
    throw InputError(path + ": " + std::to_string(records.size() * kSmrmsgRecordBytes + n) +
                     " bytes is not a whole number of " + std::to_string(kSmrmsgRecordBytes) +
                     "-byte smrmsg records (the last is cut short)");
  }
  if (records.empty()) throw InputError(path + ": no smrmsg record");
  return records;
}

std::vector<AccuracyRecord> ReadAccuracyCsv(const std::string& path) {
  CsvReader csv(path);
  const int time = csv.RequireColumn("time_s");
  std::array<int, 6> column{};
  bool any = false;
  for (std::size_t k = 0; k < kRowSigmaColumns.size(); ++k) {
    column[k] = csv.FindColumn(kRowSigmaColumns[k].column).value_or(-1);
    any = any || column[k] >= 0;
  }
  if (!any) {
    throw InputError(path + ":" + std::to_string(csv.header_line_number()) +
                     ": no sigma column (sigma_north_m, sigma_east_m, sigma_down_m, sigma_roll_deg, "
                     "sigma_pitch_deg, sigma_yaw_deg)");
  }
  std::vector<AccuracyRecord> records;
  while (csv.Next()) {
    AccuracyRecord r;
    r.time_s = csv.Number(time);
    if (!records.empty() && !(r.time_s > records.back().time_s)) {
      csv.Fail(time, "not after the line before's time (" + FormatDouble(records.back().time_s) + " s)");
    }
    for (std::size_t k = 0; k < 6; ++k) {
      r.sigma[k] = std::numeric_limits<double>::quiet_NaN();
      if (column[k] < 0) continue;
      r.sigma[k] = csv.Number(column[k]);
      if (r.sigma[k] < 0) csv.Fail(column[k], "a standard deviation must be >= 0");
    }
    records.push_back(r);
  }
  if (records.empty()) throw InputError(path + ": no accuracy row");
  return records;
}

}  // namespace

std::vector<AccuracyRecord> ReadAccuracyFile(const std::string& path) {
  return IsCsv(path) ? ReadAccuracyCsv(path) : ReadSmrmsg(path);
}

bool AccuracyAt(const std::vector<AccuracyRecord>& records, double time_s, std::array<double, 6>& sigma) {
  if (records.empty() || time_s < records.front().time_s || time_s > records.back().time_s) return false;
  const auto after = std::upper_bound(records.begin(), records.end(), time_s,
                                      [](double t, const AccuracyRecord& r) { return t < r.time_s; });
  if (after == records.end()) {
    sigma = records.back().sigma;
    return true;
  }
  const AccuracyRecord& b = *after;
  const AccuracyRecord& a = *(after - 1);
  const double w = (time_s - a.time_s) / (b.time_s - a.time_s);
  for (int k = 0; k < 6; ++k) sigma[k] = a.sigma[k] + w * (b.sigma[k] - a.sigma[k]);
  return true;
}

void WriteSmrmsg(const std::string& path, const std::vector<AccuracyRecord>& records) {
  static_assert(std::endian::native == std::endian::little, "smrmsg records are little-endian doubles");
  std::string bytes;
  bytes.reserve(records.size() * kSmrmsgRecordBytes);
  for (const AccuracyRecord& r : records) {
    const double record[10] = {r.time_s,   r.sigma[0], r.sigma[1], r.sigma[2], 0, 0, 0,
                               r.sigma[3] / kDegPerArcMinute, r.sigma[4] / kDegPerArcMinute,
                               r.sigma[5] / kDegPerArcMinute};
    bytes.append(reinterpret_cast<const char*>(record), sizeof record);
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace eocal::io
