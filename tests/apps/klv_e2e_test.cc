// The KLV path end to end: a flight simulated with `simulate --raw --klv`,
// read back by `sightings --klv` from the raw file and from the transport
// stream, against the measurements the simulation wrote, and calibrated
// with --noise-out's noise (Monte Carlo coverage).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/units.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/klv.h"
#include "testing/examples.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/table1_truth.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;
using testing::TempDir;

const std::string kScenario = std::string(EOCAL_SOURCE_DIR) + "/tests/apps/data/klv_flight.yaml";
const std::string kFineNoise = std::string(EOCAL_SOURCE_DIR) + "/tests/apps/data/klv_fine_noise.yaml";
const std::string kCorrelatedFlight = std::string(EOCAL_SOURCE_DIR) + "/examples/correlated_flight.yaml";
const std::string kCorrelatedNoise = std::string(EOCAL_SOURCE_DIR) + "/examples/correlated_noise.yaml";
const std::string kModernNoise = std::string(EOCAL_SOURCE_DIR) + "/examples/noise_modern.yaml";

using Table = std::vector<std::map<std::string, std::string>>;
Table ReadTable(const std::string& path) {
  io::CsvReader csv(path);
  Table rows;
  while (csv.Next()) {
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < csv.columns().size(); ++c) row[csv.columns()[c]] = std::string(csv.field(static_cast<int>(c)));
    rows.push_back(std::move(row));
  }
  return rows;
}
double Num(const std::map<std::string, std::string>& row, const std::string& column) { return std::stod(row.at(column)); }

void Simulate(const TempDir& dir, int seed) {
  ASSERT_THAT(RunEocal({"simulate", kScenario, "-o", dir.path(), "--seed", std::to_string(seed), "--raw", "--klv",
                        "--trajectory-rate-hz", "20"}),
              testing::Succeeded());
}

// Each field of a sighting read from the packets is the measurement the
// simulation wrote, to half its KLV step.
TEST(KlvEndToEnd, SightingsFromRawKlvAndFromTheTransportStreamAreTheMeasurementsWithinQuantisation) {
  TempDir dir;
  Simulate(dir, 601);
  for (const std::string input : {"flight.klv", "flight.ts"}) {
    const auto r = RunEocal({"sightings", "--klv", dir / input, "--control-points", dir / "control_points.csv",
                             "-o", dir / "k.csv"});
    ASSERT_THAT(r, testing::Succeeded()) << input;
    EXPECT_THAT(r.out, HasSubstr("wrote 128 sightings (0 without a laser range) from 128 good UAS Local Set packets"));
    const Table klv = ReadTable(dir / "k.csv"), truth = ReadTable(dir / "measurements.csv");
    ASSERT_EQ(klv.size(), truth.size());
    using io::KlvField;
    using io::KlvStep;
    auto wrap = [](double deg) { return std::fmod(std::fmod(deg, 360) + 360, 360); };
    const double angle_slack = 1e-9;  // decimal printing of degrees
    for (std::size_t i = 0; i < klv.size(); ++i) {
      const auto &k = klv[i], &m = truth[i];
      EXPECT_EQ(k.at("target_id"), m.at("target_id"));
      EXPECT_NEAR(Num(k, "time_s"), Num(m, "time_s"), 1e-6);  // tag 2 counts microseconds
      EXPECT_NEAR(Num(k, "lat_deg"), Num(m, "lat_deg"), KlvStep(KlvField::kSensorLat) / 2 + angle_slack);
      EXPECT_NEAR(Num(k, "lon_deg"), Num(m, "lon_deg"), KlvStep(KlvField::kSensorLon) / 2 + angle_slack);
      EXPECT_NEAR(Num(k, "height_m"), Num(m, "height_m"), KlvStep(KlvField::kSensorEllipsoidHeight) / 2 + 1e-9);
      EXPECT_NEAR(Num(k, "roll_deg"), Num(m, "roll_deg"), KlvStep(KlvField::kPlatformRoll, true) / 2 + angle_slack);
      EXPECT_NEAR(Num(k, "pitch_deg"), Num(m, "pitch_deg"), KlvStep(KlvField::kPlatformPitch, true) / 2 + angle_slack);
      EXPECT_NEAR(wrap(Num(k, "yaw_deg")), wrap(Num(m, "yaw_deg")), KlvStep(KlvField::kPlatformHeading) / 2 + angle_slack);
      EXPECT_NEAR(wrap(Num(k, "gimbal_azimuth_deg")), wrap(Num(m, "gimbal_azimuth_deg")),
                  KlvStep(KlvField::kSensorRelAzimuth) / 2 + angle_slack);
      EXPECT_NEAR(Num(k, "gimbal_pitch_deg"), Num(m, "gimbal_pitch_deg"),
                  KlvStep(KlvField::kSensorRelElevation) / 2 + angle_slack);
      EXPECT_NEAR(Num(k, "range_m"), Num(m, "range_m"), KlvStep(KlvField::kSlantRange) / 2 + 1e-9);
    }
  }
}

TEST(KlvEndToEnd, JoinedWithTheTrajectoryTheyAreTheEventsJoinedWithIt) {
  TempDir dir;
  Simulate(dir, 602);
  ASSERT_THAT(RunEocal({"sightings", "--klv", dir / "flight.ts", "--trajectory", dir / "trajectory.csv",
                        "--control-points", dir / "control_points.csv", "-o", dir / "k.csv"}),
              testing::Succeeded());
  ASSERT_THAT(RunEocal({"sightings", "--events", dir / "events.csv", "--trajectory", dir / "trajectory.csv", "-o",
                        dir / "e.csv"}),
              testing::Succeeded());
  const Table klv = ReadTable(dir / "k.csv"), events = ReadTable(dir / "e.csv");
  ASSERT_EQ(klv.size(), events.size());
  for (std::size_t i = 0; i < klv.size(); ++i) {
    // Tag 2 counts microseconds: the times differ by up to half of one,
    // which at 60 m/s moves the platform 3e-5 m (3e-10 deg) and turns it
    // by its rate times 0.5e-6 s.
    for (const char* c : {"lat_deg", "lon_deg"}) EXPECT_NEAR(Num(klv[i], c), Num(events[i], c), 1e-9) << c << " row " << i;
    for (const std::string c : {"roll", "pitch", "yaw"}) {
      const double rate = std::abs(Num(events[i], c + "_rate_dps"));
      EXPECT_NEAR(Num(klv[i], c + "_deg"), Num(events[i], c + "_deg"), 0.6e-6 * rate + 1e-10) << c << " row " << i;
    }
    EXPECT_NEAR(Num(klv[i], "height_m"), Num(events[i], "height_m"), 1e-3);
    EXPECT_NEAR(Num(klv[i], "vel_east_mps"), Num(events[i], "vel_east_mps"), 1e-3);
    EXPECT_NEAR(Num(klv[i], "range_m"), Num(events[i], "range_m"), io::KlvStep(io::KlvField::kSlantRange) / 2 + 1e-9);
  }
}

// With the POS's errors correlated in time (examples/correlated_flight.yaml:
// the trajectory carries them, trajectory.smrmsg says how large): joined
// with --accuracy, each row has the POS sigmas the events' join gives it.
TEST(KlvEndToEnd, JoinedWithTheTrajectoryAndItsAccuracyEachRowHasTheEventsJoinsSigmas) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"simulate", kCorrelatedFlight, "-o", dir.path(), "--seed", "603", "--raw", "--klv",
                        "--trajectory-rate-hz", "20"}),
              testing::Succeeded());
  ASSERT_THAT(RunEocal({"sightings", "--klv", dir / "flight.klv", "--trajectory", dir / "trajectory.csv", "--accuracy",
                        dir / "trajectory.smrmsg", "--control-points", dir / "control_points.csv", "-o", dir / "k.csv"}),
              testing::Succeeded());
  ASSERT_THAT(RunEocal({"sightings", "--events", dir / "events.csv", "--trajectory", dir / "trajectory.csv",
                        "--accuracy", dir / "trajectory.smrmsg", "-o", dir / "e.csv"}),
              testing::Succeeded());
  const Table klv = ReadTable(dir / "k.csv"), events = ReadTable(dir / "e.csv");
  ASSERT_EQ(klv.size(), events.size());
  ASSERT_GT(klv.size(), 1000u);
  for (std::size_t i = 0; i < klv.size(); ++i) {
    // The sigmas change over seconds; the two times differ by half a microsecond at most.
    for (const char* c : {"sigma_north_m", "sigma_east_m", "sigma_down_m", "sigma_roll_deg", "sigma_pitch_deg",
                          "sigma_yaw_deg"}) {
      ASSERT_TRUE(klv[i].count(c)) << c;
      EXPECT_NEAR(Num(klv[i], c), Num(events[i], c), 1e-6 * Num(events[i], c)) << c << " row " << i;
    }
  }
  // Without a trajectory the pose is the packets', whose accuracy KLV does not record.
  EXPECT_THAT(RunEocal({"sightings", "--klv", dir / "flight.klv", "--accuracy", dir / "trajectory.smrmsg",
                        "--control-points", dir / "control_points.csv", "-o", dir / "x.csv"}),
              testing::RefusedAsBadInput("--accuracy is the trajectory's accuracy"));
}

// 40 flights at 10 Hz with the POS's errors correlated in time (tau 300 s
// and 100 s), each calibrated from its KLV recording (the pose from the
// packets) with --noise-out's noise, which keeps the given file's
// correlation times: mean Mahalanobis^2 of the five angles 5 (band 3 sd of
// the mean of 40, 1.5). The same flights calibrated with the instrument's
// sigmas taken as independent claim a std ten times too small.
TEST(KlvEndToEnd, WithThePosCorrelatedInTimeACalibrationFromTheRecordingClaimsTheSpreadItHas) {
  const double truth_deg[] = {0.206, -0.198, -0.098, 0.061, 0.097};  // examples/correlated_flight.yaml
  const geo::Term terms[] = {geo::Term::kPosYaw, geo::Term::kPosPitch, geo::Term::kPosRoll, geo::Term::kGimbalAzimuth,
                             geo::Term::kGimbalPitch};
  constexpr int kFlights = 40;
  double honest = 0, white = 0;
  for (int k = 0; k < kFlights; ++k) {
    TempDir dir;
    ASSERT_THAT(RunEocal({"simulate", kCorrelatedFlight, "-o", dir.path(), "--seed", std::to_string(5000 + k), "--raw",
                          "--klv", "--trajectory-rate-hz", "20"}),
                testing::Succeeded());
    ASSERT_THAT(RunEocal({"sightings", "--klv", dir / "flight.klv", "--control-points", dir / "control_points.csv",
                          "--noise", kCorrelatedNoise, "--noise-out", dir / "noise.yaml", "-o", dir / "k.csv"}),
                testing::Succeeded());
    for (const auto& [noise, sum] : {std::pair<std::string, double*>{dir / "noise.yaml", &honest},
                                     std::pair<std::string, double*>{kModernNoise, &white}}) {
      ASSERT_THAT(RunEocal({"calibrate", "--measurements", dir / "k.csv", "--control-points", dir / "control_points.csv",
                            "--noise", noise, "-o", dir / "c.yaml"}),
                  testing::Succeeded());
      const io::CalibrationFile c = io::ReadCalibrationFile(dir / "c.yaml");
      ASSERT_EQ(c.estimated.size(), 5u);
      Eigen::VectorXd error(5);
      for (int k = 0; k < 5; ++k) {
        const auto at = std::find(c.estimated.begin(), c.estimated.end(), terms[k]) - c.estimated.begin();
        ASSERT_LT(at, 5);
        error[at] = geo::At(c.values, terms[k]) - truth_deg[k] * geo::kRadPerDeg;
      }
      *sum += error.dot(c.Covariance()->ldlt().solve(error));
    }
  }
  std::printf("mean Mahalanobis^2 over %d flights: %.2f with --noise-out's noise, %.1f with independent sigmas\n",
              kFlights, honest / kFlights, white / kFlights);
  EXPECT_NEAR(honest / kFlights, 5, 3 * std::sqrt(10.0 / kFlights));
  EXPECT_GT(white / kFlights, 5 * 20) << "the independent sigmas' claim is not too small";
}

// 40 flights, each calibrated from its KLV recording with --noise-out's
// noise: the five angles' error, whitened by the covariance the file
// states, has mean Mahalanobis^2 5 (chi-square 5: the mean of 40 has sd
// sqrt(10 / 40) = 0.5; band 3 sd). The flight's heading and height are
// finer than KLV's steps: a calibration with the instrument noise alone
// claims too little.
TEST(KlvEndToEnd, ACalibrationFromTheRecordingClaimsTheSpreadItHas) {
  const geo::SensorVector truth = testing::Table1Truth();
  constexpr int kFlights = 40;
  double sum = 0;
  for (int k = 0; k < kFlights; ++k) {
    TempDir dir;
    Simulate(dir, 2000 + k);
    ASSERT_THAT(RunEocal({"sightings", "--klv", dir / "flight.klv", "--control-points", dir / "control_points.csv",
                          "--noise", kFineNoise, "--noise-out", dir / "noise.yaml", "-o", dir / "k.csv"}),
                testing::Succeeded());
    ASSERT_THAT(RunEocal({"calibrate", "--measurements", dir / "k.csv", "--control-points", dir / "control_points.csv",
                          "--noise", dir / "noise.yaml", "-o", dir / "c.yaml"}),
                testing::Succeeded());
    const io::CalibrationFile c = io::ReadCalibrationFile(dir / "c.yaml");
    const Eigen::MatrixXd covariance = *c.Covariance();
    Eigen::VectorXd error(static_cast<Eigen::Index>(c.estimated.size()));
    for (std::size_t i = 0; i < c.estimated.size(); ++i) {
      error[static_cast<Eigen::Index>(i)] = geo::At(c.values, c.estimated[i]) - geo::At(truth, c.estimated[i]);
    }
    ASSERT_EQ(error.size(), 5);
    sum += error.dot(covariance.ldlt().solve(error));
  }
  EXPECT_NEAR(sum / kFlights, 5, 3 * std::sqrt(10.0 / kFlights));
}

TEST(KlvEndToEnd, BrokenPacketsAreSkippedCountedAndListed) {
  TempDir dir;
  Simulate(dir, 603);
  std::ifstream in(dir / "flight.klv", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes[40] ^= 0x5A;                       // inside the first packet: its checksum fails
  bytes.resize(bytes.size() - 7);          // the last is cut off
  std::ofstream(dir / "broken.klv", std::ios::binary) << bytes;
  const auto r = RunEocal({"sightings", "--klv", dir / "broken.klv", "--control-points", dir / "control_points.csv",
                           "-o", dir / "k.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("wrote 126 sightings"));
  EXPECT_THAT(r.err, HasSubstr("2 packets of"));
  EXPECT_THAT(r.err, HasSubstr(" 0: checksum"));
  EXPECT_THAT(r.err, HasSubstr("runs past the end"));
  // Nothing good at all: bad input.
  std::ofstream(dir / "garbage.klv", std::ios::binary) << std::string(1000, '\x06');
  EXPECT_THAT(RunEocal({"sightings", "--klv", dir / "garbage.klv", "--control-points", dir / "control_points.csv",
                        "-o", dir / "g.csv"}),
              testing::RefusedAsBadInput("no UAS Local Set packet with a good checksum"));
}

TEST(KlvEndToEnd, APacketWithOnlyTheAltitudeAboveSeaLevelNeedsTheGeoidSeparation) {
  TempDir dir;
  using io::KlvField;
  std::vector<io::KlvItem> items = {
      io::EncodeKlvField(KlvField::kTime, 1.7e9),          io::EncodeKlvField(KlvField::kPlatformHeading, 90),
      io::EncodeKlvField(KlvField::kPlatformPitch, 0),     io::EncodeKlvField(KlvField::kPlatformRoll, 0),
      io::EncodeKlvField(KlvField::kSensorLat, 45.0),      io::EncodeKlvField(KlvField::kSensorLon, 10.0),
      io::EncodeKlvField(KlvField::kSensorTrueAlt, 3000),  io::EncodeKlvField(KlvField::kSensorRelAzimuth, 0),
      io::EncodeKlvField(KlvField::kSensorRelElevation, -90), io::EncodeKlvField(KlvField::kSlantRange, 2700),
      io::EncodeKlvField(KlvField::kGenericFlag, 1)};
  const std::vector<std::uint8_t> packet = io::EncodeKlvPacket(items);
  std::ofstream(dir / "msl.klv", std::ios::binary).write(reinterpret_cast<const char*>(packet.data()),
                                                          static_cast<std::streamsize>(packet.size()));
  const std::string cp = dir.Write("cp.csv", "id,lat_deg,lon_deg,height_m\nP,45,10,300\n");
  EXPECT_THAT(RunEocal({"sightings", "--klv", dir / "msl.klv", "--control-points", cp, "-o", dir / "k.csv"}),
              testing::RefusedAsBadInput("give --geoid-separation-m"));
  const auto r = RunEocal({"sightings", "--klv", dir / "msl.klv", "--control-points", cp, "--geoid-separation-m", "47",
                           "-o", dir / "k.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  const Table rows = ReadTable(dir / "k.csv");
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_NEAR(Num(rows[0], "height_m"), 3047, io::KlvStep(KlvField::kSensorTrueAlt));
  EXPECT_EQ(rows[0].at("target_id"), "P");
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// examples/klv_flight/README.md's demo: the recording to a calibration
// whose angles hold the truth within 4 sigma.
TEST(KlvEndToEnd, TheExampleRecordingCalibrates) {
  TempDir dir;
  const std::string example = std::string(EOCAL_SOURCE_DIR) + "/examples/klv_flight/";
  const auto s = RunEocal({"sightings", "--klv", example + "flight.ts", "--control-points",
                           example + "control_points.csv", "--noise",
                           std::string(EOCAL_SOURCE_DIR) + "/examples/noise_modern.yaml", "--noise-out",
                           dir / "noise.yaml", "-o", dir / "m.csv"});
  ASSERT_THAT(s, testing::Succeeded());
  EXPECT_THAT(s.out, HasSubstr("without a laser range"));
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", dir / "m.csv", "--control-points",
                        example + "control_points.csv", "--noise", dir / "noise.yaml", "-o", dir / "c.yaml"}),
              testing::Succeeded());
  const io::CalibrationFile c = io::ReadCalibrationFile(dir / "c.yaml");
  const double truth_deg[] = {0.3, -0.05, 0.2, -0.2, 0.1};  // examples/klv_flight/truth.yaml
  const geo::Term terms[] = {geo::Term::kPosYaw, geo::Term::kPosPitch, geo::Term::kPosRoll, geo::Term::kGimbalAzimuth,
                             geo::Term::kGimbalPitch};
  const Eigen::VectorXd std = c.Covariance()->diagonal().cwiseSqrt();
  for (int k = 0; k < 5; ++k) {
    const auto at = std::find(c.estimated.begin(), c.estimated.end(), terms[k]) - c.estimated.begin();
    EXPECT_NEAR(geo::At(c.values, terms[k]), truth_deg[k] * geo::kRadPerDeg, 4 * std[at]) << k;
  }
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// The committed recording is what its scenario simulates (the raw packets
// byte for byte; the TS holds the same packets, muxed by libavformat).
TEST(KlvEndToEnd, TheExampleRecordingIsWhatItsScenarioSimulates) {
  TempDir dir;
  const std::string example = std::string(EOCAL_SOURCE_DIR) + "/examples/klv_flight/";
  ASSERT_THAT(RunEocal({"simulate", example + "scenario.yaml", "-o", dir.path(), "--raw", "--klv",
                        "--trajectory-rate-hz", "20"}),
              testing::Succeeded());
  EXPECT_EQ(testing::ReadFile(dir / "flight.klv"), testing::ReadFile(example + "flight.klv"));
  EXPECT_EQ(testing::ReadFile(dir / "control_points.csv"), testing::ReadFile(example + "control_points.csv"));
  ASSERT_THAT(RunEocal({"klv", example + "flight.ts", "-o", dir / "ts.csv"}), testing::Succeeded());
  ASSERT_THAT(RunEocal({"klv", dir / "flight.klv", "-o", dir / "raw.csv"}), testing::Succeeded());
  const Table ts = ReadTable(dir / "ts.csv"), raw = ReadTable(dir / "raw.csv");
  ASSERT_EQ(ts.size(), raw.size());
  for (std::size_t i = 0; i < ts.size(); ++i) {
    for (const auto& [column, value] : raw[i]) {
      if (column != "offset") {
        EXPECT_EQ(ts[i].at(column), value) << column << " packet " << i;
      }
    }
  }
}

}  // namespace
}  // namespace eocal
