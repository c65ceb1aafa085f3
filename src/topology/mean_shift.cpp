// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/mean_shift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <unordered_set>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "topology/internal/changed_cells.hpp"

namespace gvdtg::topology {
namespace {

[[noreturn]] void bad(const std::string& field, double value, const std::string& expected) {
  throw InvalidParamsError("MeanShiftParams: " + field + " = " + std::to_string(value) + "; expected " + expected);
}

double quantileOf(std::vector<double>& v, double q) {
  // Linear interpolation between closest ranks (numpy's default definition).
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}

}  // namespace

void MeanShiftParams::validate() const {
  if (!(quantile > 0.0 && quantile < 1.0)) bad("quantile", quantile, "a value in (0, 1)");
  if (exact_bandwidth_max_nodes < 2)
    bad("exact_bandwidth_max_nodes", static_cast<double>(exact_bandwidth_max_nodes), ">= 2");
  if (bandwidth_sample_pairs < 100)
    bad("bandwidth_sample_pairs", static_cast<double>(bandwidth_sample_pairs), ">= 100");
  if (!(bandwidth_max_m >= 0.0) || !std::isfinite(bandwidth_max_m))
    bad("bandwidth_max_m", bandwidth_max_m, "a finite value >= 0");
  if (!(bandwidth_tolerance > 0.0)) bad("bandwidth_tolerance", bandwidth_tolerance, "> 0");
  if (!(bandwidth_recheck_growth > 0.0)) bad("bandwidth_recheck_growth", bandwidth_recheck_growth, "> 0");
  if (max_iterations < 1) bad("max_iterations", max_iterations, ">= 1");
  if (!(convergence_epsilon_m > 0.0)) bad("convergence_epsilon_m", convergence_epsilon_m, "> 0");
  if (!(merge_fraction > 0.0 && merge_fraction <= 2.0)) bad("merge_fraction", merge_fraction, "a value in (0, 2]");
}

double pairwiseDistanceQuantile(const std::vector<Point2>& pts, double q, std::size_t exact_max_nodes,
                                std::size_t sample_pairs, std::uint32_t seed) {
  if (!(q > 0.0 && q < 1.0)) bad("quantile", q, "a value in (0, 1)");
  const std::size_t n = pts.size();
  if (n < 2) return 0.0;
  std::vector<double> d;
  if (n <= exact_max_nodes) {
    d.reserve(n * (n - 1) / 2);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) d.push_back(distance(pts[i], pts[j]));
    }
  } else {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    d.reserve(sample_pairs);
    while (d.size() < sample_pairs) {
      const std::size_t i = pick(rng);
      const std::size_t j = pick(rng);
      if (i != j) d.push_back(distance(pts[i], pts[j]));
    }
  }
  return quantileOf(d, q);
}

MeanShift::MeanShift(MeanShiftParams params)
    : params_(params), index_(params.use_kdtree ? PointIndex::Kind::KdTree : PointIndex::Kind::Linear) {
  params_.validate();
}

const GvdNode* MeanShift::node(int id) const {
  auto it = nodes_.find(id);
  return it == nodes_.end() ? nullptr : &it->second;
}

int MeanShift::labelOf(int gvd_id) const {
  auto it = label_.find(gvd_id);
  return it == label_.end() ? -1 : it->second;
}

std::vector<TopoNode> MeanShift::topoNodes(bool with_members) const {
  std::vector<TopoNode> out;
  out.reserve(centres_.size());
  for (const auto& [id, c] : centres_) {
    TopoNode t{id, c.position, c.cell, {}};
    if (with_members) {
      t.members = c.members;
      std::sort(t.members.begin(), t.members.end());
    }
    out.push_back(std::move(t));
  }
  std::sort(out.begin(), out.end(), [](const TopoNode& a, const TopoNode& b) { return a.id < b.id; });
  return out;
}

bool MeanShift::centre(int id, Point2& position, CellIndex& cell) const {
  const auto it = centres_.find(id);
  if (it == centres_.end()) return false;
  position = it->second.position;
  cell = it->second.cell;
  return true;
}

std::optional<TopoNode> MeanShift::topoNode(int id) const {
  auto it = centres_.find(id);
  if (it == centres_.end()) return std::nullopt;
  TopoNode t{id, it->second.position, it->second.cell, it->second.members};
  std::sort(t.members.begin(), t.members.end());
  return t;
}

void MeanShift::estimateBandwidth() {
  std::vector<int> ids;
  ids.reserve(nodes_.size());
  for (const auto& [id, n] : nodes_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());  // deterministic sampling regardless of hash order
  std::vector<Point2> pts;
  pts.reserve(ids.size());
  for (const int id : ids) pts.push_back(nodes_.at(id).position);
  bandwidth_ = pairwiseDistanceQuantile(pts, params_.quantile, params_.exact_bandwidth_max_nodes,
                                        params_.bandwidth_sample_pairs, params_.seed);
  if (params_.bandwidth_max_m > 0.0) bandwidth_ = std::min(bandwidth_, params_.bandwidth_max_m);
  nodes_at_estimate_ = nodes_.size();
}

struct MeanShift::Memo {
  std::unordered_map<std::size_t, std::size_t> mode_of_cell;  // linear cell index -> index into modes
  std::vector<std::pair<Point2, std::size_t>> modes;
};

std::pair<Point2, std::size_t> MeanShift::shiftFrom(Point2 start, ConnectivityOracle& oracle) const {
  return shift(start, oracle, nullptr);
}

void MeanShift::gatherWindow(Point2 p) const {
  std::vector<Neighbour>& nb = scratch_.nb;
  index_.radiusSearch(p, bandwidth_, nb);
  scratch_.window.clear();
  scratch_.cells.clear();
  for (const Neighbour& n : nb) {
    if (n.id >= 0 && static_cast<std::size_t>(n.id) < dense_.size() && dense_[static_cast<std::size_t>(n.id)].live) {
      const Held& h = dense_[static_cast<std::size_t>(n.id)];
      scratch_.window.push_back(h.position);
      scratch_.cells.push_back(h.cell);
    } else {
      const GvdNode& q = heldNode(n.id);
      scratch_.window.push_back(q.position);
      scratch_.cells.push_back(q.cell);
    }
  }
}

std::pair<Point2, std::size_t> MeanShift::shift(Point2 start, ConnectivityOracle& oracle, Memo* memo) const {
  Point2 p = start;
  CellIndex cp = oracle.cellOf(p);
  std::size_t support = 0;
  const std::vector<Point2>& window = scratch_.window;
  const std::vector<CellIndex>& cells = scratch_.cells;
  std::vector<std::uint8_t>& linked = scratch_.linked;
  const bool constrained = params_.constrained;
  const OccupancyGrid& g = oracle.grid();
  std::vector<std::size_t>& visited = scratch_.visited;
  visited.clear();
  auto finish = [&](Point2 mode, std::size_t sup) {
    if (memo != nullptr) {
      memo->modes.emplace_back(mode, sup);
      for (const std::size_t c : visited) memo->mode_of_cell.emplace(c, memo->modes.size() - 1);
    }
    return std::pair{mode, sup};
  };
  for (int it = 0; it < params_.max_iterations; ++it) {
    // Trajectories that enter a cell an earlier one crossed follow it: with a flat kernel and the
    // connectivity filter evaluated from the cell, the next windows are (all but) identical.
    if (memo != nullptr && g.inBounds(cp)) {
      const std::size_t ci = g.index(cp);
      auto mit = memo->mode_of_cell.find(ci);
      if (mit != memo->mode_of_cell.end()) {
        const auto found = memo->modes[mit->second];
        for (const std::size_t c : visited) memo->mode_of_cell.emplace(c, mit->second);
        return found;
      }
      visited.push_back(ci);
    }
    gatherWindow(p);
    double sx = 0.0;
    double sy = 0.0;
    std::size_t cnt = 0;
    // eq. points_connectable, asked in window order (as one connected() call per node would).
    if (constrained) {
      linked.resize(cells.size());
      oracle.connectedMany(cp, cells.data(), cells.size(), linked.data());
    }
    for (std::size_t k = 0; k < window.size(); ++k) {
      if (constrained && linked[k] == 0) continue;
      sx += window[k].x;
      sy += window[k].y;
      ++cnt;
    }
    if (cnt == 0) break;
    const Point2 np{sx / static_cast<double>(cnt), sy / static_cast<double>(cnt)};  // eq. mean
    const CellIndex nc = oracle.cellOf(np);
    // Early stop: the new centre must be free and reachable from the old one; keep the old.
    if (constrained && (!oracle.passable(nc) || !oracle.connected(cp, nc))) break;
    const double moved = distance(np, p);
    p = np;
    cp = nc;
    support = cnt;
    if (moved < params_.convergence_epsilon_m) break;
  }
  return finish(p, support);
}

void MeanShift::holdDense(const GvdNode& n) {
  // Ids are small in practice: the sampler counts them up, and removed ids are not reused, so
  // the largest id grows faster than the held count (O1 after 3000 s: 1073 nodes, largest id
  // 7859). A far outlier stays in nodes_ only, so the table (32 B per entry) stays within 32
  // entries per held node plus 65536.
  if (n.id < 0 || static_cast<std::size_t>(n.id) > 32 * nodes_.size() + 65536) return;
  const auto i = static_cast<std::size_t>(n.id);
  if (i >= dense_.size()) dense_.resize(i + 1);
  dense_[i] = Held{n.position, n.cell, true};
}

void MeanShift::dropDense(int id) {
  if (id >= 0 && static_cast<std::size_t>(id) < dense_.size()) dense_[static_cast<std::size_t>(id)].live = false;
}

void MeanShift::detach(int gvd_id) {
  auto it = label_.find(gvd_id);
  if (it == label_.end()) return;
  auto cit = centres_.find(it->second);
  if (cit != centres_.end()) {
    auto& m = cit->second.members;
    auto pos = std::find(m.begin(), m.end(), gvd_id);
    if (pos != m.end()) {
      *pos = m.back();
      m.pop_back();
    }
  }
  label_.erase(it);
  if (!changes_.full) changes_.relabelled.push_back(gvd_id);
}

void MeanShift::attach(int gvd_id, int centre_id) {
  if (!changes_.full) changes_.relabelled.push_back(gvd_id);
  label_[gvd_id] = centre_id;
  Centre& c = centres_.at(centre_id);
  c.members.push_back(gvd_id);
  c.reach_m = std::max(c.reach_m, distance(nodes_.at(gvd_id).position, c.position));
}

int MeanShift::newCentre(Point2 p, CellIndex c) {
  const int id = next_centre_id_++;
  centres_.emplace(id, Centre{p, c, {}, 0.0});
  centre_index_.insert(id, p);
  if (!changes_.full) changes_.centres_created.push_back(id);
  ++stats_.centres_created;
  return id;
}

int MeanShift::nearestCentre(const GvdNode& n, ConnectivityOracle& oracle) const {
  // eq. label_rule: the closest centre among those connected to the node: the first connected one
  // in ascending (distance, id) order. The centres come from the centre index in growing radii
  // R: every centre with distance() <= R is among those the index returns for R (plus slack for
  // its squared-distance rounding) and every other one lies farther, so each ring's candidates,
  // sorted, continue the order over all centres. Within a ring the nearest is usually connected,
  // so the next candidate is picked by a linear scan for the smallest remaining (the same order
  // as a sort); after a few failures the rest is sorted.
  std::vector<CentreCandidate>& order = centre_order_;
  std::vector<Neighbour>& nb = scratch_.centres;
  double tried = -1.0;  // candidates at distance() <= tried were tried
  for (double r = std::max(bandwidth_, 0.5);; r *= 2.0) {
    centre_index_.radiusSearch(n.position, r * (1.0 + 1e-9) + 1e-9, nb);
    const bool every = nb.size() >= centres_.size();
    const double upto = every ? std::numeric_limits<double>::infinity() : r;
    order.clear();
    for (const Neighbour& q : nb) {
      const Centre& c = centres_.at(q.id);
      const double d = distance(n.position, c.position);
      if (d > tried && d <= upto) order.push_back({d, q.id, c.cell});
    }
    constexpr int kScans = 4;
    std::size_t done = 0;
    for (; done < order.size() && done < static_cast<std::size_t>(kScans); ++done) {
      std::swap(order[done], *std::min_element(order.begin() + static_cast<std::ptrdiff_t>(done), order.end()));
      if (!params_.constrained || oracle.connected(n.cell, order[done].cell)) return order[done].id;
    }
    std::sort(order.begin() + static_cast<std::ptrdiff_t>(done), order.end());
    for (; done < order.size(); ++done) {
      if (!params_.constrained || oracle.connected(n.cell, order[done].cell)) return order[done].id;
    }
    if (every) return -1;
    tried = r;
  }
}

struct MeanShift::Mode {
  Point2 p;
  CellIndex c;
  std::size_t support;
  int seed;
};

std::vector<MeanShift::Mode> MeanShift::shiftSeeds(const std::vector<int>& seeds, ConnectivityOracle& oracle,
                                                   std::vector<int>& live_seeds) {
  std::vector<Mode> modes;
  modes.reserve(seeds.size());
  Memo memo;
  for (const int s : seeds) {
    const GvdNode& n = nodes_.at(s);
    if (params_.constrained && !oracle.passable(n.cell)) {
      ++stats_.stranded;
      continue;
    }
    live_seeds.push_back(s);
    auto [p, support] = shift(n.position, oracle, &memo);
    modes.push_back({p, oracle.cellOf(p), support, s});
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    return a.support > b.support || (a.support == b.support && a.seed < b.seed);
  });
  return modes;
}

void MeanShift::mergeModes(const std::vector<Mode>& modes, ConnectivityOracle& oracle) {
  // A mode joins an existing (or earlier accepted) centre closer than the merge distance and
  // connected to it; otherwise it becomes a new centre.
  const double merge_d = params_.merge_fraction * bandwidth_;
  for (const Mode& m : modes) {
    // (any such centre: the index's candidates within merge_d, plus slack for its rounding)
    bool merged = false;
    centre_index_.radiusSearch(m.p, merge_d * (1.0 + 1e-9) + 1e-9, scratch_.centres);
    for (const Neighbour& q : scratch_.centres) {
      const Centre& c = centres_.at(q.id);
      if (distance(m.p, c.position) < merge_d && (!params_.constrained || oracle.connected(m.c, c.cell))) {
        merged = true;
        break;
      }
    }
    if (!merged) newCentre(m.p, m.c);
  }
}

void MeanShift::labelSeeds(const std::vector<int>& live_seeds, ConnectivityOracle& oracle) {
  std::vector<int> orphans;
  for (const int s : live_seeds) {
    const int c = nearestCentre(nodes_.at(s), oracle);
    if (c < 0) {
      orphans.push_back(s);
    } else {
      attach(s, c);
    }
  }
  // A node connected to no centre becomes its own centre (later orphans may join it).
  for (const int s : orphans) {
    const GvdNode& n = nodes_.at(s);
    int c = nearestCentre(n, oracle);
    if (c < 0) c = newCentre(n.position, n.cell);
    attach(s, c);
  }
  if (orphans.empty()) return;
  // Orphan centres appeared after the first labels: re-apply the rule to every seed.
  for (const int s : live_seeds) {
    const int c = nearestCentre(nodes_.at(s), oracle);
    if (c != label_.at(s)) {
      detach(s);
      attach(s, c);
    }
  }
}

void MeanShift::preferNewCentres(const std::unordered_set<int>& seed_set, int first_new, ConnectivityOracle& oracle) {
  // Only nodes within the largest node-to-centre distance of a new centre can prefer it.
  double d_max = 0.0;
  for (const auto& [gid, cid] : label_) {
    if (!seed_set.count(gid)) d_max = std::max(d_max, distance(nodes_.at(gid).position, centres_.at(cid).position));
  }
  std::unordered_map<int, std::pair<double, int>> better;  // gvd id -> (distance, centre)
  std::vector<Neighbour> nb;
  for (int cid = first_new; cid < next_centre_id_; ++cid) {
    auto cit = centres_.find(cid);
    if (cit == centres_.end()) continue;
    index_.radiusSearch(cit->second.position, d_max, nb);
    for (const Neighbour& q : nb) {
      if (seed_set.count(q.id)) continue;
      auto lit = label_.find(q.id);
      if (lit == label_.end()) continue;
      const GvdNode& n = nodes_.at(q.id);
      const double d = std::sqrt(q.distance_sq);
      auto bit = better.find(q.id);
      const double current =
          bit != better.end() ? bit->second.first : distance(n.position, centres_.at(lit->second).position);
      if (d < current && (!params_.constrained || oracle.connected(n.cell, cit->second.cell))) {
        better[q.id] = {d, cid};
      }
    }
  }
  // By node id: the members' order in their centres, and so what later cycles read, does not
  // depend on the hash table's order.
  std::vector<std::pair<int, int>> moves;  // (gvd id, centre)
  moves.reserve(better.size());
  for (const auto& [gid, dc] : better) moves.emplace_back(gid, dc.second);
  std::sort(moves.begin(), moves.end());
  for (const auto& [gid, cid] : moves) {
    detach(gid);
    attach(gid, cid);
    ++stats_.labels_changed;
  }
}

void MeanShift::recluster(const std::vector<int>& seeds, ConnectivityOracle& oracle,
                          const std::unordered_map<int, int>& previous_label) {
  std::vector<int> live_seeds;
  const std::vector<Mode> modes = shiftSeeds(seeds, oracle, live_seeds);
  const int first_new = next_centre_id_;
  mergeModes(modes, oracle);
  labelSeeds(live_seeds, oracle);
  // Untouched nodes closer to a centre created this cycle (and connected to it) move to it, so the
  // label rule holds for every node.
  std::unordered_set<int> seed_set(seeds.begin(), seeds.end());
  if (next_centre_id_ > first_new) preferNewCentres(seed_set, first_new, oracle);
  for (const int s : live_seeds) {
    auto pit = previous_label.find(s);
    if (pit == previous_label.end() || pit->second != label_.at(s)) ++stats_.labels_changed;
  }
  // Emptied centres go in id order: the graph drops their vertices in the order of this list.
  std::vector<int> emptied;
  for (const auto& [cid, c] : centres_) {
    if (c.members.empty()) emptied.push_back(cid);
  }
  std::sort(emptied.begin(), emptied.end());
  for (const int cid : emptied) {
    if (!changes_.full) changes_.centres_erased.push_back(cid);
    centre_index_.erase(cid);
    centres_.erase(cid);
    ++stats_.centres_removed;
  }
}

const MeanShiftStats& MeanShift::compute(const std::vector<GvdNode>& nodes, ConnectivityOracle& oracle) {
  nodes_.clear();
  dense_.clear();
  index_.clear();
  centres_.clear();
  centre_index_.clear();
  label_.clear();
  bandwidth_ = 0.0;
  nodes_at_estimate_ = 0;
  MapDelta reset;
  reset.full_reset = true;
  return update(nodes, {}, reset, oracle);
}

std::vector<Point2> MeanShift::followNodes(const std::vector<GvdNode>& added, const std::vector<int>& removed,
                                           std::unordered_set<int>& touched) {
  std::vector<Point2> removed_pos;
  for (const int id : removed) {
    auto it = nodes_.find(id);
    if (it == nodes_.end()) continue;
    removed_pos.push_back(it->second.position);
    detach(id);
    index_.erase(id);
    nodes_.erase(it);
    dropDense(id);
  }
  for (const GvdNode& n : added) {
    nodes_.emplace(n.id, n);
    holdDense(n);
    index_.insert(n.id, n.position);
    touched.insert(n.id);
  }
  return removed_pos;
}

bool MeanShift::followBandwidth(bool full_reset) {
  // Fixed between cycles; re-estimated when the node count drifted, adopted (with a full
  // re-cluster) only when it moved by more than the tolerance.
  if (full_reset || bandwidth_ <= 0.0) {
    estimateBandwidth();
    return true;
  }
  const double n = static_cast<double>(nodes_.size());
  const double n0 = static_cast<double>(nodes_at_estimate_);
  if (std::abs(n - n0) > params_.bandwidth_recheck_growth * n0) {
    const double old = bandwidth_;
    estimateBandwidth();
    if (std::abs(bandwidth_ - old) <= params_.bandwidth_tolerance * old) {
      bandwidth_ = old;
    } else {
      return true;
    }
  }
  return false;
}

void MeanShift::touchMaskChange(const MapDelta& mask_delta, ConnectivityOracle& oracle,
                                std::unordered_set<int>& touched) const {
  const OccupancyGrid& g = oracle.grid();
  const internal::ChangedCells changed(g, mask_delta.changed);
  const CellRect box = mask_delta.bbox;
  auto crosses = [&](CellIndex a, CellIndex b) {
    const CellRect sb{std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x) + 1, std::max(a.y, b.y) + 1};
    if (sb.intersected(box).empty()) return false;
    return !forEachSupercoverCell(a, b, [&](int x, int y) { return !(g.inBounds(x, y) && changed.contains(x, y)); });
  };
  // A member's segment to its centre lies within reach_m (plus the cells' rounding) of the
  // centre: a centre that far from the changed box has no member to look at.
  const double res = g.resolution();
  auto nearBox = [&](CellIndex c, double reach_m) {
    const double dx = std::max({0.0, static_cast<double>(box.x0 - c.x), static_cast<double>(c.x - (box.x1 - 1))});
    const double dy = std::max({0.0, static_cast<double>(box.y0 - c.y), static_cast<double>(c.y - (box.y1 - 1))});
    const double reach = reach_m / res + 3.0;
    return dx * dx + dy * dy <= reach * reach;
  };
  std::vector<int> dissolve;
  for (auto& [cid, c] : centres_) {
    if (changed.contains(c.cell.x, c.cell.y) && !oracle.passable(c.cell)) {
      dissolve.push_back(cid);
      continue;
    }
    if (!nearBox(c.cell, c.reach_m)) continue;
    for (const int m : c.members) {
      if (crosses(heldCell(m), c.cell)) touched.insert(m);
    }
  }
  for (const int cid : dissolve) {
    for (const int m : centres_.at(cid).members) touched.insert(m);
  }
  // Stranded nodes whose cell changed may have become passable (the nodes within the box's
  // circumcircle, plus a cell).
  const Point2 lo = g.cellToWorld(CellIndex{box.x0, box.y0});
  const Point2 hi = g.cellToWorld(CellIndex{box.x1 - 1, box.y1 - 1});
  std::vector<Neighbour> nb;
  index_.radiusSearch(Point2{(lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0}, distance(lo, hi) / 2.0 + 2.0 * res, nb);
  for (const Neighbour& q : nb) {
    const CellIndex c = heldCell(q.id);
    if (g.inBounds(c) && changed.contains(c.x, c.y) && !label_.count(q.id)) touched.insert(q.id);
  }
}

const MeanShiftStats& MeanShift::update(const std::vector<GvdNode>& added, const std::vector<int>& removed,
                                        const MapDelta& mask_delta, ConnectivityOracle& oracle) {
  stats_ = {};
  ++changes_.update;
  changes_.full = false;
  changes_.centres_created.clear();
  changes_.centres_erased.clear();
  changes_.relabelled.clear();
  for (const GvdNode& n : added) {
    if (nodes_.count(n.id)) {
      throw InvalidParamsError("MeanShift::update(): added GVD node id " + std::to_string(n.id) + " is already held");
    }
  }
  std::unordered_set<int> touched;
  std::unordered_map<int, int> previous;
  const std::vector<Point2> removed_pos = followNodes(added, removed, touched);
  const bool full = followBandwidth(mask_delta.full_reset);
  if (full) {
    changes_.full = true;
    changes_.relabelled.clear();  // (the removals above)
    centres_.clear();
    centre_index_.clear();
    label_.clear();
    touched.clear();
    for (const auto& [id, n] : nodes_) touched.insert(id);
  } else {
    std::vector<Neighbour> nb;
    auto touchAround = [&](Point2 p) {
      index_.radiusSearch(p, bandwidth_, nb);
      for (const Neighbour& q : nb) touched.insert(q.id);
    };
    for (const GvdNode& n : added) touchAround(n.position);
    for (const Point2& p : removed_pos) touchAround(p);
    if (!mask_delta.changed.empty()) touchMaskChange(mask_delta, oracle, touched);
    // Nodes never labelled (stranded) stay candidates when nothing touches them: cheap to skip.
  }
  std::vector<int> seeds(touched.begin(), touched.end());
  std::sort(seeds.begin(), seeds.end());
  for (const int s : seeds) {
    auto it = label_.find(s);
    if (it != label_.end()) previous.emplace(s, it->second);
    detach(s);
  }
  stats_.full_recluster = full;
  stats_.seeds_run = seeds.size();
  recluster(seeds, oracle, previous);
  stats_.bandwidth_m = bandwidth_;
  stats_.nodes = nodes_.size();
  stats_.centres = centres_.size();
  if (!full) {
    // Every label belongs to a held node (labels go with their node), so the unlabelled count is
    // the difference.
    stats_.stranded = nodes_.size() - label_.size();
  }
  return stats_;
}

}  // namespace gvdtg::topology
