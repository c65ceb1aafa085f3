// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/frontier_neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace gvdtg::planner::internal {
namespace {

// Whether node n's disk grown by two cells (of `res`) can reach the box [lo, hi] of a frontier
// group's cell centres.
bool diskReachesBox(const GvdNode& n, Point2 lo, Point2 hi, double res) {
  const double reach = n.radius_m + 2.0 * res + 1e-6;  // + 1 um: rounding of the box sums
  return !(n.position.x < lo.x - reach || n.position.x > hi.x + reach || n.position.y < lo.y - reach ||
           n.position.y > hi.y + reach);
}

}  // namespace

const std::vector<int>& NearestNodes::find(const topology::PointIndex& index, std::size_t key, Point2 stand,
                                           int cycle) {
  Entry* kept = cache_.find(key, cycle);
  if (kept != nullptr && kept->value.stand == stand) return kept->value.ids;
  // One more than needed: when the next one lies as far as the last, the 12 are not unique, and
  // the answer is the index's own 12-NN answer, not kept.
  index.kNearest(stand, kAttachNearest + 1, near_);
  if (near_.size() > kAttachNearest && near_[kAttachNearest].distance_sq == near_[kAttachNearest - 1].distance_sq) {
    if (kept != nullptr) cache_.erase(key);
    index.kNearest(stand, kAttachNearest, near_);
    scratch_.clear();
    for (const auto& nb : near_) scratch_.push_back(nb.id);
    return scratch_;
  }
  if (near_.size() > kAttachNearest) near_.resize(kAttachNearest);
  Answer& a = cache_.findOrAdd(key, cycle).first->value;
  a.stand = stand;
  a.ids.clear();
  for (const auto& nb : near_) a.ids.push_back(nb.id);
  // With fewer than 12 nodes in the index any new node joins the answer.
  a.reach_sq = near_.size() < kAttachNearest ? std::numeric_limits<double>::infinity() : near_.back().distance_sq;
  return a.ids;
}

void NearestNodes::onGvdChange(const std::vector<GvdNode>& added, const std::vector<int>& removed, bool reset,
                               int cycle) {
  if (reset) {
    cache_.clear();
    return;
  }
  cache_.evictUnusedBefore(cycle - 1);  // not asked for last cycle: its frontier is gone or moved
  std::vector<int> gone = removed;
  std::sort(gone.begin(), gone.end());
  cache_.dropIf([&](std::size_t, const Entry& e) {
    for (const int id : e.value.ids) {
      if (std::binary_search(gone.begin(), gone.end(), id)) return true;
    }
    // A node as near as the last kept one may displace it (or tie with it): 1e-9 relative slack
    // over the index's own rounding of the squared distance.
    const double limit = e.value.reach_sq * (1.0 + 1e-9) + 1e-12;
    for (const GvdNode& n : added) {
      const double dx = n.position.x - e.value.stand.x, dy = n.position.y - e.value.stand.y;
      if (dx * dx + dy * dy <= limit) return true;
    }
    return false;
  });
}

std::vector<const GvdNode*> UncoveredFrontiers::changedSinceLast(const std::vector<const GvdNode*>& covering,
                                                                 std::vector<GvdNode>& now) const {
  // The covering nodes that came or went since the last cached call (both lists ascending by
  // id; a node never changes under its id).
  std::vector<const GvdNode*> changed;
  now.reserve(covering.size());
  for (const GvdNode* n : covering) now.push_back(*n);
  auto a = covering_.begin();
  auto b = now.begin();
  while (a != covering_.end() || b != now.end()) {
    if (b == now.end() || (a != covering_.end() && a->id < b->id)) {
      changed.push_back(&*a++);
    } else if (a == covering_.end() || b->id < a->id) {
      changed.push_back(&*b++);
    } else {
      ++a;
      ++b;
    }
  }
  return changed;
}

UncoveredFrontiers::Verdict UncoveredFrontiers::judge(const OccupancyGrid& map, const OccupancyGrid& work,
                                                      const frontier::FrontierGroup& g,
                                                      const std::vector<const GvdNode*>& covering) {
  Verdict v;
  // The nodes whose disk (+ 2 cells) reaches the box of the group's cell centres, in their order.
  v.lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  v.hi = {-v.lo.x, -v.lo.y};
  for (const CellIndex& c : g.cells) {
    const Point2 p = work.cellToWorld(c);
    v.lo = {std::min(v.lo.x, p.x), std::min(v.lo.y, p.y)};
    v.hi = {std::max(v.hi.x, p.x), std::max(v.hi.y, p.y)};
  }
  near_.clear();
  for (const GvdNode* n : covering) {
    if (diskReachesBox(*n, v.lo, v.hi, work.resolution())) near_.push_back(n);
  }
  // Covered when most of its cells lie within (a cell of) a GVD frontier disk.
  std::size_t covered = 0;
  for (const CellIndex& c : g.cells) {
    const Point2 p = map.cellToWorld(c);
    for (const GvdNode* n : near_) {
      const double reach = n->radius_m + 2.0 * map.resolution();
      // hypot(dx, dy) >= max(|dx|, |dy|): the box test only skips disks that cannot hold p.
      if (std::abs(p.x - n->position.x) > reach || std::abs(p.y - n->position.y) > reach) continue;
      if (distance(p, n->position) <= reach) {
        ++covered;
        break;
      }
    }
  }
  v.covered = 2 * covered >= g.cells.size();
  if (v.covered) return v;
  // Stand where the robot fits, as close to the group's centroid as possible (the distances
  // computed once; std::sort sees the same comparisons, so the order is the same): every
  // (size / 8)-th cell by distance is tried.
  by_distance_.clear();
  for (const CellIndex& c : g.cells) by_distance_.emplace_back(distance(map.cellToWorld(c), g.centroid), c);
  std::sort(by_distance_.begin(), by_distance_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t step = std::max<std::size_t>(1, by_distance_.size() / 8);
  for (std::size_t k = 0; k < by_distance_.size(); k += step) v.tries.push_back(by_distance_[k].second);
  return v;
}

std::vector<Point2> UncoveredFrontiers::stands(const OccupancyGrid& map, const OccupancyGrid& work,
                                               const std::vector<frontier::FrontierGroup>& groups,
                                               const std::vector<std::uint64_t>& stamps,
                                               const std::vector<const GvdNode*>& covering, const Escape& escape,
                                               bool cached) {
  std::vector<GvdNode> now;
  const std::vector<const GvdNode*> changed = changedSinceLast(covering, now);
  if (cached) ++calls_;
  std::vector<Point2> out;
  auto tryStands = [&](const Verdict& v) {
    if (v.covered) return;
    for (const CellIndex& c : v.tries) {
      if (const auto esc = escape(map.cellToWorld(c))) {
        out.push_back(map.cellToWorld(*esc));
        return;
      }
    }
  };
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    if (cached) {
      Entry* e = cache_.find(stamps[gi], calls_);
      if (e != nullptr && std::none_of(changed.begin(), changed.end(), [&](const GvdNode* n) {
            return diskReachesBox(*n, e->value.lo, e->value.hi, map.resolution());
          })) {
        tryStands(e->value);
        continue;
      }
    }
    Verdict v = judge(map, work, groups[gi], covering);
    tryStands(v);
    if (cached) cache_.findOrAdd(stamps[gi], calls_).first->value = std::move(v);
  }
  if (cached) {
    cache_.evictUnusedBefore(calls_);  // groups gone
    covering_ = std::move(now);
  }
  return out;
}

}  // namespace gvdtg::planner::internal
