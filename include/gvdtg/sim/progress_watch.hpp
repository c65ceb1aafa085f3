// SPDX-License-Identifier: BSD-3-Clause
// The no-progress watch shared by the episode loop and the ROS simulator node.
#pragma once

#include <algorithm>
#include <cmath>

#include "gvdtg/common/types.hpp"

namespace gvdtg::sim {

/// Steps of `dt` in `seconds`, at least one.
inline long stepsFor(double seconds, double dt) {
  return std::max(1L, std::lround(seconds / dt));
}

/// Watches the robot for progress in fixed steps: moving `distance_m` from where the watch last
/// started, or turning `turn_rad` (net) from the heading it had then, is progress. A window of
/// `window_steps` without either is a stall.
///
/// Turning counts because a unicycle turning on the spot towards a goal behind it (π at 0.3 rad/s
/// is 10.5 s) is on its way, but only for one full turn since the robot last moved: a robot that
/// spins for good is stalled too. A change of goal does not restart the watch: a planner whose
/// goal flips every cycle keeps the robot rocking on the spot, and each flip would otherwise hide
/// the stall for good.
class ProgressWatch {
 public:
  ProgressWatch(long window_steps, double distance_m, double turn_rad)
      : window_(window_steps), distance_(distance_m), turn_(turn_rad) {}

  /// Starts a new window at `pose`, step `k`.
  void restart(const Pose2& pose, long k) {
    pos_ = pose.position();
    yaw_ = pose.yaw;
    start_ = k;
    turned_ = 0.0;
  }

  /// Called once per step with the new pose: true when a whole window passed without progress
  /// (the watch then restarts, so a stall is reported once per window).
  bool stalled(const Pose2& pose, long k) {
    if (distance(pose.position(), pos_) >= distance_) {
      restart(pose, k);
      return false;
    }
    const double turn = std::abs(wrapAngle(pose.yaw - yaw_));
    if (turn >= turn_ && turned_ + turn <= 2.0 * M_PI) {
      turned_ += turn;
      yaw_ = pose.yaw;
      start_ = k;
      return false;
    }
    if (k - start_ < window_) return false;
    restart(pose, k);
    return true;
  }

 private:
  long window_;
  double distance_;
  double turn_;
  Point2 pos_{};
  double yaw_ = 0.0;
  long start_ = 0;
  double turned_ = 0.0;  // net turns counted as progress since the robot last moved [rad]
};

}  // namespace gvdtg::sim
