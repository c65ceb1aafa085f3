// SPDX-License-Identifier: BSD-3-Clause
// Follows a world polyline with a unicycle, never beyond its speed limits.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::sim {

/// A velocity command.
struct Twist {
  double v = 0.0;      ///< speed along the heading [m/s], in [0, v_max]; negative when driving backwards
  double omega = 0.0;  ///< turn rate [rad/s], in [-ω_max, ω_max]
};

/// Regulated pure pursuit (after nav2's RPP controller).
///
/// The carrot is the first path point ahead of the robot's projection that lies at least the
/// lookahead L from the robot (else the path's end), with L = clamp(v · lookahead_time_s,
/// min_lookahead_m, max_lookahead_m) growing with the last commanded speed. The robot drives the
/// arc through the carrot (curvature κ = 2 sin e / d, e the heading error, d the distance) at a
/// speed that is regulated by the curvature (scaled by r / min_turn_radius_m below that radius),
/// by the clearance to seen obstacles (scaled below slow_clearance_m), by the distance left
/// (scaled over approach_distance_m) and by the turn-rate limit (v·|κ| ≤ ω_max). It turns in place
/// only while |e| exceeds rotate_enter_rad (until below rotate_exit_rad). With `reverse`, a path
/// behind the robot (|e| > π/2 where it would turn) is driven backwards instead, until it lies
/// behind again.
///
/// Safety (with the explored map, setMap()): the arc from the robot to the carrot must keep the
/// robot disk grown by a margin off explored Occupied cells and the bare disk off Unknown ones;
/// the margin is clearance_m, lowered (in 1 cm steps) only where the path ahead or the robot
/// itself is already closer than that to an Occupied cell. When the arc is not clear the carrot is
/// brought closer; when no carrot's arc is clear the robot turns in place towards the nearest one.
class PathFollower {
 public:
  /// @throw InvalidParamsError when the params are invalid.
  PathFollower(const RobotParams& robot, const FollowerParams& params);
  /// Starts following `path` (world points; the first may be the robot's position). An empty path
  /// counts as reached. The last command (speed, turn-in-place state) carries over.
  void setPath(std::vector<Point2> path);
  /// Drops the path and the last command.
  void clear();
  /// Enables the safety check against `map` (nullptr: off). The map must outlive its use.
  void setMap(const OccupancyGrid* map) { map_ = map; }
  const std::vector<Point2>& path() const { return path_; }
  /// Index of the path segment [i, i+1] the robot was last projected on.
  std::size_t segment() const { return segment_; }
  bool hasPath() const { return !path_.empty(); }
  /// True once the robot got within goal tolerance of the last point.
  bool reached() const { return reached_; }
  /// The command for the current pose, to be held for `dt_s` [s] (> 0; the episode's step);
  /// updates the progress along the path.
  /// @throw InvalidParamsError when dt_s is not > 0.
  Twist command(const Pose2& pose, double dt_s = 0.1);
  /// The last carrot chosen by command() [m].
  Point2 carrot() const { return carrot_; }
  /// The lookahead distance the next command() starts from [m].
  double lookahead() const;
  /// True while the robot drives backwards (FollowerParams::reverse).
  bool backward() const { return backward_; }
  /// The margin beyond the radius that the last command() kept off Occupied cells [m].
  double lastMargin() const { return margin_; }

 private:
  void advanceProjection(Point2 p);
  double remainingLength() const;
  /// The carrot for lookahead `look` (see the class comment).
  Point2 carrotAt(Point2 p, double look) const;
  /// The largest margin in {0, 0.01, ..., clearance_m} whose grown disk at `p` is off Occupied
  /// cells; -1 when even the bare disk overlaps one.
  double marginAt(Point2 p) const;
  /// The margin the arcs of this step must keep: clearance_m, or less where the path from the
  /// projection to `carrot` or the robot at `p` is closer.
  double stepMargin(Point2 p, Point2 carrot) const;
  /// The robot's clearance to Occupied cells beyond its radius, up to slow_clearance_m [m].
  double clearance(Point2 p) const;
  /// Sets margin_ (stepMargin() towards the carrot at `look`) and touched_ for this step.
  void updateMargin(Point2 p, double look);
  /// The Occupied cells the bare disk at `p` overlaps.
  std::vector<CellIndex> touchedCells(Point2 p) const;
  /// True when the bare disk at `p` overlaps an Unknown or off-map cell.
  bool touchesUnknown(Point2 p) const;
  /// True when the disk at `p` keeps `margin` off Occupied cells and the bare disk off Unknown
  /// (while unknown_blocks_); with margin < 0, when the bare disk overlaps no Occupied cell but
  /// those it overlapped at the step's start.
  bool poseClear(Point2 p, double margin) const;
  /// True when driving `c` from `pose` along its arc keeps poseClear() at the step's midpoint and
  /// end (held for dt_s) and on for `length` [m].
  bool arcClear(const Pose2& pose, const Twist& c, double length, double margin, double dt_s) const;
  /// The command for a robot facing `pose.yaw`; nullopt when `may_flip` and the path lies behind
  /// where it would have to turn (the other end faces it better).
  std::optional<Twist> drive(const Pose2& pose, double dt_s, bool may_flip);
  /// The regulated command towards `carrot` (heading error `err`), before the acceleration limits.
  Twist pursue(const Pose2& pose, Point2 carrot, double err, double remaining);
  /// Applies the acceleration limits (when set) to `c` and remembers it.
  Twist finish(Twist c, double dt_s);

  RobotParams robot_;
  FollowerParams params_;
  std::vector<Point2> path_;
  std::size_t segment_ = 0;
  double seg_t_ = 0.0;  // projection parameter on the current segment, in [0, 1]
  bool rotating_ = false;
  bool backward_ = false;  // the robot's back leads (FollowerParams::reverse)
  int turn_sign_ = 0;      // direction of the turn under way (while rotating_), 0 = none chosen
  bool reached_ = true;
  Twist last_{};
  Point2 carrot_{};
  double margin_ = 0.0;
  std::vector<CellIndex> touched_;  // Occupied cells the bare disk overlaps at the pose of a step with margin_ < 0
  bool unknown_blocks_ = true;
  const OccupancyGrid* map_ = nullptr;
};

}  // namespace gvdtg::sim
