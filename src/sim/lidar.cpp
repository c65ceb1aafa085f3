// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/lidar.hpp"

#include <limits>

#include "gvdtg/grid/ray_traversal.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::sim {

double castRay(const OccupancyGrid& ground_truth, Point2 origin, double angle_rad, double max_range_m) {
  double range = max_range_m;
  traverseRay(ground_truth, origin, angle_rad, max_range_m, [&](int x, int y, double t_enter, double, bool) {
    if (!blocksGroundTruth(ground_truth, x, y)) return true;
    range = t_enter;
    return false;
  });
  return range;
}

Lidar::Lidar(const LidarParams& params, std::uint64_t seed)
    : params_(params), rng_(seed), noise_(0.0, params.noise_sigma_m > 0.0 ? params.noise_sigma_m : 1.0) {
  params_.validate();
  if (params_.fov_rad >= 2.0 * M_PI - 1e-9) {
    beams_ = static_cast<std::size_t>(std::floor(2.0 * M_PI / params_.angular_step_rad + 1e-9));
    angle_min_ = -M_PI;
  } else {
    beams_ = static_cast<std::size_t>(std::floor(params_.fov_rad / params_.angular_step_rad + 1e-9)) + 1;
    angle_min_ = -0.5 * static_cast<double>(beams_ - 1) * params_.angular_step_rad;
  }
}

Scan Lidar::scan(const OccupancyGrid& ground_truth, const Pose2& pose) {
  Scan s;
  s.pose = pose;
  s.angle_min = angle_min_;
  s.angle_step = params_.angular_step_rad;
  s.range_min = params_.range_min_m;
  s.range_max = params_.range_max_m;
  s.ranges.resize(beams_);
  s.hit.resize(beams_);
  for (std::size_t i = 0; i < beams_; ++i) {
    // One noise draw per beam, hit or not, so the random stream does not depend on the scene.
    const double n = params_.noise_sigma_m > 0.0 ? noise_(rng_) : 0.0;
    const double truth = castRay(ground_truth, pose.position(), s.beamAngle(i), params_.range_max_m);
    if (truth >= params_.range_max_m) {
      s.ranges[i] = static_cast<float>(params_.range_max_m);
      s.hit[i] = 0;
      continue;
    }
    const double measured = std::min(truth + n, params_.range_max_m);
    s.ranges[i] =
        measured < params_.range_min_m ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(measured);
    s.hit[i] = 1;
  }
  return s;
}

}  // namespace gvdtg::sim
