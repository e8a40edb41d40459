#include "eocal/geo/rotation.h"

#include "eocal/geo/model.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace eocal::geo {
namespace {

constexpr double kTolerance = 1e-15;
constexpr double kThirtyDeg = std::numbers::pi / 6;
const double kCos30 = std::sqrt(3.0) / 2;  // cos(30 deg); sin(30 deg) = 1/2

void ExpectMatrixNear(const Matrix3<double>& actual, const Matrix3<double>& expected) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(actual(r, c), expected(r, c), kTolerance) << "entry (" << r << ", " << c << ")";
    }
  }
}

TEST(Rotation, RotXOfThirtyDegreesMatchesHandValues) {
  Matrix3<double> expected;
  expected << 1, 0, 0,  //
      0, kCos30, -0.5,  //
      0, 0.5, kCos30;
  ExpectMatrixNear(RotX(kThirtyDeg), expected);
}

TEST(Rotation, RotYOfThirtyDegreesMatchesHandValues) {
  Matrix3<double> expected;
  expected << kCos30, 0, 0.5,  //
      0, 1, 0,                 //
      -0.5, 0, kCos30;
  ExpectMatrixNear(RotY(kThirtyDeg), expected);
}

TEST(Rotation, RotZOfThirtyDegreesMatchesHandValues) {
  Matrix3<double> expected;
  expected << kCos30, -0.5, 0,  //
      0.5, kCos30, 0,           //
      0, 0, 1;
  ExpectMatrixNear(RotZ(kThirtyDeg), expected);
}

TEST(Rotation, QuarterTurnsAreActiveAndRightHanded) {
  const double q = std::numbers::pi / 2;
  // +90 deg about Z takes X to Y, about X takes Y to Z, about Y takes Z to X.
  EXPECT_TRUE((RotZ(q) * Vector3<double>::UnitX()).isApprox(Vector3<double>::UnitY()));
  EXPECT_TRUE((RotX(q) * Vector3<double>::UnitY()).isApprox(Vector3<double>::UnitZ()));
  EXPECT_TRUE((RotY(q) * Vector3<double>::UnitZ()).isApprox(Vector3<double>::UnitX()));
}

TEST(Rotation, ZeroAngleIsIdentityAndInverseIsTranspose) {
  ExpectMatrixNear(RotX(0.0), Matrix3<double>::Identity());
  ExpectMatrixNear(RotY(0.0), Matrix3<double>::Identity());
  ExpectMatrixNear(RotZ(0.0), Matrix3<double>::Identity());
  for (const double t : {-3.0, -0.7, 0.3, std::numbers::pi}) {
    ExpectMatrixNear(RotX(-t), RotX(t).transpose());
    ExpectMatrixNear(RotY(-t), RotY(t).transpose());
    ExpectMatrixNear(RotZ(-t), RotZ(t).transpose());
    EXPECT_NEAR(RotZ(t).determinant(), 1.0, kTolerance);
  }
}

TEST(Rotation, MultipliedOutProductsEqualTheProductsOfElementaryRotations) {
  for (const double z : {-2.9, -0.3, 0.0, 1.1}) {
    for (const double y : {-1.2, 0.0, 0.4}) {
      for (const double x : {-0.8, 0.0, 2.5}) {
        ExpectMatrixNear(RotZYX(z, y, x), RotZ(z) * RotY(y) * RotX(x));
      }
      ExpectMatrixNear(RotZY(z, y), RotZ(z) * RotY(y));
    }
  }
}

}  // namespace
}  // namespace eocal::geo
