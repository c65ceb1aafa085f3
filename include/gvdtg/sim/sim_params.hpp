// SPDX-License-Identifier: BSD-3-Clause
// Parameters of the 2D exploration simulator. The in-class initialisers ARE the project defaults
// (docs/simulator.md: turtlebot3-burger + LDS-01, the paper's setup).
#pragma once

#include <cstdint>

namespace gvdtg::sim {

/// The unicycle robot.
struct RobotParams {
  double radius_m = 0.105;       ///< footprint disk radius [m], > 0
  double v_max_mps = 0.3;        ///< forward speed limit [m/s], > 0 (the robot never reverses)
  double omega_max_radps = 0.3;  ///< turn rate limit [rad/s], > 0
  void validate() const;
};

/// The 2D lidar.
struct LidarParams {
  double fov_rad = 4.71238898038469;  ///< field of view [rad], in (0, 2π]; 2π = full circle (default 270°)
  double angular_step_rad = 0.017453292519943295;  ///< angle between beams [rad], in (0, fov] (default 1°)
  double range_min_m = 0.12;                       ///< readings below this are dropped [m], ≥ 0
  double range_max_m = 3.5;                        ///< maximum range [m], > range_min; no return = free up to it
  double rate_hz = 5.0;                            ///< scan rate [Hz], > 0; rounded to a whole number of sim steps
  double noise_sigma_m = 0.01;                     ///< Gaussian range noise std-dev [m], ≥ 0 (seeded)
  void validate() const;
};

/// The log-odds occupancy mapper.
struct MapperParams {
  double logodds_hit = 0.85;        ///< added to the hit cell (p = 0.7) [log-odds], > 0
  double logodds_miss = -0.4;       ///< added to each traversed cell (p = 0.4) [log-odds], < 0
  double logodds_min = -2.0;        ///< lower clamp [log-odds], < 0
  double logodds_max = 3.5;         ///< upper clamp [log-odds], > 0
  double occupied_threshold = 0.0;  ///< an observed cell is Occupied when its log-odds > this, else Free
  /// The hit cell is the one holding the point this far beyond the measured range [m], ≥ 0. The
  /// ground truth's walls lie exactly on cell edges, so symmetric noise would otherwise put half the
  /// hits in the free cell before the wall (a real wall is not cell-aligned). Must be < one cell.
  double hit_extension_m = 0.025;
  void validate() const;
};

/// The path follower (regulated pure pursuit inside a deviation tube, see docs/simulator.md).
struct FollowerParams {
  double lookahead_m = 0.3;  ///< longest carrot distance along the path [m], > 0
  double min_lookahead_m =
      0.05;  ///< shortest carrot distance when shortened for a large heading error [m], in (0, lookahead]
  double corridor_tolerance_m = 0.025;  ///< the chord robot→carrot stays this close to the path vertices [m], > 0
  double arc_sagitta_m =
      0.012;  ///< carrot shortened so the pure-pursuit arc bulges at most this off its chord [m], > 0
  double max_deviation_m = 0.025;  ///< hard bound: a step never ends (or passes its midpoint) farther than this from
                                   ///< the path, unless it gets closer [m], > 0
  double rotate_enter_rad =
      1.4;  ///< turn in place when |heading error| exceeds this (always above π/2) [rad], in (0, π]
  double rotate_exit_rad = 1.1;      ///< ... until it falls below this [rad], in (0, rotate_enter]
  double rotate_gain = 2.0;          ///< ω = gain · error while turning in place [1/s], > 0
  double goal_tolerance_m = 0.1;     ///< goal reached within this distance [m], > 0
  double slowdown_distance_m = 0.2;  ///< speed ramps down linearly over this remaining path length [m], ≥ 0
  double v_min_mps = 0.1;            ///< floor of the ramped speed [m/s], in (0, v_max]
  /// Map-aware corner cutting (used when the follower is given the explored map): carrot distance
  /// along the path [m], ≥ 0; 0 turns the mode off (the tube-bound follower only).
  double map_lookahead_m = 1.0;
  double map_corridor_m = 0.5;    ///< path vertices stay this close to the chord robot→carrot in that mode [m], > 0
  double map_clearance_m = 0.05;  ///< the arc keeps the robot disk grown by this off explored Occupied cells [m], ≥ 0
  void validate() const;
};

/// The episode loop.
struct EpisodeParams {
  double dt_s = 0.1;              ///< fixed simulation step [s], > 0
  double replan_period_s = 1.0;   ///< planner called at least this often [s], ≥ dt
  double time_limit_s = 500.0;    ///< exploration ends after this [s], > 0
  double coverage_target = 0.95;  ///< success when coverage ≥ this, in (0, 1]
  double no_progress_window_s =
      10.0;  ///< same goal and less than `no_progress_distance_m` moved over this [s] → failure, > 0
  double no_progress_distance_m = 0.05;   ///< see above [m], > 0
  double coverage_sample_period_s = 1.0;  ///< coverage curve / progress callback period [s], ≥ dt
  /// A path counts as blocked when the disk of (radius − this) along it overlaps an explored
  /// Occupied cell [m], in [0, radius): tolerates paths planned at exactly the radius [m].
  double blocked_check_margin_m = 0.025;
  bool return_home = false;            ///< after exploring, drive back to the start
  double return_time_limit_s = 300.0;  ///< time budget of the return [s], > 0
  double return_clearance_m = 0.05;    ///< extra clearance beyond the radius of the return path [m], ≥ 0
  std::uint64_t seed = 1;              ///< seeds the lidar noise
  void validate() const;
};

struct SimParams {
  RobotParams robot;
  LidarParams lidar;
  MapperParams mapper;
  FollowerParams follower;
  EpisodeParams episode;
  /// Validates every sub-struct and their cross-constraints. @throw InvalidParamsError naming the field.
  void validate() const;
};

}  // namespace gvdtg::sim
