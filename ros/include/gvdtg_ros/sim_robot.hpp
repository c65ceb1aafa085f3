// SPDX-License-Identifier: BSD-3-Clause
// The simulated robot behind gvdtg_sim_node: the library's world, lidar, mapper and path follower
// stepped at a fixed rate, an ideal navigation layer that drives a goal, and the growing window of
// the explored map a SLAM node would publish. No ROS types here, so all of it is unit-tested
// without a roscore; the node only converts and publishes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/lidar.hpp"
#include "gvdtg/sim/mapper.hpp"
#include "gvdtg/sim/path_follower.hpp"
#include "gvdtg/sim/progress_watch.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::ros1 {

/// How the ideal navigation layer drives a goal.
struct DriveParams {
  double path_goal_tolerance_m = 0.1;  ///< an offered path ending this close to the goal is driven [m], > 0
  double path_clearance_m = 0.05;      ///< own A* paths keep this beyond the robot radius off obstacles [m], >= 0
  double goal_snap_m = 0.3;  ///< a known-free goal too close to a wall moves to a passable cell this near [m], >= 0
  double no_progress_timeout_s = 10.0;   ///< no progress for this long aborts [s], > 0
  double no_progress_distance_m = 0.05;  ///< progress = moving this far [m], > 0
  double no_progress_turn_rad = 0.5;     ///< ... or turning this far [rad], > 0
  /// @throw InvalidParamsError naming the field.
  void validate() const;
};

/// A grid A* path on `explored` (Occupied and Unknown block, inflated by `inflate_m`), shortcut,
/// from `from` to `to` in world coordinates. A goal whose cell is Free but inflated-blocked is
/// moved to the nearest passable cell within `snap_m`; the path then ends there. Empty when there
/// is no path, with the reason in `why`.
std::vector<Point2> gridPath(const OccupancyGrid& explored, Point2 from, Point2 to, double inflate_m, double snap_m,
                             std::string& why);

/// What became of the goal being driven.
enum class GoalState { Idle, Active, Reached, Aborted };

/// The robot in the ground-truth world. One iteration is sense() (a lidar scan into the explored
/// map when one is due at the current time) and then move() (one step of the follower's command).
class SimRobot {
 public:
  /// @throw InvalidParamsError for invalid params, a start outside the map or touching an obstacle.
  SimRobot(OccupancyGrid ground_truth, Pose2 start, const sim::SimParams& params, const DriveParams& drive);

  /// The scan taken at the current time, when one is due (the lidar rate in whole steps).
  std::optional<sim::Scan> sense();
  /// One step of dt: drives the active goal (blocked path -> own A* path, else aborted), stops on
  /// reaching it, and never enters a ground-truth obstacle (the step is refused, the goal aborted).
  void move();

  long step() const { return k_; }
  double time() const;  ///< simulated time of the current step [s]
  double dt() const { return params_.episode.dt_s; }
  const Pose2& pose() const { return pose_; }
  const sim::Twist& twist() const { return twist_; }  ///< the command of the last step
  const OccupancyGrid& explored() const { return mapper_.map(); }
  const OccupancyGrid& groundTruth() const { return gt_; }
  const sim::SimParams& params() const { return params_; }
  /// Bounding box of the explored (non-Unknown) cells, in ground-truth cell coordinates.
  CellRect knownBox() const { return known_box_; }
  /// Explored-Free share of the free cells reachable from the start, in [0, 1] (the episode's
  /// coverage measure).
  double coverage() const;
  /// Bounding box of the cells that changed state since the last call; resets it.
  CellRect takeChangedBox() { return mapper_.takeChangedBox(); }
  /// A loop closure in the explored map: the cells of `block` (ground-truth cell coordinates)
  /// move by (dx, dy) cells and leave Unknown behind (LogOddsMapper::shiftBlock). Coverage, the
  /// known box and the changed box follow; a path the shifted cells block is replaced at the next
  /// move(). Returns how many cells changed state.
  std::size_t shiftMap(const CellRect& block, int dx, int dy);

  /// Starts driving to `goal`, preempting any goal in progress without stopping: along `offered`
  /// when it ends within path_goal_tolerance_m of the goal, else along an own A* path on the
  /// explored map. Returns false (state Aborted, reason in abortReason()) when there is no path.
  bool setGoal(Point2 goal, const std::vector<Point2>& offered = {});
  /// A fresh path for the active goal; taken only when it ends at the goal. Returns whether taken.
  bool offerPath(const std::vector<Point2>& path);
  /// Stops and forgets the goal.
  void cancelGoal();
  GoalState goalState() const { return state_; }
  Point2 goal() const { return goal_; }
  const std::string& abortReason() const { return abort_reason_; }
  /// Where the path being driven came from: "offered", "own" or "" when idle.
  const std::string& pathSource() const { return path_source_; }
  const std::vector<Point2>& path() const { return follower_.path(); }

 private:
  bool planOwn(const char* context);
  void abort(std::string reason);
  bool pathBlocked() const;

  OccupancyGrid gt_;
  sim::SimParams params_;
  DriveParams drive_;
  sim::Lidar lidar_;
  sim::LogOddsMapper mapper_;
  sim::PathFollower follower_;
  Pose2 pose_;
  sim::Twist twist_;
  long k_ = 0;
  long scan_every_ = 1;
  bool map_changed_ = false;
  CellRect known_box_;
  std::vector<std::uint8_t> reachable_;
  std::size_t reachable_count_ = 0;
  std::size_t covered_ = 0;
  GoalState state_ = GoalState::Idle;
  Point2 goal_{};
  std::string abort_reason_;
  std::string path_source_;
  sim::ProgressWatch watch_;
};

/// The bounds of the map a SLAM node publishes, in ground-truth cell coordinates (they may reach
/// beyond the ground truth: a SLAM node does not know where the world ends). They only grow: when
/// the known part comes closer than `margin_m` to an edge, that edge moves out to `margin_m +
/// growth_m` beyond it, so a map grows in steps as slam_toolbox's and gmapping's do.
class SlamWindow {
 public:
  /// @throw InvalidParamsError when margin_m < 0, growth_m < 0 or resolution_m <= 0.
  SlamWindow(double margin_m, double growth_m, double resolution_m);
  /// Grows the bounds around `known` (a start around `seed` while nothing is known). Returns
  /// whether they changed.
  bool cover(const CellRect& known, CellIndex seed);
  const CellRect& bounds() const { return bounds_; }
  /// The window's map: cells of `explored` inside it, Unknown beyond the ground truth.
  OccupancyGrid crop(const OccupancyGrid& explored) const;
  /// `changed` (ground-truth cells) clipped to the window, in window cell coordinates.
  CellRect patch(const CellRect& changed) const;

 private:
  int margin_ = 0;
  int growth_ = 0;
  CellRect bounds_;
};

}  // namespace gvdtg::ros1
