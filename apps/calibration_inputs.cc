#include "calibration_inputs.h"

#include <unordered_map>

#include "eocal/geo/input_error.h"

namespace eocal::apps {

CalibrationInputs ReadCalibrationInputs(const std::string& measurements_path,
                                        const std::string& control_points_path) {
  CalibrationInputs in;
  in.measurements_path = measurements_path;
  in.control_points_path = control_points_path;
  const std::vector<io::ControlPoint> points = io::ReadControlPoints(control_points_path);
  in.control_point_rows = points.size();
  std::unordered_map<std::string, int> index_of;
  for (const io::ControlPoint& p : points) {
    index_of.emplace(p.id, static_cast<int>(in.problem.control_points.size()));
    in.problem.control_points.push_back({p.id, p.position, p.sigma_m.value_or(0.0)});
  }
  io::MeasurementReader reader(measurements_path, {.require_target_id = true});
  io::Measurement m;
  while (reader.Next(m)) {
    ++in.measurement_rows;
    if (m.target_id.empty()) {
      ++in.rows_without_target;
      continue;
    }
    const auto it = index_of.find(m.target_id);
    if (it == index_of.end()) {
      throw InputError(measurements_path + ":" + std::to_string(m.line) + ":" +
                       std::to_string(m.target_id_column) + ": column 'target_id' value '" +
                       m.target_id + "': no control point with this id in " +
                       control_points_path);
    }
    calib::Observation o;
    o.sighting = m.sighting;
    o.control_point = it->second;
    o.line = m.line;
    o.route = m.route;
    o.time_s = m.time_s.value_or(0.0);
    in.problem.observations.push_back(std::move(o));
  }
  return in;
}

}  // namespace eocal::apps
