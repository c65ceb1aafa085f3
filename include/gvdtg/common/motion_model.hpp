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
  /// How far ahead of a vertex the controller starts turning [m], finite and >= 0 (the
  /// simulator's follower: its lookahead at full speed); 0 = every turn is made on the spot.
  double turn_lookahead_m = 0.0;
  /// The widest arc the controller turns a large heading error on [m], finite and >= 0 (the
  /// simulator's follower: its turn_arc_radius_m); the progress r·|sin e| made on it during the
  /// first turn overlaps the drive. 0 = that turn is made on the spot.
  double turn_arc_radius_m = 0.0;
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
};

/// What driving a polyline costs when it is driven at v_max and turned at ω_max. With
/// turn_lookahead_m = 0 every heading change is turned on the spot (stop-and-turn). With a
/// lookahead, the heading changes are measured between chords of half the lookahead (a controller
/// spreads a corner over it); the first one, from the start heading, is turned on the spot but for
/// the progress turn_arc_radius_m·|sin θ| on the turning arc, and the later ones overlap the drive:
/// they add time only where the path turns faster than the drive allows, ω_max / v_max per metre on
/// average over the path.
struct PathTime {
  double length_m = 0.0;   ///< sum of the leg lengths [m]
  double turn_rad = 0.0;   ///< sum of |heading change| between legs (chords), from the start heading [rad]
  double drive_s = 0.0;    ///< length / v_max [s]
  double turn_s = 0.0;     ///< turn / ω_max [s]
  double overlap_s = 0.0;  ///< the part of turn_s spent driving, in [0, turn_s] [s]
  double total_s() const { return drive_s + turn_s - overlap_s; }
};

/// The PathTime of `path` (world points, the first where the robot stands) for a robot facing
/// `start_yaw`. Legs shorter than 1e-12 m keep the heading.
PathTime pathTime(const std::vector<Point2>& path, double start_yaw, const MotionLimits& limits);

}  // namespace gvdtg
