// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/ray_visibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gvdtg::planner::internal {

void RayVisibility::buildRays(int r) {
  // The cells each ray crosses, as offsets from the stand cell with the half-cell step that
  // first reaches them (half-cell steps from its centre, repeats dropped): the same for every
  // stand cell. Built for the longest range asked so far; a shorter range is a prefix.
  range_ = r;
  cells_.clear();
  steps_.clear();
  slot_.clear();  // the tables derived from it are made again
  starts_.assign(1, 0);
  constexpr int kRays = 180;
  for (int k = 0; k < kRays; ++k) {
    const double a = 2.0 * M_PI * k / kRays;
    const double dx = std::cos(a), dy = std::sin(a);
    CellIndex last{0, 0};
    for (int step = 1; step <= 2 * r; ++step) {
      const double len = 0.5 * step;
      const CellIndex o{static_cast<int>(std::floor(0.5 + len * dx)), static_cast<int>(std::floor(0.5 + len * dy))};
      if (o == last) continue;
      last = o;
      cells_.push_back(o);
      steps_.push_back(step);
    }
    starts_.push_back(cells_.size());
  }
}

void RayVisibility::deriveTables(int map_width, int r) {
  // Seen-marks over the window of the table's range (every range's cells lie in it), each ray
  // cell's slot there and its offset in the map, and where each ray stops at range r.
  const int big = range_;
  const std::size_t big_side = 2 * static_cast<std::size_t>(big) + 1;
  if (slot_.size() != cells_.size()) {
    slot_.resize(cells_.size());
    for (std::size_t j = 0; j < cells_.size(); ++j) {
      slot_[j] = static_cast<std::uint32_t>(static_cast<std::size_t>(cells_[j].y + big) * big_side +
                                            static_cast<std::size_t>(cells_[j].x + big));
    }
    width_ = -1;
    ends_r_ = -1;
  }
  if (width_ != map_width) {
    width_ = map_width;
    lin_.resize(cells_.size());
    for (std::size_t j = 0; j < cells_.size(); ++j)
      lin_[j] = static_cast<std::ptrdiff_t>(cells_[j].y) * width_ + cells_[j].x;
  }
  if (ends_r_ != r) {
    ends_r_ = r;
    ends_.resize(starts_.size() - 1);
    for (std::size_t k = 0; k + 1 < starts_.size(); ++k) {
      std::size_t j = starts_[k];
      while (j < starts_[k + 1] && steps_[j] <= 2 * r) ++j;
      ends_[k] = j;
    }
  }
  const std::size_t window = big_side * big_side;
  if (seen_.size() < window || stamp_ == std::numeric_limits<std::uint32_t>::max()) {
    seen_.assign(std::max(window, seen_.size()), 0);
    stamp_ = 0;
  }
}

std::size_t RayVisibility::countRays(const OccupancyGrid& map, CellIndex c0, int r, std::size_t cap) {
  const std::uint32_t stamp = ++stamp_;
  std::size_t count = 0;
  // Each ray reads its cells in order until an Occupied cell or the map's edge; an Unknown cell
  // counts once over all rays. Away from the edge no cell needs a bounds test.
  const bool inside = c0.x - r >= 0 && c0.y - r >= 0 && c0.x + r < map.width() && c0.y + r < map.height();
  const CellState* centre = inside ? map.data().data() + map.index(c0) : nullptr;
  for (std::size_t k = 0; k + 1 < starts_.size(); ++k) {
    for (std::size_t j = starts_[k]; j < ends_[k]; ++j) {
      const int x = c0.x + cells_[j].x, y = c0.y + cells_[j].y;
      if (!inside && !map.inBounds(x, y)) break;
      const CellState st = inside ? centre[lin_[j]] : map.get(x, y);
      if (st == CellState::Occupied) break;
      if (st != CellState::Unknown) continue;
      std::uint32_t& m = seen_[slot_[j]];
      if (m == stamp) continue;
      m = stamp;
      if (++count >= cap) return count;
    }
  }
  return count;
}

double RayVisibility::visibleUnknown(const OccupancyGrid& map, Point2 stand, std::size_t cap, double range_m) {
  const double res = map.resolution();
  const int r = static_cast<int>(std::ceil(range_m / res));
  if (range_ < r) buildRays(r);
  const CellIndex c0 = map.worldToCell(stand);
  // Every cell a ray reads lies in the window c0 +- r.
  Count* kept = nullptr;
  if (map.inBounds(c0) && r < 0x10000) {
    const std::uint64_t key = (static_cast<std::uint64_t>(map.index(c0)) << 16) | static_cast<std::uint64_t>(r);
    const auto [e, fresh] = cache_.findOrAdd(key, 0);
    if (fresh) e->box = CellRect{c0.x - r, c0.y - r, c0.x + r + 1, c0.y + r + 1};
    kept = &e->value;
    if (kept->cap >= cap || (kept->cap > 0 && kept->count < kept->cap)) {
      return static_cast<double>(std::min(kept->count, cap)) * res * res;
    }
  }
  deriveTables(map.width(), r);
  const std::size_t count = countRays(map, c0, r, cap);
  if (kept != nullptr) *kept = Count{cap, count};
  return static_cast<double>(count) * res * res;
}

void RayVisibility::onMapChange(const MapDelta& raw_delta, const MapDelta& work_delta) {
  cache_.dropReaching(raw_delta.full_reset || work_delta.full_reset, {raw_delta.bbox, work_delta.bbox});
}

bool isPocket(RayVisibility& rays, const OccupancyGrid& frontier_map, const ViewpointParams& vp, double r_max_m,
              Point2 robot, Point2 stand, const GvdNode* n) {
  const bool open = n != nullptr && n->radius_m >= r_max_m - 1e-9;
  const double range = vp.pocket_range_m + (open ? n->radius_m : 0.0);
  // The cell count at which a stand point sees pocket_gain_m2 of Unknown: the test needs no more.
  const double cell = frontier_map.resolution();
  const std::size_t cap = static_cast<std::size_t>(std::ceil(vp.pocket_gain_m2 / (cell * cell) - 1e-9));
  return vp.pocket_gain_m2 > 0.0 && distance(robot, stand) > vp.pocket_grab_m &&
         rays.visibleUnknown(frontier_map, stand, cap, range) < vp.pocket_gain_m2;
}

}  // namespace gvdtg::planner::internal
