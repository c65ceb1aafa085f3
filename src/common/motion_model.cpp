// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/common/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gvdtg/common/error.hpp"

namespace gvdtg {

void MotionLimits::validate() const {
  auto require = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw InvalidParamsError(std::string(name) + " = " + std::to_string(v) + ": must be finite and > 0");
    }
  };
  require(v_max_mps, "v_max_mps");
  require(omega_max_radps, "omega_max_radps");
  if (!std::isfinite(turn_lookahead_m) || turn_lookahead_m < 0.0) {
    throw InvalidParamsError("turn_lookahead_m = " + std::to_string(turn_lookahead_m) + ": must be finite and >= 0");
  }
  if (!std::isfinite(turn_arc_radius_m) || turn_arc_radius_m < 0.0) {
    throw InvalidParamsError("turn_arc_radius_m = " + std::to_string(turn_arc_radius_m) + ": must be finite and >= 0");
  }
}

namespace {

// Douglas-Peucker: the vertices of path[a..b] that lie farther than `tol` from the chord a-b.
void keepFar(const std::vector<Point2>& path, std::size_t a, std::size_t b, double tol, std::vector<char>& keep) {
  if (b <= a + 1) return;
  const Point2 ab = path[b] - path[a];
  const double len = std::hypot(ab.x, ab.y);
  double worst = -1.0;
  std::size_t at = a;
  for (std::size_t i = a + 1; i < b; ++i) {
    const Point2 ap = path[i] - path[a];
    const double d = len > 1e-12 ? std::fabs(ab.x * ap.y - ab.y * ap.x) / len : std::hypot(ap.x, ap.y);
    if (d > worst) {
      worst = d;
      at = i;
    }
  }
  if (worst <= tol) return;
  keep[at] = 1;
  keepFar(path, a, at, tol, keep);
  keepFar(path, at, b, tol, keep);
}

}  // namespace

PathTime pathTime(const std::vector<Point2>& raw, double start_yaw, const MotionLimits& limits) {
  // With a lookahead, the controller drives through the wiggles of a grid path that stay within
  // kWiggleM of a straight line: their heading changes are not turned.
  constexpr double kWiggleM = 0.05;
  constexpr double kShortLegM = 0.25;
  std::vector<Point2> path = raw;
  if (limits.turn_lookahead_m > 0.0 && raw.size() > 2) {
    std::vector<char> keep(raw.size(), 0);
    keep.front() = keep.back() = 1;
    keepFar(raw, 0, raw.size() - 1, kWiggleM, keep);
    // Nor does it turn for a vertex within kShortLegM of the previous one (a step out of the
    // inflation, a detour vertex): its lookahead passes over it.
    path.assign(1, raw.front());
    for (std::size_t i = 1; i < raw.size(); ++i) {
      if (keep[i] && (i + 1 == raw.size() || distance(raw[i], path.back()) >= kShortLegM)) path.push_back(raw[i]);
    }
  }
  PathTime t;
  double heading = start_yaw;
  double previous_leg = -1.0;  // the leg before the current vertex [m]; < 0 at the start
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double dx = path[k].x - path[k - 1].x;
    const double dy = path[k].y - path[k - 1].y;
    const double len = std::hypot(dx, dy);
    if (len < 1e-12) continue;
    const double h = std::atan2(dy, dx);
    const double turn = std::fabs(wrapAngle(h - heading));
    t.turn_rad += turn;
    // The robot drives while it turns over the path it rounds: at the start only the leg ahead.
    double rounded = std::min(limits.turn_lookahead_m, 0.5 * len);
    if (previous_leg >= 0.0) {
      rounded = std::min(rounded, 0.5 * previous_leg) * 2.0;
    } else {
      rounded += limits.turn_arc_radius_m * std::fabs(std::sin(turn));
    }
    t.overlap_s += std::min(turn / limits.omega_max_radps, rounded / limits.v_max_mps);
    heading = h;
    previous_leg = len;
    t.length_m += len;
  }
  t.drive_s = t.length_m / limits.v_max_mps;
  t.turn_s = t.turn_rad / limits.omega_max_radps;
  return t;
}

}  // namespace gvdtg
