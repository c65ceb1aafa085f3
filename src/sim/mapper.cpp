// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/mapper.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/ray_traversal.hpp"

namespace gvdtg::sim {

LogOddsMapper::LogOddsMapper(int width, int height, double resolution_m, Point2 origin, const MapperParams& params)
    : params_(params), map_(width, height, resolution_m, origin, CellState::Unknown) {
  params_.validate();
  logodds_.assign(map_.size(), 0.0f);
  touched_stamp_.assign(map_.size(), 0);
}

CellRect LogOddsMapper::takeChangedBox() {
  const CellRect r = changed_box_;
  changed_box_ = {};
  return r;
}

std::vector<CellChange> LogOddsMapper::assign(const LogOddsMapper& other) {
  if (other.map_.width() != map_.width() || other.map_.height() != map_.height()) {
    throw InvalidParamsError("LogOddsMapper::assign(): the other map is " + std::to_string(other.map_.width()) + "x" +
                             std::to_string(other.map_.height()) + " cells, this one " + std::to_string(map_.width()) +
                             "x" + std::to_string(map_.height()));
  }
  std::vector<CellChange> changes;
  for (int y = 0; y < map_.height(); ++y) {
    for (int x = 0; x < map_.width(); ++x) {
      const std::size_t i = map_.index(x, y);
      logodds_[i] = other.logodds_[i];
      if (map_[i] == other.map_[i]) continue;
      changes.push_back({i, map_[i], other.map_[i]});
      map_[i] = other.map_[i];
      changed_box_ = changed_box_.united(CellRect{x, y, x + 1, y + 1});
    }
  }
  return changes;
}

std::vector<CellChange> LogOddsMapper::shiftBlock(const CellRect& block, int dx, int dy) {
  const CellRect from = block.intersected(map_.bounds());
  if (from.empty() || (dx == 0 && dy == 0)) return {};
  const CellRect to = CellRect{from.x0 + dx, from.y0 + dy, from.x1 + dx, from.y1 + dy}.intersected(map_.bounds());
  // Copies first: source and destination overlap for shifts smaller than the block.
  std::vector<float> odds(static_cast<std::size_t>(from.width()) * static_cast<std::size_t>(from.height()));
  std::vector<CellState> states(odds.size());
  for (int y = from.y0; y < from.y1; ++y) {
    for (int x = from.x0; x < from.x1; ++x) {
      const std::size_t k = static_cast<std::size_t>(y - from.y0) * from.width() + (x - from.x0);
      odds[k] = logodds_[map_.index(x, y)];
      states[k] = map_(x, y);
    }
  }
  const OccupancyGrid before = map_;
  for (int y = from.y0; y < from.y1; ++y) {
    for (int x = from.x0; x < from.x1; ++x) {
      logodds_[map_.index(x, y)] = 0.0f;
      map_(x, y) = CellState::Unknown;
    }
  }
  for (int y = to.y0; y < to.y1; ++y) {
    for (int x = to.x0; x < to.x1; ++x) {
      const std::size_t k = static_cast<std::size_t>(y - dy - from.y0) * from.width() + (x - dx - from.x0);
      logodds_[map_.index(x, y)] = odds[k];
      map_(x, y) = states[k];
    }
  }
  std::vector<CellChange> changes;
  const CellRect touched = from.united(to);
  for (int y = touched.y0; y < touched.y1; ++y) {
    for (int x = touched.x0; x < touched.x1; ++x) {
      const std::size_t i = map_.index(x, y);
      if (before[i] == map_[i]) continue;
      changes.push_back({i, before[i], map_[i]});
      changed_box_ = changed_box_.united(CellRect{x, y, x + 1, y + 1});
    }
  }
  return changes;
}

std::vector<CellChange> LogOddsMapper::integrate(const Scan& scan) {
  ++scan_id_;
  const std::uint32_t miss_stamp = 2 * scan_id_;
  const std::uint32_t hit_stamp = 2 * scan_id_ + 1;
  touched_.clear();
  // Each cell is updated at most once per scan; a hit in the scan wins over misses.
  auto mark = [&](int x, int y, bool hit) {
    const std::size_t i = map_.index(x, y);
    if (touched_stamp_[i] < miss_stamp) touched_.push_back(i);
    if (hit) {
      touched_stamp_[i] = hit_stamp;
    } else if (touched_stamp_[i] < miss_stamp) {
      touched_stamp_[i] = miss_stamp;
    }
  };
  const Point2 o = scan.pose.position();
  for (std::size_t b = 0; b < scan.size(); ++b) {
    const float r = scan.ranges[b];
    if (!std::isfinite(r)) continue;
    const bool hit = scan.hit[b] != 0;
    const double length = hit ? r + params_.hit_extension_m : r;
    traverseRay(map_, o, scan.beamAngle(b), length, [&](int x, int y, double, double, bool last) {
      if (!map_.inBounds(x, y)) return false;
      mark(x, y, hit && last);
      return true;
    });
  }
  std::vector<CellChange> changes;
  for (const std::size_t i : touched_) {
    const float delta = touched_stamp_[i] == hit_stamp ? static_cast<float>(params_.logodds_hit)
                                                       : static_cast<float>(params_.logodds_miss);
    logodds_[i] = std::clamp(logodds_[i] + delta, static_cast<float>(params_.logodds_min),
                             static_cast<float>(params_.logodds_max));
    const CellState before = map_[i];
    const CellState after =
        logodds_[i] > static_cast<float>(params_.occupied_threshold) ? CellState::Occupied : CellState::Free;
    if (after != before) {
      map_[i] = after;
      changes.push_back({i, before, after});
      const CellIndex c = map_.cellOf(i);
      changed_box_ = changed_box_.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
    }
  }
  std::sort(changes.begin(), changes.end(), [](const CellChange& a, const CellChange& b) { return a.index < b.index; });
  return changes;
}

}  // namespace gvdtg::sim
