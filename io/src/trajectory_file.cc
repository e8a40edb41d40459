#include "eocal/io/trajectory_file.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

using geo::kRadPerDeg;

// SBET records read at a time: 544 KiB.
constexpr std::size_t kSbetRecordsPerRead = 4096;

// The SBET fields eocal uses, by index.
enum SbetField { kTime = 0, kLat = 1, kLon = 2, kAlt = 3, kRoll = 7, kPitch = 8, kHeading = 9, kWander = 10 };

double LittleEndianDouble(const unsigned char* bytes) {
  unsigned char b[8];
  std::memcpy(b, bytes, 8);
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + 8);
  double x;
  std::memcpy(&x, b, 8);
  return x;
}

double WrappedToTurn(double rad) {
  double x = std::fmod(rad, 2 * std::numbers::pi);
  if (x < 0) x += 2 * std::numbers::pi;
  return x >= 2 * std::numbers::pi ? 0.0 : x;
}

// Whether the file starts with a line of text that can be a CSV header: no
// control bytes, and a comment, a time_s column or the seven columns' six
// commas. An SBET's first record is binary: its doubles hold zero bytes
// (the velocities, accelerations and rates, and the low bytes of round
// values) within its first 136 bytes, and the chance that its bytes up to a
// newline are all printable and hold six commas is nil. A CSV that merely
// lacks a column is then CSV, and its missing column is what is reported.
bool LooksLikeCsv(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(path + ": cannot open for reading: " + std::strerror(errno));
  char head[4096];
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  const std::string_view text(head, n);
  std::string_view first_line = text.substr(0, text.find('\n'));
  if (!first_line.empty() && first_line.back() == '\r') first_line.remove_suffix(1);
  for (const char c : first_line) {
    if (c == '\t') continue;
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;  // binary
  }
  if (first_line.empty()) return false;
  return first_line[0] == '#' || first_line.find("time_s") != std::string_view::npos ||
         std::count(first_line.begin(), first_line.end(), ',') >= 6;
}

}  // namespace

std::optional<TrajectoryFormat> TrajectoryFormatFromName(std::string_view name) {
  if (name == "csv") return TrajectoryFormat::kCsv;
  if (name == "sbet") return TrajectoryFormat::kSbet;
  if (name == "detect") return TrajectoryFormat::kDetect;
  return std::nullopt;
}

TrajectoryReader::TrajectoryReader(std::string path, TrajectoryFormat format)
    : path_(std::move(path)), format_(format) {
  if (format_ == TrajectoryFormat::kDetect) {
    format_ = LooksLikeCsv(path_) ? TrajectoryFormat::kCsv : TrajectoryFormat::kSbet;
  }
  if (format_ == TrajectoryFormat::kCsv) {
    csv_ = std::make_unique<CsvReader>(path_);
    time_ = csv_->RequireColumn("time_s");
    lat_ = csv_->RequireColumn("lat_deg");
    lon_ = csv_->RequireColumn("lon_deg");
    height_ = csv_->RequireColumn("height_m");
    roll_ = csv_->RequireColumn("roll_deg");
    pitch_ = csv_->RequireColumn("pitch_deg");
    yaw_ = csv_->RequireColumn("yaw_deg");
    return;
  }
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path_, error);
  if (error) throw InputError(path_ + ": cannot open for reading: " + error.message());
  if (bytes % kSbetRecordBytes != 0) {
    throw InputError(path_ + ": " + std::to_string(bytes) + " bytes is not a whole number of " +
                     std::to_string(kSbetRecordBytes) + "-byte SBET records (" +
                     std::to_string(bytes / kSbetRecordBytes) + " and " + std::to_string(bytes % kSbetRecordBytes) +
                     " bytes): a truncated file, or not an SBET");
  }
  file_ = std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr) throw InputError(path_ + ": cannot open for reading: " + std::strerror(errno));
  buffer_.resize(kSbetRecordsPerRead * kSbetRecordBytes);
}

TrajectoryReader::~TrajectoryReader() {
  if (file_ != nullptr) std::fclose(file_);
}

std::size_t TrajectoryReader::last_position() const {
  return format_ == TrajectoryFormat::kCsv ? csv_->line_number() : records_;
}

std::string TrajectoryReader::Where(std::size_t position) const {
  if (format_ == TrajectoryFormat::kCsv) return path_ + ":" + std::to_string(position);
  return path_ + " record " + std::to_string(position);
}

void TrajectoryReader::FailSbet(const std::string& problem) const {
  throw InputError(path_ + ": record " + std::to_string(records_) + " (byte " +
                   std::to_string((records_ - 1) * kSbetRecordBytes) + "): " + problem);
}

bool TrajectoryReader::Next(geo::PoseRecord& record) {
  const bool more = format_ == TrajectoryFormat::kCsv ? NextCsv(record) : NextSbet(record);
  if (more) last_time_s_ = record.time_s;
  return more;
}

bool TrajectoryReader::NextSbet(geo::PoseRecord& record) {
  if (buffer_next_ == buffer_records_) {
    const std::size_t n = std::fread(buffer_.data(), kSbetRecordBytes, kSbetRecordsPerRead, file_);
    if (n == 0 && std::ferror(file_)) throw InputError(path_ + ": read error: " + std::strerror(errno));
    buffer_records_ = n;
    buffer_next_ = 0;
    if (n == 0) return false;
  }
  const unsigned char* bytes = buffer_.data() + buffer_next_++ * kSbetRecordBytes;
  ++records_;
  auto field = [&](SbetField f) { return LittleEndianDouble(bytes + 8 * f); };
  const struct {
    SbetField index;
    const char* name;
  } used[] = {{kTime, "time"},   {kLat, "latitude"},          {kLon, "longitude"},
              {kAlt, "altitude"}, {kRoll, "roll"},            {kPitch, "pitch"},
              {kHeading, "platform heading"}, {kWander, "wander angle"}};
  for (const auto& u : used) {
    const double x = field(u.index);
    if (!std::isfinite(x)) FailSbet(std::string(u.name) + " is " + FormatDouble(x));
  }
  record.time_s = field(kTime);
  record.position = {field(kLat), field(kLon), field(kAlt)};
  record.roll_rad = field(kRoll);
  record.pitch_rad = field(kPitch);
  record.yaw_rad = WrappedToTurn(field(kHeading) - field(kWander));
  if (std::abs(record.position.lat_rad) > std::numbers::pi / 2) {
    FailSbet("latitude " + FormatDouble(record.position.lat_rad) + " rad is outside [-pi/2, pi/2]");
  }
  if (std::abs(record.roll_rad) > std::numbers::pi / 2 || std::abs(record.pitch_rad) > std::numbers::pi / 2) {
    FailSbet("roll " + FormatDouble(record.roll_rad) + " or pitch " + FormatDouble(record.pitch_rad) +
             " rad beyond +/-90 degrees is not flight");
  }
  if (records_ > 1 && !(record.time_s > last_time_s_)) {
    FailSbet("time " + FormatDouble(record.time_s) + " s is not after the previous record's " +
             FormatDouble(last_time_s_) + " s: records must go forward in time");
  }
  return true;
}

bool TrajectoryReader::NextCsv(geo::PoseRecord& record) {
  if (!csv_->Next()) return false;
  ++records_;
  record.time_s = csv_->Number(time_);
  if (records_ > 1 && !(record.time_s > last_time_s_)) {
    csv_->Fail(time_, "not after the previous record's " + FormatDouble(last_time_s_) +
                          " s: records must go forward in time");
  }
  const double lat_deg = csv_->Number(lat_), lon_deg = csv_->Number(lon_);
  if (std::abs(lat_deg) > 90) csv_->Fail(lat_, "latitude outside [-90, 90] degrees");
  if (lon_deg < -180 || lon_deg >= 360) csv_->Fail(lon_, "longitude outside [-180, 360) degrees");
  record.position = {lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, csv_->Number(height_)};
  const double roll_deg = csv_->Number(roll_), pitch_deg = csv_->Number(pitch_), yaw_deg = csv_->Number(yaw_);
  if (std::abs(roll_deg) > 90) csv_->Fail(roll_, "roll beyond +/-90 degrees is not flight");
  if (std::abs(pitch_deg) > 90) csv_->Fail(pitch_, "pitch beyond +/-90 degrees is not flight");
  if (std::abs(yaw_deg) > 360) csv_->Fail(yaw_, "yaw beyond +/-360 degrees");
  record.roll_rad = roll_deg * kRadPerDeg;
  record.pitch_rad = pitch_deg * kRadPerDeg;
  record.yaw_rad = WrappedToTurn(yaw_deg * kRadPerDeg);
  return true;
}

}  // namespace eocal::io
