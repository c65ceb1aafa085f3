// SPDX-License-Identifier: BSD-3-Clause
// Follows a world polyline with a unicycle, never beyond its speed limits.
#pragma once

#include <cstddef>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::sim {

/// A velocity command.
struct Twist {
  double v = 0.0;      ///< forward speed [m/s], in [0, v_max]
  double omega = 0.0;  ///< turn rate [rad/s], in [-ω_max, ω_max]
};

/// Carrot follower. The carrot is the farthest point up to `lookahead_m` along the path ahead of
/// the robot's projection such that every path vertex in between stays within
/// `corridor_tolerance_m` of the straight chord robot→carrot (so corners are not cut). Turns in
/// place while the heading error exceeds `rotate_enter_rad` (until below `rotate_exit_rad`), else
/// drives on the pure-pursuit arc through the carrot, slowing down so the arc's turn rate stays
/// within ω_max and linearly over the last `slowdown_distance_m` of path.
class PathFollower {
 public:
  /// @throw InvalidParamsError when the params are invalid.
  PathFollower(const RobotParams& robot, const FollowerParams& params);
  /// Starts following `path` (world points; the first may be the robot's position). An empty path
  /// counts as reached.
  void setPath(std::vector<Point2> path);
  void clear();
  const std::vector<Point2>& path() const { return path_; }
  /// Index of the path segment [i, i+1] the robot was last projected on.
  std::size_t segment() const { return segment_; }
  bool hasPath() const { return !path_.empty(); }
  /// True once the robot got within goal tolerance of the last point.
  bool reached() const { return reached_; }
  /// The command for the current pose; updates the progress along the path.
  Twist command(const Pose2& pose);
  /// The last carrot chosen by command() [m].
  Point2 carrot() const { return carrot_; }

 private:
  void advanceProjection(Point2 p);
  Point2 chooseCarrot(Point2 p) const;
  double remainingLength(Point2 p) const;

  RobotParams robot_;
  FollowerParams params_;
  std::vector<Point2> path_;
  std::size_t segment_ = 0;
  double seg_t_ = 0.0;  // projection parameter on the current segment, in [0, 1]
  bool rotating_ = false;
  bool reached_ = true;
  Point2 carrot_{};
};

}  // namespace gvdtg::sim
