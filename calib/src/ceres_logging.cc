#include "eocal/calib/ceres_logging.h"

#include <glog/logging.h>

#include <mutex>

namespace eocal::calib {

void InitSolverLogging(const char* program_name) {
  static std::once_flag once;
  std::call_once(once, [program_name] {
    FLAGS_logtostderr = true;  // never write log files beside the user's data
    FLAGS_minloglevel = google::GLOG_WARNING;
    google::InitGoogleLogging(program_name);
  });
}

}  // namespace eocal::calib
