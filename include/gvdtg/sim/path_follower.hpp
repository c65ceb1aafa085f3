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
  double v = 0.0;      ///< forward speed [m/s], in [0, v_max]
  double omega = 0.0;  ///< turn rate [rad/s], in [-ω_max, ω_max]
};

/// Regulated pure pursuit inside a deviation tube. The carrot is the farthest point up to
/// `lookahead_m` along the path ahead of the robot's projection such that every path vertex in
/// between stays within `corridor_tolerance_m` of the straight chord robot→carrot (so corners are
/// not cut); it is brought closer (down to `min_lookahead_m`) when the heading error e is large, so
/// that the pure-pursuit arc through it bulges at most `arc_sagitta_m` off its chord. The robot
/// drives that arc with the speed regulated by its curvature (turn rate within ω_max) and ramped
/// over the last `slowdown_distance_m` of path; it turns in place only while |e| exceeds
/// `rotate_enter_rad` (until below `rotate_exit_rad`). Every command is checked by integrating it
/// exactly: a step whose end or midpoint would lie farther than `max_deviation_m` from the path
/// (and farther than the robot is now) is slowed, down to turning in place towards the carrot; when
/// even that cannot help (facing the carrot from outside a corner) it drives straight back onto the
/// closest path point first.
///
/// Given the explored map (setMap()), the follower may also leave that tube to cut a corner: the
/// carrot is then the farthest point up to `map_lookahead_m` along the path whose chord from the
/// robot passes the path vertices within `map_corridor_m` and keeps the robot disk grown by
/// `map_clearance_m` off Occupied (and the bare disk off Unknown) cells; the pure-pursuit arc to
/// it is driven when that arc is clear in the same sense; a turn in place begun towards such a
/// carrot is finished while its arc is blocked. Otherwise the tube-bound rule applies, and then a
/// step must also keep the bare disk off explored non-Free cells (unless the robot already touches
/// one): the tube alone would let a path planned at exactly the radius clip a corner.
class PathFollower {
 public:
  /// @throw InvalidParamsError when the params are invalid.
  PathFollower(const RobotParams& robot, const FollowerParams& params);
  /// Starts following `path` (world points; the first may be the robot's position). An empty path
  /// counts as reached.
  void setPath(std::vector<Point2> path);
  void clear();
  /// Enables the map-aware corner cutting against `map` (nullptr: off). The map must outlive its
  /// use; its resolution must not change between calls.
  void setMap(const OccupancyGrid* map);
  const std::vector<Point2>& path() const { return path_; }
  /// Index of the path segment [i, i+1] the robot was last projected on.
  std::size_t segment() const { return segment_; }
  bool hasPath() const { return !path_.empty(); }
  /// True once the robot got within goal tolerance of the last point.
  bool reached() const { return reached_; }
  /// The command for the current pose, to be held for `dt_s` [s] (> 0; the episode's step; the
  /// deviation tube is checked over it); updates the progress along the path.
  /// @throw InvalidParamsError when dt_s is not > 0.
  Twist command(const Pose2& pose, double dt_s = 0.1);
  /// The last carrot chosen by command() [m].
  Point2 carrot() const { return carrot_; }
  /// Distance from `p` to the current path polyline around the last projection (from the segment
  /// before it to lookahead + 0.5 m ahead) [m]; to its point when it has one; 0 when empty.
  double deviation(Point2 p) const { return distanceToPath(p); }

 private:
  void advanceProjection(Point2 p);
  Point2 chooseCarrot(Point2 p, double lookahead) const;
  double distanceToPath(Point2 p) const;
  Point2 closestPathPoint(Point2 p) const;
  double remainingLength(Point2 p) const;
  bool footprintClear(Point2 p) const;
  bool chordClear(Point2 a, Point2 b) const;
  /// The bare robot disk at `p` overlaps an explored cell that is not Free (map mode only).
  bool touchesMap(Point2 p) const;
  /// The step (c over dt) ends or passes its midpoint with the bare disk on an explored non-Free
  /// cell while the robot does not touch one now (map mode only).
  bool stepBlockedByMap(const Pose2& pose, const Twist& c, double dt_s) const;
  // The map-aware command, or nothing when no clear carrot / arc exists.
  std::optional<Twist> mapCommand(const Pose2& pose, double remaining);
  /// Sets carrot_ for the robot at `pose` (the arc through it bulges at most arc_sagitta_m) and
  /// returns the heading error towards it [rad].
  double fitCarrot(const Pose2& pose);
  /// The command that brings a robot that left the tube back onto the path.
  Twist recoveryCommand(const Pose2& pose, double dt_s) const;
  /// `cmd` if its step stays in the deviation tube (and clear of the map), else a slower one
  /// turning harder, else `turn` (turning in place towards the carrot, heading error `err`).
  Twist keepInTube(const Pose2& pose, const Twist& cmd, const Twist& turn, double err, double dt_s);

  RobotParams robot_;
  FollowerParams params_;
  std::vector<Point2> path_;
  std::size_t segment_ = 0;
  double seg_t_ = 0.0;  // projection parameter on the current segment, in [0, 1]
  bool rotating_ = false;
  bool recovering_ = false;  // driving straight back onto the path (see command())
  bool reached_ = true;
  Point2 carrot_{};
  const OccupancyGrid* map_ = nullptr;
  std::vector<CellIndex> occupied_offsets_;  // cells the grown disk touches
  std::vector<CellIndex> unknown_offsets_;   // cells the bare disk touches
};

}  // namespace gvdtg::sim
