// SPDX-License-Identifier: BSD-3-Clause
// Plain value types shared by every module. Units: metres, radians, seconds.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>

namespace gvdtg {

/// A metric position in the map frame [m].
struct Point2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

inline Point2 operator+(Point2 a, Point2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Point2 operator-(Point2 a, Point2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Point2 operator*(double s, Point2 a) {
  return {s * a.x, s * a.y};
}
inline double norm(Point2 a) {
  return std::hypot(a.x, a.y);
}
inline double distance(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// A planar pose in the map frame: position [m] and heading [rad], yaw measured from +x.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Point2 position() const { return {x, y}; }
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// A grid cell: column `x` (grows with world x) and row `y` (grows with world y; row 0 is the
/// bottom of the map, as in nav_msgs/OccupancyGrid). See docs/conventions.md.
struct CellIndex {
  int x = 0;
  int y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

/// An axis-aligned rectangle of cells, [x0, x1) × [y0, y1). Empty when x1 <= x0 or y1 <= y0.
struct CellRect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return empty() ? 0 : x1 - x0; }
  int height() const { return empty() ? 0 : y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  /// Grows the rectangle by `margin` cells on every side.
  CellRect expanded(int margin) const { return {x0 - margin, y0 - margin, x1 + margin, y1 + margin}; }
  /// Smallest rectangle holding both (an empty operand is ignored).
  CellRect united(const CellRect& o) const;
  CellRect intersected(const CellRect& o) const;
  friend bool operator==(const CellRect&, const CellRect&) = default;
};

inline CellRect CellRect::united(const CellRect& o) const {
  if (empty()) return o;
  if (o.empty()) return *this;
  return {x0 < o.x0 ? x0 : o.x0, y0 < o.y0 ? y0 : o.y0, x1 > o.x1 ? x1 : o.x1, y1 > o.y1 ? y1 : o.y1};
}
inline CellRect CellRect::intersected(const CellRect& o) const {
  CellRect r{x0 > o.x0 ? x0 : o.x0, y0 > o.y0 ? y0 : o.y0, x1 < o.x1 ? x1 : o.x1, y1 < o.y1 ? y1 : o.y1};
  return r.empty() ? CellRect{} : r;
}

/// Wraps an angle into (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace gvdtg

template <>
struct std::hash<gvdtg::CellIndex> {
  std::size_t operator()(const gvdtg::CellIndex& c) const noexcept {
    return std::hash<std::uint64_t>{}((static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x)) << 32) |
                                      static_cast<std::uint32_t>(c.y));
  }
};
