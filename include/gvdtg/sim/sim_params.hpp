// SPDX-License-Identifier: BSD-3-Clause
// Parameters of the 2D exploration simulator. The in-class initialisers ARE the project defaults
// (docs/simulator.md: turtlebot3-burger + LDS-01, the paper's setup).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gvdtg/common/types.hpp"

namespace gvdtg::sim {

/// The unicycle robot.
struct RobotParams {
  double radius_m = 0.105;
  double v_max_mps = 0.3;  // the robot never reverses
  double omega_max_radps = 0.3;
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("radius_m", radius_m, "footprint disk radius [m], > 0");
    v.field("v_max_mps", v_max_mps, "forward speed limit [m/s], > 0");
    v.field("omega_max_radps", omega_max_radps, "turn rate limit [rad/s], > 0");
  }
};

/// The 2D lidar.
struct LidarParams {
  double fov_rad = 4.71238898038469;               // 270°; 2π = full circle
  double angular_step_rad = 0.017453292519943295;  // 1°
  double range_min_m = 0.12;
  double range_max_m = 3.5;     // no return = free up to it
  double rate_hz = 5.0;         // rounded to a whole number of sim steps
  double noise_sigma_m = 0.01;  // seeded
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("fov_rad", fov_rad, "field of view [rad], in (0, 2pi]");
    v.field("angular_step_rad", angular_step_rad, "angle between beams [rad], in (0, fov]");
    v.field("range_min_m", range_min_m, "readings below this are dropped [m], >= 0");
    v.field("range_max_m", range_max_m, "maximum range [m], > range_min");
    v.field("rate_hz", rate_hz, "scan rate [Hz], > 0");
    v.field("noise_sigma_m", noise_sigma_m, "Gaussian range noise std-dev [m], >= 0");
  }
};

/// The log-odds occupancy mapper.
struct MapperParams {
  double logodds_hit = 0.85;   // p = 0.7
  double logodds_miss = -0.4;  // p = 0.4
  double logodds_min = -2.0;
  double logodds_max = 3.5;
  double occupied_threshold = 0.0;  // an observed cell at or below it is Free
  /// The hit cell is the one holding the point this far beyond the measured range [m], ≥ 0. The
  /// ground truth's walls lie exactly on cell edges, so symmetric noise would otherwise put half the
  /// hits in the free cell before the wall (a real wall is not cell-aligned). Must be < one cell.
  double hit_extension_m = 0.025;
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("logodds_hit", logodds_hit, "added to the hit cell [log-odds], > 0");
    v.field("logodds_miss", logodds_miss, "added to each traversed cell [log-odds], < 0");
    v.field("logodds_min", logodds_min, "lower clamp [log-odds], < 0");
    v.field("logodds_max", logodds_max, "upper clamp [log-odds], > 0");
    v.field("occupied_threshold", occupied_threshold, "Occupied when log-odds > this");
    v.field("hit_extension_m", hit_extension_m, "hit cell taken this far beyond the range [m], < one cell");
  }
};

/// The path follower: regulated pure pursuit (after nav2's RPP controller, see docs/simulator.md).
struct FollowerParams {
  double min_lookahead_m = 0.6;           // in (0, max_lookahead]
  double max_lookahead_m = 1.5;           // the lookahead is clamped to it
  double lookahead_time_s = 4.0;          // > 0; lookahead = speed x this, within the bounds
  double rotate_enter_rad = 1.4;          // in (0, π]; turn in place above this heading error
  double rotate_exit_rad = 1.1;           // in (0, rotate_enter]
  double rotate_gain = 2.0;               // > 0
  double turn_arc_radius_m = 0.55;        // >= 0; above rotate_enter, turn on an arc this wide when clear; 0 = none
  double min_turn_radius_m = 0.9;         // >= 0; speed scaled by radius / this on tighter arcs
  double clearance_m = 0.05;              // >= 0; kept beyond the radius off seen Occupied cells
  double slow_clearance_m = 0.0;          // >= 0; speed scaled by clearance / this below it; 0 = none
  double regulated_min_speed_mps = 0.05;  // in (0, v_max]; floor of the curvature / clearance scaling
  double approach_distance_m = 0.2;       // >= 0; speed scaled by distance left / this
  double approach_min_speed_mps = 0.05;   // in (0, v_max]
  double goal_tolerance_m = 0.1;          // > 0
  double max_accel_mps2 = 0.0;            // >= 0; 0 = unlimited (the paper's model)
  double max_angular_accel_radps2 = 0.0;  // >= 0; 0 = unlimited
  bool reverse = false;                   // drive backwards along a path behind the robot instead of turning round
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("min_lookahead_m", min_lookahead_m, "shortest lookahead (at rest) [m]");
    v.field("max_lookahead_m", max_lookahead_m, "longest lookahead [m]");
    v.field("lookahead_time_s", lookahead_time_s, "lookahead = speed x this, within the bounds [s]");
    v.field("rotate_enter_rad", rotate_enter_rad, "turn in place above this heading error [rad]");
    v.field("rotate_exit_rad", rotate_exit_rad, "... until it falls below this [rad]");
    v.field("rotate_gain", rotate_gain, "omega = gain * error while turning in place [1/s]");
    v.field("turn_arc_radius_m", turn_arc_radius_m, "widest clear arc of a turn above rotate_enter [m]; 0 = none");
    v.field("min_turn_radius_m", min_turn_radius_m, "speed scaled by radius / this on tighter arcs [m]");
    v.field("clearance_m", clearance_m, "kept beyond the radius off seen Occupied cells [m]");
    v.field("slow_clearance_m", slow_clearance_m, "speed scaled by clearance / this below it [m]; 0 = none");
    v.field("regulated_min_speed_mps", regulated_min_speed_mps, "floor of the curvature and clearance scaling [m/s]");
    v.field("approach_distance_m", approach_distance_m, "speed scaled by the distance left / this [m]");
    v.field("approach_min_speed_mps", approach_min_speed_mps, "floor of the approach scaling [m/s]");
    v.field("goal_tolerance_m", goal_tolerance_m, "goal reached within this distance [m]");
    v.field("max_accel_mps2", max_accel_mps2, "forward acceleration limit [m/s^2]; 0 = none");
    v.field("max_angular_accel_radps2", max_angular_accel_radps2, "turn acceleration limit [rad/s^2]; 0 = none");
    v.field("reverse", reverse,
            "drive backwards along a path behind the robot instead of turning round (a lidar seeing all round)");
  }
};

/// How the episode gets the path the follower drives to the planner's goal.
enum class Navigation {
  PlannerPath,  ///< the planner's own path
  OwnPath,      ///< a grid A* on the inflated explored map, shortcut (as move_base would plan)
};

/// The episode loop.
struct EpisodeParams {
  double dt_s = 0.1;
  double replan_period_s = 1.0;
  double time_limit_s = 500.0;  // > 0
  double coverage_target = 0.95;
  double no_progress_window_s = 10.0;     // > 0; failure = no progress all the while, whatever the goals
  double no_progress_distance_m = 0.05;   // > 0
  double no_progress_turn_rad = 0.5;      // > 0; turning this far is progress too
  double coverage_sample_period_s = 1.0;  // also the progress callback's period
  /// A path counts as blocked when the disk of (radius − this) along it overlaps an explored
  /// Occupied cell [m], in [0, radius): tolerates paths planned at exactly the radius [m].
  double blocked_check_margin_m = 0.025;
  /// A Stuck answer ends the run only after the planner has answered Stuck for this long [s],
  /// >= 0; meanwhile the robot stands and the planner is asked every replan period. 0 = the first
  /// Stuck ends it. For worlds that change (doors, people): what blocks the way may move.
  double stuck_wait_s = 0.0;
  bool return_home = false;
  double return_time_limit_s = 300.0;  // > 0
  double return_clearance_m = 0.05;    // >= 0
  Navigation navigation = Navigation::PlannerPath;
  /// The exploration boundary (polygon in the map frame [m]; empty = none): coverage counts the
  /// reachable free cells inside it only. Not a key of this section: io::parseParams copies the
  /// params file's boundary.polygon here.
  std::vector<Point2> boundary;
  std::uint64_t seed = 1;  ///< seeds the lidar noise
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    // The seed is deliberately absent: it comes from the command line.
    v.field("dt_s", dt_s, "fixed simulation step [s], > 0");
    v.field("replan_period_s", replan_period_s, "planner called at least this often [s], >= dt");
    v.field("time_limit_s", time_limit_s, "exploration time limit [s] (a map's time_limit and --time-limit win)");
    v.field("coverage_target", coverage_target, "success when coverage >= this, in (0, 1]");
    v.field("no_progress_window_s", no_progress_window_s, "no progress over this long -> failure [s]");
    v.field("no_progress_distance_m", no_progress_distance_m, "... i.e. moved less than this [m]");
    v.field("no_progress_turn_rad", no_progress_turn_rad, "... and turned less than this [rad]");
    v.field("coverage_sample_period_s", coverage_sample_period_s, "coverage curve period [s], >= dt");
    v.field("blocked_check_margin_m", blocked_check_margin_m, "path blocked check uses radius minus this [m]");
    v.field("stuck_wait_s", stuck_wait_s,
            "a Stuck plan ends the run only after this long of Stuck plans [s]; 0 = at once");
    v.field("return_home", return_home, "after exploring, drive back to the start");
    v.field("return_time_limit_s", return_time_limit_s, "time budget of the return [s]");
    v.field("return_clearance_m", return_clearance_m, "extra clearance of the return path [m]");
    v.choice("navigation", navigation, {{"planner_path", Navigation::PlannerPath}, {"own_path", Navigation::OwnPath}});
  }
};

/// Seeded faults of a real robot (docs/simulator.md, "Faults"). All off by default; each class
/// draws from its own generator seeded from the run seed, so adding a class leaves the others'
/// draws (and the lidar noise) unchanged.
struct FaultParams {
  std::string
      enabled;  ///< comma-separated classes (dropouts, slow-maps, movers, doors, pose-drift) or "all"; "" = none
  // dropouts
  double dropout_rate_hz = 0.02;         ///< mean rate at which the scan stream stops [1/s], >= 0
  double dropout_max_s = 2.0;            ///< a stop lasts uniform (0, this] [s], > 0
  double spurious_probability = 0.002;   ///< per beam: a short return [0, 1]
  double spurious_max_range_m = 1.0;     ///< ... at uniform [range_min, this] [m]
  int glass_panels = 4;                  ///< wall stretches that are glass, >= 0
  double glass_panel_length_m = 1.5;     ///< length of each [m], > 0
  double glass_min_incidence_rad = 0.5;  ///< glass returns nothing beyond this angle from its normal, in (0, pi/2)
  // slow-maps
  double map_period_s = 5.0;  ///< the planner's map is refreshed this often [s], >= dt
  // movers
  int mover_count = 3;               ///< >= 0
  double mover_radius_m = 0.25;      ///< > 0
  double mover_speed_min_mps = 0.5;  ///< > 0
  double mover_speed_max_mps = 1.2;  ///< >= the minimum
  double mover_pause_max_s = 5.0;    ///< pause at each goal uniform [0, this] [s], >= 0
  double mover_start_clear_m = 2.0;  ///< movers start at least this far from the robot [m], >= 0
  // doors
  double door_share = 0.3;           ///< share of the labelled doors that close at times, [0, 1]
  double door_mean_open_s = 240.0;   ///< mean open interval of such a door [s], > 0
  double door_mean_closed_s = 60.0;  ///< mean closed interval [s], > 0
  double door_keep_clear_m = 1.0;    ///< a door waits to close while the robot or a mover is this near [m], >= 0
  // pose drift
  double drift_translation_m_per_sqrt_m = 0.01;  ///< forward error per sqrt(metre) driven, sideways half [m], >= 0
  double drift_heading_rad_per_sqrt_m = 0.005;   ///< heading error per sqrt(metre) driven [rad], >= 0
  double drift_heading_rad_per_sqrt_rad = 0.01;  ///< heading error per sqrt(radian) turned [rad], >= 0
  double drift_correction_period_s = 30.0;       ///< a loop closure this often [s], > 0
  double drift_jump_rate_hz = 0.002;             ///< mean rate of localisation jumps [1/s], >= 0
  double drift_jump_m = 0.2;                     ///< a jump moves the estimate this far [m], in [0, 2]
  double drift_jump_rad = 0.05;                  ///< ... and turns it this much [rad], in [0, pi]
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("enabled", enabled,
            "fault classes: comma list of dropouts, slow-maps, movers, doors, pose-drift, or all; empty = none");
    v.field("dropout_rate_hz", dropout_rate_hz, "dropouts: mean rate of scan losses [1/s], >= 0");
    v.field("dropout_max_s", dropout_max_s, "dropouts: a loss lasts uniform (0, this] [s], in (0, 60]");
    v.field("spurious_probability", spurious_probability, "dropouts: per-beam chance of a short return, in [0, 1]");
    v.field("spurious_max_range_m", spurious_max_range_m, "dropouts: short returns uniform [range_min, this] [m]");
    v.field("glass_panels", glass_panels, "dropouts: wall stretches made of glass, >= 0");
    v.field("glass_panel_length_m", glass_panel_length_m, "dropouts: length of a glass stretch [m], > 0");
    v.field("glass_min_incidence_rad", glass_min_incidence_rad,
            "dropouts: glass returns nothing beyond this angle off its normal [rad], in (0, pi/2)");
    v.field("map_period_s", map_period_s, "slow-maps: the planner's map is refreshed this often [s], >= dt");
    v.field("mover_count", mover_count, "movers: people walking about, >= 0");
    v.field("mover_radius_m", mover_radius_m, "movers: disk radius [m], > 0");
    v.field("mover_speed_min_mps", mover_speed_min_mps, "movers: slowest walking speed [m/s], > 0");
    v.field("mover_speed_max_mps", mover_speed_max_mps, "movers: fastest walking speed [m/s], >= the slowest");
    v.field("mover_pause_max_s", mover_pause_max_s, "movers: pause at each goal uniform [0, this] [s], >= 0");
    v.field("mover_start_clear_m", mover_start_clear_m, "movers: start at least this far from the robot [m], >= 0");
    v.field("door_share", door_share, "doors: share of the labelled doors that close at times, in [0, 1]");
    v.field("door_mean_open_s", door_mean_open_s, "doors: mean open interval of such a door [s], > 0");
    v.field("door_mean_closed_s", door_mean_closed_s, "doors: mean closed interval [s], > 0");
    v.field("door_keep_clear_m", door_keep_clear_m,
            "doors: a door waits to close while the robot or a mover is this near [m], >= 0");
    v.field("drift_translation_m_per_sqrt_m", drift_translation_m_per_sqrt_m,
            "pose-drift: forward odometry error per sqrt(m) driven, sideways half [m], >= 0");
    v.field("drift_heading_rad_per_sqrt_m", drift_heading_rad_per_sqrt_m,
            "pose-drift: heading error per sqrt(m) driven [rad], >= 0");
    v.field("drift_heading_rad_per_sqrt_rad", drift_heading_rad_per_sqrt_rad,
            "pose-drift: heading error per sqrt(rad) turned [rad], >= 0");
    v.field("drift_correction_period_s", drift_correction_period_s,
            "pose-drift: a loop closure resets the estimate and re-renders the map this often [s], > 0");
    v.field("drift_jump_rate_hz", drift_jump_rate_hz, "pose-drift: mean rate of localisation jumps [1/s], >= 0");
    v.field("drift_jump_m", drift_jump_m, "pose-drift: a jump moves the estimate this far [m], in [0, 2]");
    v.field("drift_jump_rad", drift_jump_rad, "pose-drift: ... and turns it this much [rad], in [0, pi]");
  }
};

struct SimParams {
  RobotParams robot;
  LidarParams lidar;
  MapperParams mapper;
  FollowerParams follower;
  EpisodeParams episode;
  FaultParams faults;
  /// Validates every sub-struct and their cross-constraints. @throw InvalidParamsError naming the field.
  void validate() const;
};

}  // namespace gvdtg::sim
