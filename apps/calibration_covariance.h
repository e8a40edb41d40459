// A calibration file's estimate as the library takes it: the estimated
// terms and their covariance, from the file's std and correlation.
#pragma once

#include <Eigen/Core>

#include "eocal/calib/sensor_config.h"
#include "eocal/io/calibration_file.h"

namespace eocal::apps {

struct FileCovariance {
  calib::ParameterLayout layout;  ///< the estimated terms (empty: the file has no std)
  Eigen::MatrixXd covariance;     ///< internal units^2, in layout's order
};

/// diag(std) correlation diag(std) over the file's estimated terms (the
/// identity where it has no correlation); empty when it has no std.
inline FileCovariance CovarianceOf(const io::CalibrationFile& file) {
  FileCovariance c;
  if (!file.std || file.estimated.empty()) return c;
  c.layout = calib::ParameterLayout(file.estimated);
  const Eigen::VectorXd sigma = c.layout.Gather(*file.std);
  const Eigen::MatrixXd correlation = file.correlation && file.correlation->rows() == c.layout.size()
                                          ? *file.correlation
                                          : Eigen::MatrixXd(Eigen::MatrixXd::Identity(c.layout.size(), c.layout.size()));
  c.covariance = sigma.asDiagonal() * correlation * sigma.asDiagonal();
  return c;
}

}  // namespace eocal::apps
