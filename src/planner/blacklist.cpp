// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/blacklist.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "gvdtg/common/error.hpp"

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
    return;
  }
  entries_.push_back({p, t, std::move(reason)});
}

bool Blacklist::contains(Point2 p) const {
  return find(p) != nullptr;
}

const BlacklistEntry* Blacklist::find(Point2 p) const {
  const std::size_t i = nearest(p, true);
  return i < entries_.size() ? &entries_[i] : nullptr;
}

int Blacklist::onMapChange(const OccupancyGrid& map, const MapDelta& delta, double t) {
  if (delta.changed.empty()) return 0;
  const int rc = static_cast<int>(std::ceil(params_.retry_radius_m / map.resolution()));
  const double r2 = params_.retry_radius_m * params_.retry_radius_m;
  int lifted = 0;
  for (BlacklistEntry& e : entries_) {
    if (!e.active) continue;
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

}  // namespace gvdtg::planner
