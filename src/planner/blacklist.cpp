// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/blacklist.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/footprint.hpp"

namespace gvdtg::planner {

void BlacklistParams::validate(const char* section) const {
  auto bad = [&](const char* f, double v, const char* range) {
    throw InvalidParamsError(std::string(section) + "." + f + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m)) bad("blacklist_radius_m", radius_m, ">= 0");
  if (!(retry_radius_m >= 0.0) || !std::isfinite(retry_radius_m)) bad("retry_radius_m", retry_radius_m, ">= 0");
  if (retry_min_cells < 1) bad("retry_min_cells", retry_min_cells, ">= 1");
  if (!(retry_backoff_s >= 0.0) || !std::isfinite(retry_backoff_s)) bad("retry_backoff_s", retry_backoff_s, ">= 0");
  if (max_retries < 0) bad("max_retries", max_retries, ">= 0");
}

Blacklist::Blacklist(BlacklistParams params) : params_(params) {}

std::size_t Blacklist::nearest(Point2 p, bool active) const {
  std::size_t best = entries_.size();
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const double d = distance(entries_[i].at, p);
    if (entries_[i].active == active && d < params_.radius_m && d < best_d) {
      best = i;
      best_d = d;
    }
  }
  return best;
}

void Blacklist::add(Point2 p, double t, std::string reason) {
  if (const std::size_t i = nearest(p, false); i < entries_.size()) {
    BlacklistEntry& e = entries_[i];
    e.active = true;
    e.since_s = t;
    e.reason = std::move(reason);
    e.changed_cells = 0;
    e.blocked_by.clear();
    return;
  }
  BlacklistEntry e;
  e.at = p;
  e.since_s = t;
  e.reason = std::move(reason);
  entries_.push_back(std::move(e));
}

bool Blacklist::contains(Point2 p) const {
  return find(p) != nullptr;
}

const BlacklistEntry* Blacklist::find(Point2 p) const {
  const std::size_t i = nearest(p, true);
  return i < entries_.size() ? &entries_[i] : nullptr;
}

bool Blacklist::attachBlock(Point2 p, std::vector<Point2> cells) {
  const std::size_t i = nearest(p, true);
  if (i == entries_.size() || cells.empty()) return false;
  entries_[i].blocked_by = std::move(cells);
  return true;
}

namespace {
bool allClear(const OccupancyGrid& map, const std::vector<Point2>& cells) {
  for (const Point2& w : cells) {
    const CellIndex c = map.worldToCell(w);
    if (map.inBounds(c) && map(c.x, c.y) == CellState::Occupied) return false;
  }
  return true;
}
}  // namespace

int Blacklist::onMapChange(const OccupancyGrid& map, const MapDelta& delta, double t) {
  if (delta.changed.empty()) return 0;
  const int rc = static_cast<int>(std::ceil(params_.retry_radius_m / map.resolution()));
  const double r2 = params_.retry_radius_m * params_.retry_radius_m;
  int lifted = 0;
  for (BlacklistEntry& e : entries_) {
    if (!e.active) continue;
    if (!e.blocked_by.empty() && e.retries < params_.max_retries && allClear(map, e.blocked_by)) {
      e.active = false;
      e.blocked_by.clear();
      ++e.retries;
      ++lifted;
      continue;
    }
    const CellIndex c = map.worldToCell(e.at);
    const CellRect near{c.x - rc, c.y - rc, c.x + rc + 1, c.y + rc + 1};
    if (delta.bbox.intersected(near).empty()) continue;
    for (const std::size_t i : delta.changed) {
      const CellIndex k = map.cellOf(i);
      if (!near.contains(k.x, k.y)) continue;
      const Point2 w = map.cellToWorld(k);
      const double dx = w.x - e.at.x, dy = w.y - e.at.y;
      if (dx * dx + dy * dy <= r2) ++e.changed_cells;
    }
    const double due = e.since_s + params_.retry_backoff_s * std::ldexp(1.0, e.retries);
    if (e.retries < params_.max_retries && e.changed_cells >= params_.retry_min_cells && t >= due) {
      e.active = false;
      ++e.retries;
      ++lifted;
    }
  }
  return lifted;
}

int Blacklist::recheck(Point2 p) {
  int lifted = 0;
  for (BlacklistEntry& e : entries_) {
    if (e.active && !e.rechecked && distance(e.at, p) < params_.radius_m) {
      e.active = false;
      e.rechecked = true;
      ++lifted;
    }
  }
  return lifted;
}

std::string describe(const BlacklistEntry& e) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "blacklisted at %.0f s", e.since_s);
  std::string s = buf;
  if (!e.reason.empty()) s += ": " + e.reason;
  if (e.retries > 0) s += ", retried " + std::to_string(e.retries) + "x";
  if (!e.blocked_by.empty()) {
    std::snprintf(buf, sizeof buf, ", retried once (%.2f, %.2f) clears", e.blocked_by.front().x,
                  e.blocked_by.front().y);
    s += buf;
  }
  if (e.rechecked) s += ", re-checked before the end";
  return s;
}

std::vector<Point2> Blacklist::active() const {
  std::vector<Point2> out;
  for (const BlacklistEntry& e : entries_) {
    if (e.active) out.push_back(e.at);
  }
  return out;
}

std::vector<Point2> Blacklist::rechecked() const {
  std::vector<Point2> out;
  for (const BlacklistEntry& e : entries_) {
    if (e.active && e.rechecked) out.push_back(e.at);
  }
  return out;
}

std::vector<Point2> cellsBlockingPath(const OccupancyGrid& map, const std::vector<Point2>& path, double radius_m,
                                      std::size_t max_cells) {
  std::vector<Point2> out;
  if (path.size() < 2 || map.empty()) return out;
  // The cells under the robot's own disk at the start (a noisy hit beside it) are not the block.
  std::vector<std::size_t> seen;
  diskOverlaps(map, path.front(), radius_m, [&](int x, int y) {
    if (map.inBounds(x, y) &&
        diskOverlaps(map, path.front(), radius_m, [&](int cx, int cy) { return cx == x && cy == y; }))
      seen.push_back(map.index(x, y));
    return false;
  });
  const double step = 0.5 * map.resolution();
  for (std::size_t i = 0; i + 1 < path.size() && out.size() < max_cells; ++i) {
    const double len = distance(path[i], path[i + 1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int j = 0; j <= n && out.size() < max_cells; ++j) {
      const double f = static_cast<double>(j) / n;
      const Point2 q{path[i].x + f * (path[i + 1].x - path[i].x), path[i].y + f * (path[i + 1].y - path[i].y)};
      // diskOverlaps() visits the disk's bounding square; a cell counts when the disk overlaps it.
      diskOverlaps(map, q, radius_m, [&](int x, int y) {
        if (!map.inBounds(x, y) || map(x, y) != CellState::Occupied || out.size() >= max_cells) return false;
        const std::size_t k = map.index(x, y);
        if (std::find(seen.begin(), seen.end(), k) != seen.end()) return false;
        if (!diskOverlaps(map, q, radius_m, [&](int cx, int cy) { return cx == x && cy == y; })) return false;
        seen.push_back(k);
        out.push_back(map.cellToWorld(CellIndex{x, y}));
        return false;
      });
    }
  }
  return out;
}

}  // namespace gvdtg::planner
