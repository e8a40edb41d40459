// eocal sightings' join: a trajectory (CSV or SBET) and events into a
// measurements file; every bad input named by file and line or record.
#include "eocal/io/sightings_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "eocal/geo/units.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::ReadFile;
using testing::TempDir;
using geo::kRadPerDeg;

// A 100 Hz trajectory of a slow turn through north over [0, 10] s: yaw from
// 350 deg at 3 deg/s, rolling 20 deg sin(t), climbing 2 m/s.
struct State {
  double lat_deg, lon_deg, height_m, roll_deg, pitch_deg, yaw_deg;
};
State TrueState(double t) {
  const double yaw = 350 + 3 * t;
  return {44.95 + 1e-5 * t, 124.58 + 2e-5 * std::sin(0.1 * t), 3000 + 2 * t, 20 * std::sin(t), 1.5,
          std::fmod(yaw, 360)};
}

// Record times at `hz` over [0, end_s], none in (gap_from, gap_to).
std::vector<double> RecordTimes(int hz = 100, double end_s = 10, double gap_from = -1, double gap_to = -1) {
  std::vector<double> times;
  for (int k = 0; k <= end_s * hz; ++k) {
    const double t = k / static_cast<double>(hz);  // k / 100 is the decimal's nearest double
    if (t > gap_from && t < gap_to) continue;
    times.push_back(t);
  }
  return times;
}

std::string TrajectoryCsv(const std::vector<double>& times) {
  std::string text = "time_s,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,quality\n";
  for (const double t : times) {
    const State x = TrueState(t);
    for (const double v : {t, x.lat_deg, x.lon_deg, x.height_m, x.roll_deg, x.pitch_deg, x.yaw_deg}) {
      AppendDouble(v, text);
      text.push_back(',');
    }
    text += "1\n";
  }
  return text;
}

// An SBET of the same states, with a wander angle of 12 deg: platform
// heading = true heading + wander.
std::string TrajectorySbet(const std::vector<double>& times) {
  std::string bytes;
  for (const double t : times) {
    const State x = TrueState(t);
    const double wander = 12 * kRadPerDeg;
    const double record[17] = {t, x.lat_deg * kRadPerDeg, x.lon_deg * kRadPerDeg, x.height_m, 1, 2, 3,
                               x.roll_deg * kRadPerDeg, x.pitch_deg * kRadPerDeg, x.yaw_deg * kRadPerDeg + wander,
                               wander, 0, 0, 0, 0, 0, 0};
    static_assert(std::endian::native == std::endian::little, "the test writes little-endian SBETs as is");
    bytes.append(reinterpret_cast<const char*>(record), sizeof record);
  }
  return bytes;
}

// Events at `times`, in that order: row i has note e<i>.
std::string EventsCsv(const std::vector<double>& times) {
  std::string text = "note,time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,target_id\n";
  for (std::size_t i = 0; i < times.size(); ++i) {
    text += 'e';  // (not "e" + to_string: GCC 12 warns falsely, -Wrestrict)
    text += std::to_string(i);
    text += ',';
    AppendDouble(times[i], text);
    text += ",10,45,5000,P\n";
  }
  return text;
}

std::vector<double> ShuffledEventTimes(int n) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 10);
  std::vector<double> times(n);
  for (double& t : times) t = u(rng);
  return times;
}

TEST(WriteSightings, EventsInAnyOrderComeOutInTheirOwnOrderAtTheTrajectorysStateAtTheirTime) {
  TempDir dir;
  const std::vector<double> times = ShuffledEventTimes(300);
  const std::string trajectory = dir.Write("t.csv", TrajectoryCsv(RecordTimes()));
  const std::string events = dir.Write("e.csv", EventsCsv(times));
  const SightingsSummary s = WriteSightings(trajectory, events, dir / "m.csv");
  EXPECT_EQ(s.events, 300u);
  EXPECT_EQ(s.written, 300u);
  EXPECT_EQ(s.records, 1001u);
  EXPECT_EQ(s.format, TrajectoryFormat::kCsv);
  CsvReader out(dir / "m.csv");
  EXPECT_EQ(out.header_text(),
            "note,time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,target_id,lat_deg,lon_deg,height_m,roll_deg,"
            "pitch_deg,yaw_deg,vel_north_mps,vel_east_mps,vel_down_mps,roll_rate_dps,pitch_rate_dps,yaw_rate_dps");
  const int lat = out.RequireColumn("lat_deg"), height = out.RequireColumn("height_m"),
            roll = out.RequireColumn("roll_deg"), yaw = out.RequireColumn("yaw_deg"),
            down = out.RequireColumn("vel_down_mps"), roll_rate = out.RequireColumn("roll_rate_dps"),
            yaw_rate = out.RequireColumn("yaw_rate_dps");
  for (std::size_t i = 0; i < times.size(); ++i) {
    ASSERT_TRUE(out.Next());
    ASSERT_EQ(out.field(0).substr(0, 1), "e");  // (a whole "e" + to_string: GCC 12 warns falsely)
    ASSERT_EQ(out.field(0).substr(1), std::to_string(i));
    const State x = TrueState(times[i]);
    // At 100 Hz the interpolants are far closer than these (geo/README.md).
    EXPECT_NEAR(out.Number(lat), x.lat_deg, 1e-9);
    EXPECT_NEAR(out.Number(height), x.height_m, 1e-4);
    EXPECT_NEAR(out.Number(roll), x.roll_deg, 1e-3);
    double yaw_error = out.Number(yaw) - x.yaw_deg;
    yaw_error -= 360 * std::round(yaw_error / 360);
    EXPECT_NEAR(yaw_error, 0, 1e-3);
    EXPECT_GE(out.Number(yaw), 0);
    EXPECT_LT(out.Number(yaw), 360);
    EXPECT_NEAR(out.Number(down), -2, 1e-3);
    EXPECT_NEAR(out.Number(roll_rate), 20 * std::cos(times[i]), 1e-2);
    EXPECT_NEAR(out.Number(yaw_rate), 3, 1e-3);
  }
  EXPECT_FALSE(out.Next());
}

TEST(WriteSightings, EventsInTimeOrderWrittenAsTheyAreJoinedMatchTheSameEventsInReverse) {
  // In time order the rows are written as they are joined (nothing kept);
  // reversed they are kept and written at the end: the same values.
  TempDir dir;
  std::vector<double> times = ShuffledEventTimes(500);
  std::sort(times.begin(), times.end());
  const std::vector<double> reversed(times.rbegin(), times.rend());
  const std::string trajectory = dir.Write("t.out", TrajectorySbet(RecordTimes()));
  WriteSightings(trajectory, dir.Write("sorted.csv", EventsCsv(times)), dir / "a.csv");
  WriteSightings(trajectory, dir.Write("reversed.csv", EventsCsv(reversed)), dir / "b.csv");
  std::vector<std::string> a, b;
  for (const auto& [path, rows] : {std::pair{dir / "a.csv", &a}, std::pair{dir / "b.csv", &b}}) {
    CsvReader csv(path);
    const int first = csv.RequireColumn("lat_deg");
    while (csv.Next()) {
      std::string values;
      for (int k = first; k < first + 12; ++k) values.append(csv.field(k)).append(",");
      rows->push_back(values);
    }
  }
  ASSERT_EQ(a.size(), 500u);
  ASSERT_EQ(b.size(), 500u);
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[a.size() - 1 - k]) << "event " << k;
}

TEST(WriteSightings, SortByTimeWritesEachEventsRowInTimeOrderTiesInFileOrder) {
  TempDir dir;
  std::vector<double> times = ShuffledEventTimes(300);
  for (int k = 0; k < 30; ++k) times[10 * k + 5] = times[10 * k];  // 30 ties
  const std::string trajectory = dir.Write("t.out", TrajectorySbet(RecordTimes()));
  const std::string events = dir.Write("e.csv", EventsCsv(times));
  WriteSightings(trajectory, events, dir / "kept.csv");
  SightingsOptions options;
  options.sort_by_time = true;
  const SightingsSummary s = WriteSightings(trajectory, events, dir / "sorted.csv", options);
  EXPECT_EQ(s.written, 300u);
  EXPECT_GT(s.first_line_back_in_time, 0u) << "the events still came unsorted";
  // Each event's joined row, by its note, from the file in the events' order.
  std::map<std::string, std::string> kept;
  auto row_of = [](const CsvReader& csv) {
    std::string row;
    for (std::size_t k = 1; k < csv.columns().size(); ++k) row.append(csv.field(static_cast<int>(k))).append(",");
    return row;
  };
  CsvReader a(dir / "kept.csv");
  while (a.Next()) kept[std::string(a.field(0))] = row_of(a);
  CsvReader b(dir / "sorted.csv");
  double last_time = -1;
  int last_index = -1, rows = 0;
  while (b.Next()) {
    ++rows;
    const double t = b.Number(b.RequireColumn("time_s"));
    const int index = std::stoi(std::string(b.field(0).substr(1)));
    ASSERT_GE(t, last_time) << "row " << rows;
    if (t == last_time) {
      EXPECT_GT(index, last_index) << "a tie out of the events file's order";
    }
    EXPECT_EQ(row_of(b), kept[std::string(b.field(0))]) << "event " << index << " joined differently";
    last_time = t;
    last_index = index;
  }
  EXPECT_EQ(rows, 300);
}

TEST(WriteSightings, AnSbetAndACsvOfTheSameTrajectoryGiveTheSameSightings) {
  TempDir dir;
  const std::vector<double> records = RecordTimes();
  const std::string csv = dir.Write("t.csv", TrajectoryCsv(records));
  const std::string sbet = dir.Write("t.out", TrajectorySbet(records));
  const std::string events = dir.Write("e.csv", EventsCsv(ShuffledEventTimes(200)));
  EXPECT_EQ(WriteSightings(sbet, events, dir / "from_sbet.csv").format, TrajectoryFormat::kSbet);
  WriteSightings(csv, events, dir / "from_csv.csv");
  // Forced, the same.
  SightingsOptions forced;
  forced.format = TrajectoryFormat::kSbet;
  WriteSightings(sbet, events, dir / "forced.csv", forced);
  EXPECT_EQ(ReadFile(dir / "forced.csv"), ReadFile(dir / "from_sbet.csv"));
  CsvReader a(dir / "from_sbet.csv"), b(dir / "from_csv.csv");
  const int first = a.RequireColumn("lat_deg");
  int rows = 0;
  while (a.Next() && b.Next()) {
    ++rows;
    // The CSV's degrees, printed and read back, differ from the SBET's
    // radians by a rounding: 1e-12 of each value.
    for (int k = first; k < first + 12; ++k) {
      EXPECT_NEAR(a.Number(k), b.Number(k), 1e-9 * (1 + std::abs(b.Number(k)))) << a.columns()[k] << " row " << rows;
    }
  }
  EXPECT_EQ(rows, 200);
}

TEST(WriteSightings, AnEventOutsideTheTrajectoryIsBadInputNamingItsLine) {
  TempDir dir;
  const std::string trajectory = dir.Write("t.csv", TrajectoryCsv(RecordTimes()));
  const std::string before = dir.Write("before.csv", EventsCsv({5, -0.5, 7}));
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(trajectory, before, dir / "m.csv"); }),
              HasSubstr(before + ":3: event at -0.5 s is before the trajectory's first record (" + trajectory + ":2"));
  const std::string after = dir.Write("after.csv", EventsCsv({5, 10.5}));
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(trajectory, after, dir / "m.csv"); }),
              HasSubstr(after + ":3: event at 10.5 s is after the trajectory's last record (" + trajectory + ":1002"));
}

TEST(WriteSightings, AnEventInAGapIsBadInputOrWithSkipGapsLeftOutAndListed) {
  TempDir dir;
  // No records between 4 and 4.5 s.
  const std::string trajectory = dir.Write("t.out", TrajectorySbet(RecordTimes(100, 10, 4.0, 4.5)));
  const std::string events = dir.Write("e.csv", EventsCsv({1, 4.2, 6, 4.3}));
  const std::string out = dir.Write("m.csv", "yesterday's\n");
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(trajectory, events, out); }),
              HasSubstr(events + ":3: event at 4.2 s falls in a 0.5 s gap of the trajectory, between " + trajectory +
                        " record 401 (4 s) and " + trajectory + " record 402 (4.5 s)"));
  EXPECT_EQ(ReadFile(out), "yesterday's\n");
  SightingsOptions skip;
  skip.skip_gaps = true;
  const SightingsSummary s = WriteSightings(trajectory, events, out, skip);
  EXPECT_EQ(s.written, 2u);
  EXPECT_EQ(s.skipped_lines, (std::vector<std::size_t>{3, 5}));
  EXPECT_THAT(ReadFile(out), HasSubstr("\ne2,6,"));
  // A wider gap allowed: nothing in a gap.
  SightingsOptions wide;
  wide.max_gap_s = 0.6;
  EXPECT_EQ(WriteSightings(trajectory, events, out, wide).written, 4u);
}

TEST(WriteSightings, ARecordBackInTimeIsBadInputNamingTheRecord) {
  TempDir dir;
  std::vector<double> times = RecordTimes();
  std::swap(times[500], times[501]);
  const std::string events = dir.Write("e.csv", EventsCsv({1}));
  const std::string csv = dir.Write("t.csv", TrajectoryCsv(times));
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(csv, events, dir / "m.csv"); }),
              HasSubstr(csv + ":503:1: column 'time_s' value '5': not after the previous record's 5.01 s"));
  const std::string sbet = dir.Write("t.out", TrajectorySbet(times));
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(sbet, events, dir / "m.csv"); }),
              HasSubstr(sbet + ": record 502 (byte 68136): time 5 s is not after the previous record's 5.01 s"));
}

TEST(WriteSightings, ATruncatedSbetOrANanInARecordIsBadInput) {
  TempDir dir;
  const std::string events = dir.Write("e.csv", EventsCsv({1}));
  std::string bytes = TrajectorySbet(RecordTimes());
  const std::string truncated = dir.Write("cut.out", bytes.substr(0, bytes.size() - 50));
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(truncated, events, dir / "m.csv"); }),
              HasSubstr(truncated + ": 136086 bytes is not a whole number of 136-byte SBET records (1000 and 86 bytes)"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(bytes.data() + 700 * kSbetRecordBytes + 8 * 7, &nan, 8);  // record 701's roll
  const std::string with_nan = dir.Write("nan.out", bytes);
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(with_nan, events, dir / "m.csv"); }),
              HasSubstr(with_nan + ": record 701 (byte 95200): roll is nan"));
}

TEST(WriteSightings, RefusesEventsThatAlreadyHaveAnAppendedColumnAndOutputOverAnInput) {
  TempDir dir;
  const std::string trajectory = dir.Write("t.csv", TrajectoryCsv(RecordTimes()));
  const std::string events =
      dir.Write("e.csv", "time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,yaw_deg\n1,0,45,5000,3\n");
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(trajectory, events, dir / "m.csv"); }),
              HasSubstr(events + ":1: already has a 'yaw_deg' column"));
  const std::string good = dir.Write("g.csv", EventsCsv({1}));
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(trajectory, good, trajectory); }),
              HasSubstr("would overwrite the input"));
  EXPECT_EQ(ReadFile(trajectory), TrajectoryCsv(RecordTimes()));
}

TEST(WriteSightings, WithAnAccuracyFileEachRowGetsItsSigmasAtItsTimeAndCalibrateReadsThem) {
  TempDir dir;
  const std::string trajectory = dir.Write("t.csv", TrajectoryCsv(RecordTimes()));
  const std::string events = dir.Write("e.csv", EventsCsv({2.5, 7.25}));
  // Heading RMS from 0.6 to 1.8 arc-minutes over the flight; a GNSS outage
  // doubles the position's half way.
  const std::string accuracy = dir.Write("a.csv", "time_s,sigma_north_m,sigma_east_m,sigma_down_m,sigma_yaw_deg\n"
                                                  "0,0.02,0.02,0.04,0.01\n5,0.04,0.04,0.08,0.02\n10,0.04,0.04,0.08,0.03\n");
  SightingsOptions options;
  options.accuracy_path = accuracy;
  WriteSightings(trajectory, events, dir / "m.csv", options);
  MeasurementReader reader(dir / "m.csv");
  ASSERT_TRUE(reader.has_row_sigma());
  Measurement m;
  ASSERT_TRUE(reader.Next(m));
  EXPECT_NEAR(m.row_sigma[geo::IndexOf(geo::Quantity::kHeight)], 0.06, 1e-15);     // 2.5 s: half way to 5 s
  EXPECT_NEAR(m.row_sigma[geo::IndexOf(geo::Quantity::kYaw)], 0.015 * kRadPerDeg, 1e-15);
  EXPECT_TRUE(std::isnan(m.row_sigma[geo::IndexOf(geo::Quantity::kRoll)]));  // the CSV has no roll: empty
  // North in metres is latitude's sigma in radians over the meridian's radius.
  EXPECT_NEAR(m.row_sigma[geo::IndexOf(geo::Quantity::kLat)] * 6.37e6, 0.03, 0.03 * 2e-3);
  ASSERT_TRUE(reader.Next(m));
  EXPECT_NEAR(m.row_sigma[geo::IndexOf(geo::Quantity::kYaw)], 0.0245 * kRadPerDeg, 1e-15);
  // An event the accuracy does not cover is bad input.
  const std::string short_accuracy = dir.Write("s.csv", "time_s,sigma_yaw_deg\n0,0.01\n5,0.02\n");
  options.accuracy_path = short_accuracy;
  EXPECT_THAT(InputErrorOf([&] { WriteSightings(trajectory, events, dir / "m2.csv", options); }),
              HasSubstr(events + ":3: event at 7.25 s is outside " + short_accuracy + "'s span (0 to 5 s)"));
}

}  // namespace
}  // namespace eocal::io
