// SPDX-License-Identifier: BSD-3-Clause
// One exploration episode: ground truth, robot, lidar, mapper, follower and a planner, stepped at a
// fixed rate of simulated time until coverage, time limit, planner Done/Stuck or a collision.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/planner/exploration_planner.hpp"
#include "gvdtg/sim/faults.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::sim {

/// Wall-clock duration statistics of plan() calls [ms].
struct PlanningStats {
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

/// One robot pose of the trajectory.
struct TrajectorySample {
  double t = 0.0;  ///< simulated time [s]
  double x = 0.0, y = 0.0, yaw = 0.0;
  friend bool operator==(const TrajectorySample&, const TrajectorySample&) = default;
};

/// Where an exploration's time went, from its trajectory: steps slower than the "slow" speed
/// (half of v_max in an episode) that turn faster than 0.1 rad/s are "turning in place", the
/// other steps slower than 0.03 m/s "stopped", the rest "moving" (of which "slow" below the slow
/// speed); and the heading change summed over all steps.
struct MotionBreakdown {
  double turning_in_place_s = 0.0;
  double stopped_s = 0.0;
  double moving_s = 0.0;
  double slow_s = 0.0;
  double rotation_rad = 0.0;
};
/// MotionBreakdown of the steps of `trajectory` that end at or before `until_t_s`, with "slow"
/// meaning below `slow_mps` [m/s].
MotionBreakdown motionBreakdown(const std::vector<TrajectorySample>& trajectory, double until_t_s, double slow_mps);

/// Why an episode ended (strings as written in metrics.json).
enum class EndReason { CoverageReached, NoFrontier, Stuck, TimeLimit, Collision };
const char* toString(EndReason r);

/// The optional return to the start after exploring.
struct ReturnHome {
  bool attempted = false;
  bool reached = false;
  double time_s = 0.0;      ///< simulated time of the return alone [s]
  double distance_m = 0.0;  ///< [m]
  std::string failure;      ///< why it did not reach the start, empty on success
};

struct Metrics {
  std::string map;
  std::string planner;
  std::uint64_t seed = 0;
  bool success = false;             ///< coverage ≥ target within the time limit and no collision
  double coverage = 0.0;            ///< explored-Free share of the reachable free cells, in [0, 1]
  double exploration_time_s = 0.0;  ///< simulated time when exploration ended [s]
  double distance_m = 0.0;          ///< path length driven while exploring [m]
  double average_speed_mps = 0.0;   ///< distance / exploration time [m/s]
  double time_limit_s = 0.0;
  int collisions = 0;
  int replans = 0;  ///< number of plan() calls
  /// navigation own_path: searches for the simulator's own path (a kept path is not searched
  /// again); 0 with planner_path
  int own_paths = 0;
  PlanningStats planning_ms;
  std::vector<std::pair<double, double>> coverage_curve;  ///< (t [s], coverage) every sample period, plus the end
  /// Size of the planner's debug layers at each plan call: (t [s], GVD nodes, topological nodes,
  /// frontiers). Empty layers (planners without a GVD) give zeros.
  struct LayerCounts {
    double t_s = 0.0;
    std::size_t gvd_nodes = 0;
    std::size_t topo_nodes = 0;
    std::size_t frontiers = 0;
  };
  std::vector<LayerCounts> layer_counts;
  EndReason end_reason = EndReason::TimeLimit;
  std::vector<Point2> unreachable_frontiers;  ///< from the last plan when Stuck
  std::vector<FrontierLeft> frontiers_left;   ///< from the last plan when Stuck or Done (Plan::frontiers_left)
  std::string end_detail;                     ///< the planner's reason for Done/Stuck, or the collision pose
  std::size_t reachable_free_cells = 0;       ///< size of the coverage denominator
  ReturnHome return_home;
  std::optional<MotionBreakdown> motion;     ///< of the exploration (not the return), set by the episode
  std::vector<TrajectorySample> trajectory;  ///< every step, exploration then return
  /// The fault classes the run had (FaultParams::enabled, canonical order); "" = none, and then
  /// the counts below stay 0 and metrics.json omits them.
  std::string faults;
  int mover_contacts = 0;         ///< contacts begun while the robot moved towards a mover
  int door_closings = 0;          ///< doors closed during the run
  int scans_lost = 0;             ///< scans a dropout swallowed
  int spurious_returns = 0;       ///< beams replaced by a short return
  int pose_corrections = 0;       ///< pose-drift loop closures
  int pose_jumps = 0;             ///< pose-drift localisation jumps
  double max_pose_error_m = 0.0;  ///< largest distance of the estimate from the true pose [m]
};

struct EpisodeResult {
  Metrics metrics;
  OccupancyGrid explored;  ///< the final explored map
};

/// Called every coverage sample period with (simulated time [s], coverage).
using ProgressCallback = std::function<void(double t_s, double coverage)>;

/// One planning cycle as the driver saw it: what the planner was given and what it answered.
/// References are valid only during the observer call.
struct PlanCycle {
  double t_s = 0.0;          ///< simulated time of the call [s]
  Pose2 pose{};              ///< robot pose given to the planner
  const OccupancyGrid& map;  ///< explored map given to the planner
  const Plan& plan;          ///< the planner's answer (path, goal, debug layers)
  double plan_ms = 0.0;      ///< wall-clock duration of plan() [ms]
  double coverage = 0.0;     ///< coverage at the call, in [0, 1]
  /// The world the planner does not know, for the replay: the movers (faults `movers`) and the
  /// doors closed now (faults `doors`); both empty without those faults.
  std::vector<Disk> movers;
  std::vector<DoorSpan> closed_doors;
};

/// Called after every plan() call of the exploration (e.g. by the replay recorder).
using PlanObserver = std::function<void(const PlanCycle&)>;

/// Labels stored in the metrics.
struct EpisodeLabels {
  std::string map;
  std::string planner;
};

/// What the world holds besides its cells: the doors that the `doors` fault closes and opens.
struct EpisodeWorld {
  std::vector<DoorSpan> doors;
};

/// Runs one episode. The planner sees only the explored map. Ends with one of EndReason; when
/// `params.episode.return_home` is set and exploration ended without a collision, then drives back
/// to `start` along a grid A* path on the explored map (Occupied and Unknown block, inflated by the
/// radius + return_clearance_m), reported apart in `metrics.return_home`.
/// `observer`, when set, sees every planning cycle; it cannot change the episode.
/// `params.faults` switches on seeded faults (docs/simulator.md, "Faults"); the doors of `world`
/// are those the `doors` fault closes. Static collisions (walls, closed doors) end the run; a
/// contact with a mover is counted and the run goes on.
/// Deterministic: same inputs and seed give the same trajectory, bit for bit.
/// @throw InvalidParamsError on invalid params, a start outside the map or colliding.
EpisodeResult runEpisode(const OccupancyGrid& ground_truth, const Pose2& start, ExplorationPlanner& planner,
                         const SimParams& params, const EpisodeLabels& labels = {},
                         const ProgressCallback& progress = {}, const PlanObserver& observer = {},
                         const EpisodeWorld& world = {});

}  // namespace gvdtg::sim
