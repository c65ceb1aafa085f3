// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/common/motion_model.hpp"

#include <cmath>
#include <string>

#include "gvdtg/common/error.hpp"

namespace gvdtg {

void MotionLimits::validate() const {
  auto require = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw InvalidParamsError(std::string(name) + " = " + std::to_string(v) + ": must be finite and > 0");
    }
  };
  require(v_max_mps, "v_max_mps");
  require(omega_max_radps, "omega_max_radps");
}

PathTime pathTime(const std::vector<Point2>& path, double start_yaw, const MotionLimits& limits) {
  PathTime t;
  double heading = start_yaw;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double dx = path[k].x - path[k - 1].x;
    const double dy = path[k].y - path[k - 1].y;
    const double len = std::hypot(dx, dy);
    if (len < 1e-12) continue;
    const double h = std::atan2(dy, dx);
    t.turn_rad += std::fabs(wrapAngle(h - heading));
    heading = h;
    t.length_m += len;
  }
  t.drive_s = t.length_m / limits.v_max_mps;
  t.turn_s = t.turn_rad / limits.omega_max_radps;
  return t;
}

}  // namespace gvdtg
