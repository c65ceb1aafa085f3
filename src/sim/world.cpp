// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/world.hpp"

#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::sim {

bool collides(const OccupancyGrid& ground_truth, Point2 p, double radius_m) {
  return diskOverlaps(ground_truth, p, radius_m, [&](int x, int y) { return blocksGroundTruth(ground_truth, x, y); });
}

Pose2 integrateUnicycle(const Pose2& pose, double v_mps, double omega_radps, double dt_s) {
  Pose2 out = pose;
  const double dyaw = omega_radps * dt_s;
  if (std::abs(dyaw) < 1e-9) {
    const double mid = pose.yaw + 0.5 * dyaw;
    out.x += v_mps * dt_s * std::cos(mid);
    out.y += v_mps * dt_s * std::sin(mid);
  } else {
    const double r = v_mps / omega_radps;
    out.x += r * (std::sin(pose.yaw + dyaw) - std::sin(pose.yaw));
    out.y -= r * (std::cos(pose.yaw + dyaw) - std::cos(pose.yaw));
  }
  out.yaw = wrapAngle(pose.yaw + dyaw);
  return out;
}

std::vector<std::uint8_t> reachableFreeCells(const OccupancyGrid& gt, Point2 start, double radius_m) {
  const CellIndex s = gt.worldToCell(start);
  if (!gt.inBounds(s)) {
    throw InvalidParamsError("reachableFreeCells(): start (" + std::to_string(start.x) + ", " +
                             std::to_string(start.y) + ") is outside the map");
  }
  const std::vector<std::uint8_t> blocked = inflate(gt, radius_m, /*unknown_blocks=*/true);
  const int w = gt.width();
  const int h = gt.height();
  auto passable = [&](int x, int y) { return gt.inBounds(x, y) && !blocked[gt.index(x, y)]; };

  std::vector<std::uint8_t> component(gt.size(), 0);
  std::vector<std::size_t> stack;
  auto seed = [&](int x, int y) {
    if (passable(x, y) && !component[gt.index(x, y)]) {
      component[gt.index(x, y)] = 1;
      stack.push_back(gt.index(x, y));
    }
  };
  if (passable(s.x, s.y)) {
    seed(s.x, s.y);
  } else {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) seed(s.x + dx, s.y + dy);
  }
  while (!stack.empty()) {
    const CellIndex c = gt.cellOf(stack.back());
    stack.pop_back();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        if (dx != 0 && dy != 0 && !(passable(c.x + dx, c.y) && passable(c.x, c.y + dy))) continue;
        seed(c.x + dx, c.y + dy);
      }
    }
  }

  // Dilate back by the footprint: cells whose square a disk of radius_m at a cell centre overlaps.
  const std::vector<CellIndex> offsets = footprintOffsets(radius_m / gt.resolution());
  std::vector<std::uint8_t> out(gt.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!component[gt.index(x, y)]) continue;
      for (const CellIndex& o : offsets) {
        const int nx = x + o.x;
        const int ny = y + o.y;
        if (gt.inBounds(nx, ny) && gt(nx, ny) == CellState::Free) out[gt.index(nx, ny)] = 1;
      }
    }
  }
  return out;
}

}  // namespace gvdtg::sim
