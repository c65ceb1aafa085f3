// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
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

double castRay(const OccupancyGrid& ground_truth, Point2 origin, double angle_rad, double max_range_m,
               const ScanExtras& extras, bool* no_return) {
  *no_return = false;
  const double dx = std::cos(angle_rad);
  const double dy = std::sin(angle_rad);
  double range = max_range_m;
  int px = 0, py = 0;
  bool first = true;
  traverseRay(ground_truth, origin, angle_rad, max_range_m, [&](int x, int y, double t_enter, double, bool) {
    if (!blocksGroundTruth(ground_truth, x, y)) {
      px = x, py = y, first = false;
      return true;
    }
    range = t_enter;
    if (extras.glass && !first && ground_truth.inBounds(x, y) && (*extras.glass)[ground_truth.index(x, y)]) {
      // The face entered: a step in x crosses a face whose normal is the x axis.
      const double cos_incidence = std::max(x != px ? std::abs(dx) : 0.0, y != py ? std::abs(dy) : 0.0);
      if (cos_incidence < std::cos(extras.glass_min_incidence_rad)) {
        range = max_range_m;
        *no_return = true;
      }
    }
    return false;
  });
  if (extras.disks) {
    for (const Disk& d : *extras.disks) {
      // Nearest crossing of the ray with the circle, when ahead of the origin.
      const double ox = d.c.x - origin.x, oy = d.c.y - origin.y;
      const double along = ox * dx + oy * dy;
      const double off2 = ox * ox + oy * oy - along * along;
      if (off2 > d.r * d.r) continue;
      const double t = std::max(0.0, along - std::sqrt(d.r * d.r - off2));
      if (along + std::sqrt(d.r * d.r - off2) < 0.0) continue;
      if (t < range) {
        range = t;
        *no_return = false;
      }
    }
  }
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
  return scan(ground_truth, pose, ScanExtras{});
}

Scan Lidar::scan(const OccupancyGrid& ground_truth, const Pose2& pose, const ScanExtras& extras) {
  const bool plain = !extras.disks && !extras.glass;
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
    bool no_return = false;
    const double truth =
        plain ? castRay(ground_truth, pose.position(), s.beamAngle(i), params_.range_max_m)
              : castRay(ground_truth, pose.position(), s.beamAngle(i), params_.range_max_m, extras, &no_return);
    if (no_return || truth >= params_.range_max_m) {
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
