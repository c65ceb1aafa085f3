// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/sim_params.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/polygon.hpp"
#include "gvdtg/sim/faults.hpp"

namespace gvdtg::sim {
namespace {

// Throws unless `ok`, naming the field, its value and the expected range.
void require(bool ok, const char* field, double value, const char* expected) {
  requireParam(ok, "SimParams", field, value, expected);
}

bool finite(double v) {
  return std::isfinite(v);
}

}  // namespace

void RobotParams::validate() const {
  require(finite(radius_m) && radius_m > 0.0, "robot.radius_m", radius_m, "finite and > 0");
  require(finite(v_max_mps) && v_max_mps > 0.0, "robot.v_max_mps", v_max_mps, "finite and > 0");
  require(finite(omega_max_radps) && omega_max_radps > 0.0, "robot.omega_max_radps", omega_max_radps, "finite and > 0");
}

void LidarParams::validate() const {
  require(finite(fov_rad) && fov_rad > 0.0 && fov_rad <= 2.0 * M_PI + 1e-12, "lidar.fov_rad", fov_rad, "in (0, 2π]");
  require(finite(angular_step_rad) && angular_step_rad > 0.0 && angular_step_rad <= fov_rad, "lidar.angular_step_rad",
          angular_step_rad, "in (0, fov_rad]");
  require(finite(range_min_m) && range_min_m >= 0.0, "lidar.range_min_m", range_min_m, "finite and >= 0");
  require(finite(range_max_m) && range_max_m > range_min_m, "lidar.range_max_m", range_max_m,
          "finite and > range_min_m");
  require(finite(rate_hz) && rate_hz > 0.0, "lidar.rate_hz", rate_hz, "finite and > 0");
  require(finite(noise_sigma_m) && noise_sigma_m >= 0.0, "lidar.noise_sigma_m", noise_sigma_m, "finite and >= 0");
}

void MapperParams::validate() const {
  require(finite(logodds_hit) && logodds_hit > 0.0, "mapper.logodds_hit", logodds_hit, "finite and > 0");
  require(finite(logodds_miss) && logodds_miss < 0.0, "mapper.logodds_miss", logodds_miss, "finite and < 0");
  require(finite(logodds_min) && logodds_min < 0.0, "mapper.logodds_min", logodds_min, "finite and < 0");
  require(finite(logodds_max) && logodds_max > 0.0, "mapper.logodds_max", logodds_max, "finite and > 0");
  require(finite(occupied_threshold) && occupied_threshold >= logodds_min && occupied_threshold < logodds_max,
          "mapper.occupied_threshold", occupied_threshold, "in [logodds_min, logodds_max)");
  require(finite(hit_extension_m) && hit_extension_m >= 0.0, "mapper.hit_extension_m", hit_extension_m,
          "finite and >= 0");
}

void FollowerParams::validate() const {
  auto nonneg = [](double v) { return finite(v) && v >= 0.0; };
  auto positive = [](double v) { return finite(v) && v > 0.0; };
  require(positive(min_lookahead_m), "follower.min_lookahead_m", min_lookahead_m, "finite and > 0");
  require(finite(max_lookahead_m) && max_lookahead_m >= min_lookahead_m, "follower.max_lookahead_m", max_lookahead_m,
          ">= min_lookahead_m");
  require(positive(lookahead_time_s), "follower.lookahead_time_s", lookahead_time_s, "finite and > 0");
  require(finite(rotate_enter_rad) && rotate_enter_rad > 0.0 && rotate_enter_rad <= M_PI, "follower.rotate_enter_rad",
          rotate_enter_rad, "in (0, π]");
  require(finite(rotate_exit_rad) && rotate_exit_rad > 0.0 && rotate_exit_rad <= rotate_enter_rad,
          "follower.rotate_exit_rad", rotate_exit_rad, "in (0, rotate_enter_rad]");
  require(positive(rotate_gain), "follower.rotate_gain", rotate_gain, "finite and > 0");
  require(nonneg(turn_arc_radius_m), "follower.turn_arc_radius_m", turn_arc_radius_m, "finite and >= 0");
  require(nonneg(min_turn_radius_m), "follower.min_turn_radius_m", min_turn_radius_m, "finite and >= 0");
  require(nonneg(clearance_m), "follower.clearance_m", clearance_m, "finite and >= 0");
  require(nonneg(slow_clearance_m), "follower.slow_clearance_m", slow_clearance_m, "finite and >= 0");
  require(positive(regulated_min_speed_mps), "follower.regulated_min_speed_mps", regulated_min_speed_mps,
          "finite and > 0");
  require(nonneg(approach_distance_m), "follower.approach_distance_m", approach_distance_m, "finite and >= 0");
  require(positive(approach_min_speed_mps), "follower.approach_min_speed_mps", approach_min_speed_mps,
          "finite and > 0");
  require(positive(goal_tolerance_m), "follower.goal_tolerance_m", goal_tolerance_m, "finite and > 0");
  require(nonneg(max_accel_mps2), "follower.max_accel_mps2", max_accel_mps2, "finite and >= 0");
  require(nonneg(max_angular_accel_radps2), "follower.max_angular_accel_radps2", max_angular_accel_radps2,
          "finite and >= 0");
}

void EpisodeParams::validate() const {
  if (!boundary.empty()) validatePolygon(boundary, "episode.boundary");
  require(finite(dt_s) && dt_s > 0.0, "episode.dt_s", dt_s, "finite and > 0");
  require(finite(replan_period_s) && replan_period_s >= dt_s, "episode.replan_period_s", replan_period_s,
          "finite and >= dt_s");
  require(finite(time_limit_s) && time_limit_s > 0.0, "episode.time_limit_s", time_limit_s, "finite and > 0");
  require(finite(coverage_target) && coverage_target > 0.0 && coverage_target <= 1.0, "episode.coverage_target",
          coverage_target, "in (0, 1]");
  require(finite(no_progress_window_s) && no_progress_window_s > 0.0, "episode.no_progress_window_s",
          no_progress_window_s, "finite and > 0");
  require(finite(no_progress_distance_m) && no_progress_distance_m > 0.0, "episode.no_progress_distance_m",
          no_progress_distance_m, "finite and > 0");
  require(finite(no_progress_turn_rad) && no_progress_turn_rad > 0.0, "episode.no_progress_turn_rad",
          no_progress_turn_rad, "finite and > 0");
  require(finite(coverage_sample_period_s) && coverage_sample_period_s >= dt_s, "episode.coverage_sample_period_s",
          coverage_sample_period_s, "finite and >= dt_s");
  require(finite(stuck_wait_s) && stuck_wait_s >= 0.0, "episode.stuck_wait_s", stuck_wait_s, "finite and >= 0");
  require(finite(return_time_limit_s) && return_time_limit_s > 0.0, "episode.return_time_limit_s", return_time_limit_s,
          "finite and > 0");
  require(finite(return_clearance_m) && return_clearance_m >= 0.0, "episode.return_clearance_m", return_clearance_m,
          "finite and >= 0");
}

void FaultParams::validate() const {
  try {
    (void)parseFaults(enabled);
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError(std::string("SimParams: faults.enabled: ") + e.what());
  }
  auto nonneg = [](double v) { return finite(v) && v >= 0.0; };
  auto positive = [](double v) { return finite(v) && v > 0.0; };
  require(nonneg(dropout_rate_hz), "faults.dropout_rate_hz", dropout_rate_hz, "finite and >= 0");
  require(positive(dropout_max_s) && dropout_max_s <= 60.0, "faults.dropout_max_s", dropout_max_s, "in (0, 60]");
  require(finite(spurious_probability) && spurious_probability >= 0.0 && spurious_probability <= 1.0,
          "faults.spurious_probability", spurious_probability, "in [0, 1]");
  require(nonneg(spurious_max_range_m), "faults.spurious_max_range_m", spurious_max_range_m, "finite and >= 0");
  require(glass_panels >= 0, "faults.glass_panels", glass_panels, ">= 0");
  require(positive(glass_panel_length_m), "faults.glass_panel_length_m", glass_panel_length_m, "finite and > 0");
  require(finite(glass_min_incidence_rad) && glass_min_incidence_rad > 0.0 && glass_min_incidence_rad < 0.5 * M_PI,
          "faults.glass_min_incidence_rad", glass_min_incidence_rad, "in (0, pi/2)");
  require(positive(map_period_s), "faults.map_period_s", map_period_s, "finite and > 0");
  require(mover_count >= 0 && mover_count <= 100, "faults.mover_count", mover_count, "in [0, 100]");
  require(positive(mover_radius_m), "faults.mover_radius_m", mover_radius_m, "finite and > 0");
  require(positive(mover_speed_min_mps), "faults.mover_speed_min_mps", mover_speed_min_mps, "finite and > 0");
  require(finite(mover_speed_max_mps) && mover_speed_max_mps >= mover_speed_min_mps, "faults.mover_speed_max_mps",
          mover_speed_max_mps, "finite and >= mover_speed_min_mps");
  require(nonneg(mover_pause_max_s), "faults.mover_pause_max_s", mover_pause_max_s, "finite and >= 0");
  require(nonneg(mover_start_clear_m), "faults.mover_start_clear_m", mover_start_clear_m, "finite and >= 0");
  require(finite(door_share) && door_share >= 0.0 && door_share <= 1.0, "faults.door_share", door_share, "in [0, 1]");
  require(positive(door_mean_open_s), "faults.door_mean_open_s", door_mean_open_s, "finite and > 0");
  require(positive(door_mean_closed_s), "faults.door_mean_closed_s", door_mean_closed_s, "finite and > 0");
  require(nonneg(door_keep_clear_m), "faults.door_keep_clear_m", door_keep_clear_m, "finite and >= 0");
  require(nonneg(drift_translation_m_per_sqrt_m) && drift_translation_m_per_sqrt_m <= 1.0,
          "faults.drift_translation_m_per_sqrt_m", drift_translation_m_per_sqrt_m, "in [0, 1]");
  require(nonneg(drift_heading_rad_per_sqrt_m) && drift_heading_rad_per_sqrt_m <= 1.0,
          "faults.drift_heading_rad_per_sqrt_m", drift_heading_rad_per_sqrt_m, "in [0, 1]");
  require(nonneg(drift_heading_rad_per_sqrt_rad) && drift_heading_rad_per_sqrt_rad <= 1.0,
          "faults.drift_heading_rad_per_sqrt_rad", drift_heading_rad_per_sqrt_rad, "in [0, 1]");
  require(positive(drift_correction_period_s), "faults.drift_correction_period_s", drift_correction_period_s,
          "finite and > 0");
  require(nonneg(drift_jump_rate_hz), "faults.drift_jump_rate_hz", drift_jump_rate_hz, "finite and >= 0");
  require(nonneg(drift_jump_m) && drift_jump_m <= 2.0, "faults.drift_jump_m", drift_jump_m, "in [0, 2]");
  require(nonneg(drift_jump_rad) && drift_jump_rad <= M_PI, "faults.drift_jump_rad", drift_jump_rad, "in [0, pi]");
}

void SimParams::validate() const {
  robot.validate();
  lidar.validate();
  mapper.validate();
  follower.validate();
  episode.validate();
  faults.validate();
  require(faults.map_period_s >= episode.dt_s, "faults.map_period_s", faults.map_period_s, ">= episode.dt_s");
  require(std::isfinite(episode.blocked_check_margin_m) && episode.blocked_check_margin_m >= 0.0 &&
              episode.blocked_check_margin_m < robot.radius_m,
          "episode.blocked_check_margin_m", episode.blocked_check_margin_m, "in [0, robot.radius_m)");
  require(follower.regulated_min_speed_mps <= robot.v_max_mps, "follower.regulated_min_speed_mps",
          follower.regulated_min_speed_mps, "<= robot.v_max_mps");
  require(follower.approach_min_speed_mps <= robot.v_max_mps, "follower.approach_min_speed_mps",
          follower.approach_min_speed_mps, "<= robot.v_max_mps");
  require(lidar.range_max_m > robot.radius_m, "lidar.range_max_m", lidar.range_max_m, "> robot.radius_m");
  // Backing into a blind cone leaves the target behind unseen until the robot stands on it.
  require(!follower.reverse || lidar.fov_rad >= 2.0 * M_PI - 1e-9, "lidar.fov_rad", lidar.fov_rad,
          "2π (a full circle) with follower.reverse");
}

}  // namespace gvdtg::sim
