// Elementary rotations, templated on the scalar so that Ceres Jets flow through.
//
// Right-handed and active: RotZ(t) turns a vector by +t about +Z, so
// RotZ(pi/2) * [1 0 0]^T = [0 1 0]^T. These are the matrices of the paper's
// equations (3)-(5):
//
//     RotX(t) = [1 0 0; 0 cos t -sin t; 0 sin t cos t]
//     RotY(t) = [cos t 0 sin t; 0 1 0; -sin t 0 cos t]
//     RotZ(t) = [cos t -sin t 0; sin t cos t 0; 0 0 1]
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace eocal::geo {

template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

/// Rotation by `t` radians about +X.
template <typename T>
Matrix3<T> RotX(const T& t) {
  using std::cos;
  using std::sin;
  const T c = cos(t), s = sin(t);
  Matrix3<T> r;
  r << T(1), T(0), T(0),  //
      T(0), c, -s,        //
      T(0), s, c;
  return r;
}

/// Rotation by `t` radians about +Y.
template <typename T>
Matrix3<T> RotY(const T& t) {
  using std::cos;
  using std::sin;
  const T c = cos(t), s = sin(t);
  Matrix3<T> r;
  r << c, T(0), s,       //
      T(0), T(1), T(0),  //
      -s, T(0), c;
  return r;
}

/// Rotation by `t` radians about +Z.
template <typename T>
Matrix3<T> RotZ(const T& t) {
  using std::cos;
  using std::sin;
  const T c = cos(t), s = sin(t);
  Matrix3<T> r;
  r << c, -s, T(0),  //
      s, c, T(0),    //
      T(0), T(0), T(1);
  return r;
}

}  // namespace eocal::geo
