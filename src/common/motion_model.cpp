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

// `path` cut into chords of length `step` (the last one shorter): the headings a controller
// steering at a carrot about that far ahead follows.
std::vector<Point2> resampled(const std::vector<Point2>& path, double step) {
  std::vector<Point2> out{path.front()};
  double carry = 0.0;  // path length since the last sample [m]
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2 a = path[i - 1];
    const double len = distance(a, path[i]);
    double s = step - carry;
    for (; s <= len; s += step) out.push_back(a + (s / len) * (path[i] - a));
    carry = len - (s - step);
  }
  if (distance(out.back(), path.back()) > 1e-9) out.push_back(path.back());
  return out;
}

PathTime pathTime(const std::vector<Point2>& raw, double start_yaw, const MotionLimits& limits) {
  // With a lookahead, the controller drives through the wiggles of a grid path that stay within
  // kWiggleM of a straight line: their heading changes are not turned.
  constexpr double kWiggleM = 0.05;
  constexpr double kShortLegM = 0.25;
  const bool rounds = limits.turn_lookahead_m > 0.0;
  std::vector<Point2> path = raw;
  if (rounds && raw.size() > 2) {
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
  if (path.size() < 2) return t;
  // The controller spreads a corner over its lookahead: heading changes are measured between
  // chords of half of it. Fitted on the paths gvdtg plans on S1-S4, driven by the simulator's
  // follower (tests/integration/motion_model_driven_test.cpp).
  if (rounds) path = resampled(path, 0.5 * limits.turn_lookahead_m);
  double heading = start_yaw;
  double first_turn = -1.0;  // the turn before the first leg [rad]; < 0 until it is known
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double len = distance(path[k - 1], path[k]);
    if (len < 1e-12) continue;
    const double h = std::atan2(path[k].y - path[k - 1].y, path[k].x - path[k - 1].x);
    const double turn = std::fabs(wrapAngle(h - heading));
    if (first_turn < 0.0) first_turn = turn;
    t.turn_rad += turn;
    heading = h;
    t.length_m += len;
  }
  t.drive_s = t.length_m / limits.v_max_mps;
  t.turn_s = t.turn_rad / limits.omega_max_radps;
  if (rounds && first_turn >= 0.0) {
    // The first turn is made mostly on the spot, but for the progress r·|sin e| on the widest
    // turning arc; the later turns are made while driving, and only turning faster than the
    // drive allows (on average more than ω_max / v_max per metre) adds time.
    const double first_s = first_turn / limits.omega_max_radps;
    const double along_s = t.turn_s - first_s;
    t.overlap_s = std::min(first_s, limits.turn_arc_radius_m * std::fabs(std::sin(first_turn)) / limits.v_max_mps) +
                  std::min(along_s, t.drive_s);
  }
  return t;
}

}  // namespace gvdtg
