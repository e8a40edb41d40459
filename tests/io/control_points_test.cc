#include "eocal/io/control_points.h"
#include "eocal/geo/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

using geo::kRadPerDeg;

TEST(ControlPoints, ReadsPositionsAndOptionalSigma) {
  TempDir dir;
  const std::string p = dir.Write("g.csv",
                                  "lon_deg,id,lat_deg,height_m,sigma_m,surveyor\n"
                                  "124.5797389,P1,44.9517639,155,0.2,A\n"
                                  "124.5818472,P2,44.9517556,155,,B\n");
  const std::vector<ControlPoint> points = ReadControlPoints(p);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].id, "P1");
  EXPECT_DOUBLE_EQ(points[0].position.lat_rad, 44.9517639 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(points[0].position.lon_rad, 124.5797389 * kRadPerDeg);
  EXPECT_EQ(points[0].position.height_m, 155);
  EXPECT_EQ(points[0].sigma_m, 0.2);
  EXPECT_FALSE(points[1].sigma_m.has_value());
  EXPECT_EQ(points[1].line, 3u);
}

TEST(ControlPoints, WriteThenReadGivesTheSamePoints) {
  TempDir dir;
  const std::vector<ControlPoint> points = {{"P1", {0.78, 2.17, 155.25}, 0.2, 0},
                                            {"P2", {-0.1, -3.0, -12}, std::nullopt, 0}};
  WriteControlPoints(dir / "g.csv", points);
  const std::vector<ControlPoint> back = ReadControlPoints(dir / "g.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].position.lat_rad, 0.78);
  EXPECT_EQ(back[0].position.height_m, 155.25);
  EXPECT_EQ(back[0].sigma_m, 0.2);
  EXPECT_FALSE(back[1].sigma_m.has_value());
}

TEST(ControlPoints, DuplicateIdNamesBothLines) {
  TempDir dir;
  const std::string p = dir.Write("g.csv",
                                  "id,lat_deg,lon_deg,height_m\n"
                                  "P1,44.9,124.5,155\n"
                                  "# resurveyed\n"
                                  "P1,44.9,124.6,155\n");
  EXPECT_EQ(InputErrorOf([&] { ReadControlPoints(p); }),
            p + ":4:1: column 'id' value 'P1': duplicate id, first defined on line 2");
}

TEST(ControlPoints, EmptyIdNegativeSigmaAndBadLatitudeAreRefused) {
  TempDir dir;
  const std::string header = "id,lat_deg,lon_deg,height_m,sigma_m\n";
  const std::string empty_id = dir.Write("a.csv", header + ",44.9,124.5,155,\n");
  EXPECT_EQ(InputErrorOf([&] { ReadControlPoints(empty_id); }),
            empty_id + ":2:1: column 'id' value '': a control point needs an id");
  const std::string negative = dir.Write("b.csv", header + "P1,44.9,124.5,155,-1\n");
  EXPECT_EQ(InputErrorOf([&] { ReadControlPoints(negative); }),
            negative + ":2:19: column 'sigma_m' value '-1': sigma must be >= 0 metres");
  const std::string lat = dir.Write("c.csv", header + "P1,95,124.5,155,\n");
  EXPECT_THAT(InputErrorOf([&] { ReadControlPoints(lat); }),
              HasSubstr(lat + ":2:4: column 'lat_deg' value '95'"));
}

}  // namespace
}  // namespace eocal::io
