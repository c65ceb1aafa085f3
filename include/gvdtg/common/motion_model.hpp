// SPDX-License-Identifier: BSD-3-Clause
// The robot's motion limits and the time a path takes under them: one model that the simulator's
// controller, the planners' costs and the reference tour can share.
#pragma once

#include <vector>

#include "gvdtg/common/types.hpp"

namespace gvdtg {

/// Speed and turn-rate limits of a differential-drive robot.
struct MotionLimits {
  double v_max_mps = 0.3;        ///< forward speed limit [m/s], finite and > 0
  double omega_max_radps = 0.3;  ///< turn rate limit [rad/s], finite and > 0
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
};

/// What driving a polyline costs when every leg is driven straight at v_max and every heading
/// change is turned in place at ω_max (a lower bound for a real controller, which also slows).
struct PathTime {
  double length_m = 0.0;  ///< sum of the leg lengths [m]
  double turn_rad = 0.0;  ///< sum of |heading change| at the vertices, from the start heading [rad]
  double drive_s = 0.0;   ///< length / v_max [s]
  double turn_s = 0.0;    ///< turn / ω_max [s]
  double total_s() const { return drive_s + turn_s; }
};

/// The PathTime of `path` (world points, the first where the robot stands) for a robot facing
/// `start_yaw`. Legs shorter than 1e-12 m keep the heading.
PathTime pathTime(const std::vector<Point2>& path, double start_yaw, const MotionLimits& limits);

}  // namespace gvdtg
