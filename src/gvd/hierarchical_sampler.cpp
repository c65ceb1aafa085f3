// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/gvd/hierarchical_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gvd/internal/obstacle_index.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::gvd {
namespace {

constexpr int kNodeBucket = 16;
constexpr double kEps = 1e-9;

[[noreturn]] void bad(const char* field, double value, const char* expected) {
  throw InvalidParamsError(std::string("gvd.") + field + " = " + std::to_string(value) + "; expected " + expected);
}

CellIndex roundCell(double x, double y) {
  return {internal::roundHalfAway(x), internal::roundHalfAway(y)};
}

}  // namespace

void SamplerParams::validate() const {
  if (!(dense_window_m >= 0.0) || !std::isfinite(dense_window_m)) bad("dense_window_m", dense_window_m, ">= 0");
  if (step_high_cells < 1) bad("step_high_cells", step_high_cells, ">= 1");
  if (step_low_cells < 1) bad("step_low_cells", step_low_cells, ">= 1");
  if (!(r_min_m >= 0.0) || !std::isfinite(r_min_m)) bad("r_min_m", r_min_m, ">= 0");
  if (!(r_max_m > r_min_m) || !std::isfinite(r_max_m)) bad("r_max_m", r_max_m, "finite and > r_min_m");
  if (!(delta_cells > 0.0) || !std::isfinite(delta_cells)) bad("delta_cells", delta_cells, "> 0");
  if (!(distinct_factor > 0.0) || !std::isfinite(distinct_factor)) bad("distinct_factor", distinct_factor, "> 0");
  if (threads < 1 || threads > 64) bad("threads", threads, "in [1, 64]");
}

HierarchicalSampler::HierarchicalSampler(SamplerParams params)
    : params_(params), obstacles_(std::make_unique<internal::ObstacleIndex>()), rng_(params.seed) {
  params_.validate();
  pool_ = std::make_unique<WorkerPool>(params_.threads);
}
HierarchicalSampler::~HierarchicalSampler() = default;
HierarchicalSampler::HierarchicalSampler(HierarchicalSampler&&) noexcept = default;
HierarchicalSampler& HierarchicalSampler::operator=(HierarchicalSampler&&) noexcept = default;

std::vector<GvdNode> HierarchicalSampler::nodes() const {
  std::vector<GvdNode> out;
  out.reserve(nodes_.size());
  for (const auto& [id, n] : nodes_) out.push_back(n);
  return out;
}

const GvdNode* HierarchicalSampler::node(int id) const {
  auto it = nodes_.find(id);
  return it == nodes_.end() ? nullptr : &it->second;
}

int HierarchicalSampler::coverageCount(CellIndex c) const {
  if (cover_.empty() || !map_.inBounds(c)) return 0;
  return cover_[map_.index(c)];
}

const std::vector<CellIndex>& HierarchicalSampler::disk(int radius_cells) {
  if (static_cast<std::size_t>(radius_cells) >= disks_.size())
    disks_.resize(static_cast<std::size_t>(radius_cells) + 1);
  auto& d = disks_[static_cast<std::size_t>(radius_cells)];
  if (d.empty()) d = diskOffsets(radius_cells);
  return d;
}

int HierarchicalSampler::nodeAt(std::size_t i) const {
  const auto it = node_at_.find(i);
  return it == node_at_.end() ? -1 : it->second;
}

int HierarchicalSampler::nodeBucketOf(CellIndex c) const {
  return (c.y / kNodeBucket) * nbx_ + c.x / kNodeBucket;
}

int HierarchicalSampler::denseHalf() const {
  return static_cast<int>(std::floor(params_.dense_window_m / (2.0 * res_) + kEps));
}

HierarchicalSampler::EvalSlot& HierarchicalSampler::evalSlot(CellIndex c) {
  const auto side = static_cast<std::size_t>(eval_side_);
  return evals_[(static_cast<std::size_t>(c.y) % side) * side + static_cast<std::size_t>(c.x) % side];
}

void HierarchicalSampler::setDenseWindow(Pose2 robot) {
  const CellIndex rc = map_.worldToCell(robot.position());
  const int half = denseHalf();
  dense_ = CellRect{rc.x - half, rc.y - half, rc.x + half + 1, rc.y + half + 1}.intersected(map_.bounds());
}

void HierarchicalSampler::rebuild(const OccupancyGrid& map, Pose2 robot, int cycle) {
  stats_ = {};
  for (const auto& [id, n] : nodes_) stats_.removed.push_back(id);
  nodes_.clear();
  map_ = map;
  res_ = map.resolution();
  r_min_c_ = params_.r_min_m / res_;
  r_max_c_ = params_.r_max_m / res_;
  obstacles_->reset(map_);
  cover_.assign(params_.coverage ? map_.size() : 0, 0);
  node_at_.clear();
  eval_side_ = 2 * denseHalf() + 1;
  evals_.assign(static_cast<std::size_t>(eval_side_) * static_cast<std::size_t>(eval_side_), EvalSlot{});
  nbx_ = (map_.width() + kNodeBucket - 1) / kNodeBucket;
  nby_ = (map_.height() + kNodeBucket - 1) / kNodeBucket;
  node_buckets_.assign(static_cast<std::size_t>(nbx_) * static_cast<std::size_t>(nby_), {});
  rng_.seed(params_.seed);  // a rebuild depends only on (params, map, robot)
  setDenseWindow(robot);
  if (!map_.empty()) sampleRects({map_.bounds()}, cycle);
}

void HierarchicalSampler::update(const OccupancyGrid& map, const MapDelta& delta, Pose2 robot, int cycle) {
  if (delta.full_reset) {
    rebuild(map, robot, cycle);
    return;
  }
  update(map, delta.bbox, robot, cycle);
}

void HierarchicalSampler::update(const OccupancyGrid& map, CellRect changed, Pose2 robot, int cycle) {
  if (map_.empty() || !map_.sameGeometry(map)) {
    rebuild(map, robot, cycle);
    return;
  }
  stats_ = {};
  setDenseWindow(robot);
  const CellRect rect = changed.intersected(map.bounds());
  std::vector<CellIndex> changed_cells, new_occ, lost_occ, occ_changed;
  std::vector<int> doomed;
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      const std::size_t i = map.index(x, y);
      const CellState was = map_[i];
      const CellState now = map[i];
      if (was == now) continue;
      map_[i] = now;
      changed_cells.push_back({x, y});
      if (now == CellState::Occupied) new_occ.push_back({x, y});
      if (was == CellState::Occupied) lost_occ.push_back({x, y});
      if ((was == CellState::Occupied) != (now == CellState::Occupied)) occ_changed.push_back({x, y});
      if (was == CellState::Free) {
        if (const int id = nodeAt(i); id >= 0) doomed.push_back(id);
      }
    }
  }
  obstacles_->update(map_, changed_cells);
  invalidateEvals(rect, changed_cells, occ_changed);

  // (a) Nodes whose centre left free space, whose disk now holds an obstacle, or that may have
  // lost one of their defining obstacles.
  if (!new_occ.empty() || !lost_occ.empty()) {
    const int margin = static_cast<int>(std::ceil(r_max_c_ + params_.delta_cells)) + 2;
    const CellRect region = rect.expanded(margin).intersected(map_.bounds());
    const double lost_reach = params_.delta_cells + 1.0;
    for (int by = region.y0 / kNodeBucket; by <= (region.y1 - 1) / kNodeBucket; ++by) {
      for (int bx = region.x0 / kNodeBucket; bx <= (region.x1 - 1) / kNodeBucket; ++bx) {
        for (int id : node_buckets_[static_cast<std::size_t>(by * nbx_ + bx)]) {
          const GvdNode& n = nodes_.at(id);
          const double r = n.radius_m / res_;
          bool invalid = false;
          for (const CellIndex& o : new_occ) {
            const double dx = o.x - n.cell.x, dy = o.y - n.cell.y;
            if (dx * dx + dy * dy < r * r - kEps) {
              invalid = true;
              break;
            }
          }
          for (std::size_t k = 0; k < lost_occ.size() && !invalid; ++k) {
            const double dx = lost_occ[k].x - n.cell.x, dy = lost_occ[k].y - n.cell.y;
            invalid = dx * dx + dy * dy <= (r + lost_reach) * (r + lost_reach);
          }
          if (invalid) doomed.push_back(id);
        }
      }
    }
  }
  std::sort(doomed.begin(), doomed.end());
  doomed.erase(std::unique(doomed.begin(), doomed.end()), doomed.end());
  std::vector<CellRect> rects{rect};
  for (int id : doomed) removeNode(id, rects);
  std::sort(stats_.removed.begin(), stats_.removed.end());

  // (b)-(c) Sample the newly known and the newly uncovered space (and M_high).
  if (params_.resample_dense_window) rects.push_back(dense_);
  sampleRects(rects, cycle);
}

void HierarchicalSampler::sampleRects(const std::vector<CellRect>& rects, int cycle) {
  // Cells already visited in this pass (the rects may overlap), over the rects' bounding box: a
  // pass costs O(that box), with no per-map-cell state kept between passes.
  CellRect box;
  for (const CellRect& raw : rects) box = box.united(raw.intersected(map_.bounds()));
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(box.width()) * static_cast<std::size_t>(box.height()), 0);
  std::vector<CellIndex> cands;
  for (const CellRect& raw : rects) {
    const CellRect r = raw.intersected(map_.bounds());
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        const std::size_t i = map_.index(x, y);
        std::uint8_t& was_seen = seen[static_cast<std::size_t>(y - box.y0) * static_cast<std::size_t>(box.width()) +
                                      static_cast<std::size_t>(x - box.x0)];
        if (was_seen) continue;
        was_seen = 1;
        const int step =
            (params_.hierarchy && !dense_.contains(x, y)) ? params_.step_low_cells : params_.step_high_cells;
        if (step != 1 && (x % step != 0 || y % step != 0)) continue;
        if (map_[i] != CellState::Free) continue;
        if (params_.coverage ? cover_[i] != 0 : nodeAt(i) >= 0) continue;
        cands.push_back({x, y});
      }
    }
  }
  std::shuffle(cands.begin(), cands.end(), rng_);
  evaluateAndAdd(cands, cycle);
}

void HierarchicalSampler::evaluateAndAdd(const std::vector<CellIndex>& cands, int cycle) {
  // Nothing a candidate's evaluation reads changes during the loop (proposals are added after
  // it), the pass memo answers as evaluating would, and each candidate writes only its own
  // outcome and cache slot: so the loop may run on several threads, each with its own memo and
  // counters, and the proposals are taken in candidate order afterwards, whoever evaluated them.
  struct Worker {
    PassMemo memo;
    std::size_t cached = 0, covered = 0;
  };
  const int threads = cands.size() >= kParallelCandidates ? pool_->size() : 1;
  std::vector<Worker> workers(static_cast<std::size_t>(threads));
  std::vector<Proposal> outcome(cands.size());
  std::vector<std::uint8_t> proposed(cands.size(), 0);
  auto run = [&](std::size_t k, int worker) {
    Worker& w = workers[static_cast<std::size_t>(worker)];
    Proposal& p = outcome[k];
    bool ok = false;
    // Dense-window candidates are re-tried every update; their evaluation is reused while no
    // cell it read has changed (invalidateEvals), which gives the same answer as evaluating.
    const bool in_dense = dense_.contains(cands[k].x, cands[k].y);
    // An invalidated entry is kept (not erased) and overwritten below: no node freed and made.
    EvalSlot* slot = in_dense ? &evalSlot(cands[k]) : nullptr;
    const CachedEval* cached = slot && slot->holds(cands[k]) ? &slot->eval : nullptr;
    bool hit = cached && cached->valid;
    if (hit && cached->covered && !discardable(cached->cell)) {
      hit = false;  // stopped early, and its point is free again: finish the evaluation
    }
    if (hit) {
      ok = cached->ok;
      p.cell = cached->cell;
      p.r_cells = cached->r_cells;
      ++w.cached;
      if (cached->covered) ++w.covered;
    } else {
      Reads reads;
      const Eval e = evaluate(cands[k], p, reads, true, nullptr, &w.memo);
      ok = e == Eval::Proposed;
      if (e == Eval::Covered) ++w.covered;
      if (slot) *slot = EvalSlot{cands[k], CachedEval{ok, e == Eval::Covered, true, p.cell, p.r_cells, reads}};
    }
    p.order = k;
    proposed[k] = ok ? 1 : 0;
  };
  if (threads > 1) {
    pool_->forEach(cands.size(), kParallelChunk, run);
  } else {
    for (std::size_t k = 0; k < cands.size(); ++k) run(k, 0);
  }
  std::vector<Proposal> props;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    if (proposed[k]) props.push_back(outcome[k]);
  }
  stats_.candidates += cands.size();
  stats_.proposals += props.size();
  for (const Worker& w : workers) {
    stats_.cached += w.cached;
    stats_.covered += w.covered;
    w.memo.retracted.forEach([&](const RetractedAnswer& a) { stats_.shared += a.uses - 1; });
  }
  // Largest radius first (paper: "according to radius priority"); ties keep the shuffled order.
  std::stable_sort(props.begin(), props.end(),
                   [](const Proposal& a, const Proposal& b) { return a.r_cells > b.r_cells; });
  for (const Proposal& p : props) {
    const std::size_t i = map_.index(p.cell);
    if (nodeAt(i) >= 0) continue;
    if (params_.coverage && cover_[i] != 0) continue;
    addNode(p, cycle);
  }
}

bool HierarchicalSampler::discardable(CellIndex c) const {
  const std::size_t i = map_.index(c);
  return nodeAt(i) >= 0 || (params_.coverage && cover_[i] != 0);
}

HierarchicalSampler::Eval HierarchicalSampler::evaluate(CellIndex c, Proposal& out, Reads& reads, bool defer,
                                                        CellIndex* retracted, PassMemo* memo) const {
  // `reads` collects every cell the answer depends on (CachedEval): the candidate cell, the map
  // cells tested, and the boxes of the obstacle queries.
  using internal::ObstacleIndex;
  auto readCell = [&](CellIndex at) { reads.cells = reads.cells.united(CellRect{at.x, at.y, at.x + 1, at.y + 1}); };
  auto readObs = [&](double px, double py, double bound) {
    reads.obstacles = reads.obstacles.united(ObstacleIndex::queryBox(px, py, bound));
  };
  readCell(c);
  const int r_cap = static_cast<int>(std::ceil(r_max_c_));
  // The paper grows a square window (Chebyshev reach) and then asks the exact distance within
  // reach·√2: the nearest obstacle n0 within any bound that holds it is the same cell (ties: the
  // first in bucket order), and with none within r_max the candidate is open space either way
  // (no window up to r_cap, or n0 at >= r_max). So one query bounded just past r_max answers
  // it; nearestRings() visits the buckets nearest first, so the large bound costs little.
  // What the answer reads: obstacles no farther than n0 (a new one there could replace it) and
  // n0's bucket (erasures reorder it), i.e. the query box of n0's distance.
  const double b0 = r_max_c_ + 1.0;
  const auto n0 = obstacles_->nearestRings(c.x, c.y, b0);
  readObs(c.x, c.y, n0.found ? n0.distance : b0);
  if (!n0.found || n0.distance >= r_max_c_) return openSpace(c, out);
  if (n0.distance <= kEps) return Eval::Rejected;
  // Retraction: walk away from the nearest obstacle while the clearance keeps growing, i.e. up
  // to the bisector between it and the first obstacle on the other side.
  const double ux = (c.x - n0.cell.x) / n0.distance;
  const double uy = (c.y - n0.cell.y) / n0.distance;
  double bx = c.x, by = c.y, bd = n0.distance, dq = n0.distance;
  for (int k = 1; k <= 2 * r_cap + 2; ++k) {
    const double qx = c.x + k * ux, qy = c.y + k * uy;
    const CellIndex qc = roundCell(qx, qy);
    readCell(qc);
    if (!map_.isFree(qc.x, qc.y)) break;
    reads.obstacles =
        reads.obstacles.united(ObstacleIndex::queryBoxAt(qc.x, qc.y, dq + 1.0 + 1e-6));  // qc: (qx, qy) rounded
    const double nq = memo != nullptr && qx == qc.x && qy == qc.y
                          ? stepClearance(qc, dq + 1.0 + 1e-6, *memo)
                          : obstacles_->nearest(qx, qy, dq + 1.0 + 1e-6).distance;
    if (!std::isfinite(nq)) break;  // none within the bound
    if (nq < dq + 0.5) {
      if (nq > bd) {
        bx = qx;
        by = qy;
        bd = nq;
      }
      break;
    }
    dq = bd = nq;
    bx = qx;
    by = qy;
    if (dq >= r_max_c_) break;
  }
  const CellIndex g = roundCell(bx, by);
  readCell(g);
  if (!map_.isFree(g.x, g.y)) return Eval::Rejected;
  if (retracted != nullptr) *retracted = g;
  if (defer && discardable(g)) {
    out.cell = g;
    return Eval::Covered;
  }
  readObs(g.x, g.y, bd + 1.0 + 1e-6);
  if (memo == nullptr) return evaluateRetracted(g, bd, out, reads);
  // Many candidates of a pass retract to the same point; its answer is computed once.
  auto [slot, fresh] = memo->retracted.tryEmplace(map_.index(g));
  RetractedAnswer& a = *slot;
  if (fresh) {
    Proposal p{g, 0.0, 0};
    a.e = evaluateRetracted(g, bd, p, a.reads);
    a.r_cells = p.r_cells;
  }
  ++a.uses;
  reads.obstacles = reads.obstacles.united(a.reads.obstacles);
  reads.cells = reads.cells.united(a.reads.cells);
  if (a.e == Eval::Proposed) {
    out.cell = g;
    out.r_cells = a.r_cells;
  }
  return a.e;
}

double HierarchicalSampler::stepClearance(CellIndex c, double bound, PassMemo& memo) const {
  auto [slot, fresh] = memo.steps.tryEmplace(map_.index(c));
  PassMemo::Step& s = *slot;
  if (!fresh && (s.found || bound <= s.bound)) {
    // The same doubles as nearest(): d2 = dx² + dy², found when d2 <= bound², distance sqrt(d2).
    if (!s.found) return std::numeric_limits<double>::infinity();
    const double dx = s.cell.x - c.x, dy = s.cell.y - c.y;
    const double d2 = dx * dx + dy * dy;
    return d2 <= bound * bound ? std::sqrt(d2) : std::numeric_limits<double>::infinity();
  }
  const auto n = obstacles_->nearest(c.x, c.y, bound);
  s = {n.cell, bound, n.found};
  return n.found ? n.distance : std::numeric_limits<double>::infinity();
}

HierarchicalSampler::Eval HierarchicalSampler::openSpace(CellIndex at, Proposal& out) const {
  out.cell = at;
  out.r_cells = r_max_c_;
  return params_.open_space_nodes ? Eval::Proposed : Eval::Rejected;
}

HierarchicalSampler::Eval HierarchicalSampler::evaluateRetracted(CellIndex g, double bd, Proposal& out,
                                                                 Reads& reads) const {
  // The true clearance of g is within bd + 1/√2 (g is b rounded), so the query below finds it
  // whatever bd is: the answer, and what it reads, depend on g alone.
  const auto ng = obstacles_->nearest(g.x, g.y, bd + 1.0 + 1e-6);
  if (!ng.found || ng.distance >= r_max_c_) return openSpace(g, out);
  if (ng.distance <= r_min_c_ + kEps) return Eval::Rejected;
  if (!isGvdPoint(g, ng.distance, reads)) return Eval::Rejected;
  out.cell = g;
  out.r_cells = ng.distance;
  return Eval::Proposed;
}

bool HierarchicalSampler::isGvdPoint(CellIndex g, double d_min, Reads& reads) const {
  // O = obstacles with distance < d_min + δ (paper eq. O_near).
  reads.obstacles = reads.obstacles.united(internal::ObstacleIndex::queryBox(g.x, g.y, d_min + params_.delta_cells));
  std::vector<CellIndex> o;
  obstacles_->within(g.x, g.y, d_min + params_.delta_cells, o);
  if (o.size() < 2) return false;
  auto d2 = [](CellIndex a, CellIndex b) {
    const double dx = a.x - b.x, dy = a.y - b.y;
    return dx * dx + dy * dy;
  };
  auto dist2g = [&](CellIndex a) { return d2(a, g); };
  const auto a_it =
      std::min_element(o.begin(), o.end(), [&](CellIndex p, CellIndex q) { return dist2g(p) < dist2g(q); });
  const CellIndex a = *a_it;
  const CellIndex b =
      *std::max_element(o.begin(), o.end(), [&](CellIndex p, CellIndex q) { return d2(p, a) < d2(q, a); });
  const double thr = params_.distinct_factor * d_min;
  struct Pair {
    CellIndex p, q;
    double s2;
  };
  std::vector<Pair> pairs;
  for (const CellIndex& p : o) {
    if (d2(p, a) > thr * thr) pairs.push_back({a, p, d2(p, a)});
    if (!(p == a) && d2(p, b) > thr * thr) pairs.push_back({b, p, d2(p, b)});
  }
  if (pairs.empty()) return false;
  std::sort(pairs.begin(), pairs.end(), [](const Pair& l, const Pair& r) { return l.s2 > r.s2; });
  // Distinct sides: the chord between the two obstacles crosses free space, i.e. its midpoint
  // is clear of obstacles by more than δ (two cells of one wall have their midpoint on the wall).
  for (std::size_t k = 0; k < pairs.size() && k < 4; ++k) {
    const double mx = 0.5 * (pairs[k].p.x + pairs[k].q.x), my = 0.5 * (pairs[k].p.y + pairs[k].q.y);
    const CellIndex mc = roundCell(mx, my);
    reads.cells = reads.cells.united(CellRect{mc.x, mc.y, mc.x + 1, mc.y + 1});
    if (map_.isOccupied(mc.x, mc.y)) continue;
    reads.obstacles = reads.obstacles.united(internal::ObstacleIndex::queryBox(mx, my, params_.delta_cells));
    if (!obstacles_->anyWithin(mx, my, params_.delta_cells)) return true;
  }
  return false;
}

std::size_t HierarchicalSampler::cachedEvaluations() const {
  std::size_t n = 0;
  for (const EvalSlot& s : evals_) n += s.at.x >= 0 && s.eval.valid ? 1 : 0;
  return n;
}

std::size_t HierarchicalSampler::staleCachedEvaluations() const {
  std::size_t stale = 0;
  for (const EvalSlot& s : evals_) {
    const CachedEval& e = s.eval;
    if (s.at.x < 0 || !e.valid) continue;  // invalidated: never used again until overwritten
    // The full evaluation, never stopped early: a Covered entry must have stopped at the point
    // it retracts to now; any other entry must give the same answer.
    Proposal p;
    Reads reads;
    CellIndex g{-1, -1};
    const bool ok = evaluate(s.at, p, reads, false, &g) == Eval::Proposed;
    if (e.covered) {
      if (!(g == e.cell)) ++stale;
    } else if (ok != e.ok || (ok && (!(p.cell == e.cell) || p.r_cells != e.r_cells))) {
      ++stale;
    }
  }
  return stale;
}

void HierarchicalSampler::invalidateEvals(CellRect rect, const std::vector<CellIndex>& any,
                                          const std::vector<CellIndex>& occ) {
  // Summed-area tables over `rect` of the changed cells, so "did a cell of this box change" is
  // O(1) per cached entry. A cell's boundary-obstacle status depends on its 8-neighbours, so an
  // Occupied-ness change is looked up in the obstacle-query box grown by one cell.
  const int w = rect.width(), h = rect.height();
  const bool changes = !any.empty();
  if (changes) {
    auto build = [&](std::vector<std::uint32_t>& sat, const std::vector<CellIndex>& cells) {
      sat.assign(static_cast<std::size_t>(w + 1) * static_cast<std::size_t>(h + 1), 0);
      for (const CellIndex& c : cells)
        ++sat[static_cast<std::size_t>(c.y - rect.y0 + 1) * (w + 1) + (c.x - rect.x0 + 1)];
      for (int y = 1; y <= h; ++y) {
        std::uint32_t row = 0;
        for (int x = 1; x <= w; ++x) {
          const std::size_t k = static_cast<std::size_t>(y) * (w + 1) + x;
          row += sat[k];
          sat[k] = row + sat[k - (w + 1)];
        }
      }
    };
    build(sat_any_, any);
    build(sat_occ_, occ);
  }
  auto anyIn = [&](const std::vector<std::uint32_t>& sat, CellRect box) {
    box = box.intersected(rect);
    if (box.empty()) return false;
    const std::size_t x0 = box.x0 - rect.x0, y0 = box.y0 - rect.y0, x1 = box.x1 - rect.x0, y1 = box.y1 - rect.y0;
    const std::size_t s = w + 1;
    return sat[y1 * s + x1] + sat[y0 * s + x0] != sat[y0 * s + x1] + sat[y1 * s + x0];
  };
  // An entry whose candidate left M_high is dropped (it would miss the invalidations while
  // outside); a stale one is only marked, and overwritten when the candidate is evaluated again.
  for (EvalSlot& s : evals_) {
    if (s.at.x < 0) continue;
    if (!dense_.contains(s.at.x, s.at.y)) {
      s.at = {-1, -1};
      continue;
    }
    CachedEval& e = s.eval;
    if (e.valid && changes && (anyIn(sat_any_, e.reads.cells) || anyIn(sat_occ_, e.reads.obstacles.expanded(1)))) {
      e.valid = false;
    }
  }
}

void HierarchicalSampler::addNode(const Proposal& p, int cycle) {
  GvdNode n;
  n.id = next_id_++;
  n.cell = p.cell;
  n.position = map_.cellToWorld(p.cell);
  n.radius_m = p.r_cells * res_;
  n.born_cycle = cycle;
  nodes_.emplace(n.id, n);
  node_at_[map_.index(p.cell)] = n.id;  // a cell holds at most one node (checked by the callers)
  node_buckets_[static_cast<std::size_t>(nodeBucketOf(p.cell))].push_back(n.id);
  stats_.added.push_back(n.id);
  if (!params_.coverage) return;
  for (const CellIndex& off : disk(static_cast<int>(std::ceil(p.r_cells - kEps)) + 1)) {
    const int x = p.cell.x + off.x, y = p.cell.y + off.y;
    if (!map_.inBounds(x, y)) continue;
    auto& c = cover_[map_.index(x, y)];
    if (c < std::numeric_limits<std::uint16_t>::max()) ++c;
  }
}

void HierarchicalSampler::removeNode(int id, std::vector<CellRect>& released) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return;
  const GvdNode n = it->second;
  nodes_.erase(it);
  node_at_.erase(map_.index(n.cell));
  auto& b = node_buckets_[static_cast<std::size_t>(nodeBucketOf(n.cell))];
  b.erase(std::remove(b.begin(), b.end(), id), b.end());
  stats_.removed.push_back(id);
  if (!params_.coverage) {
    released.push_back(CellRect{n.cell.x, n.cell.y, n.cell.x + 1, n.cell.y + 1});
    return;
  }
  const int rad = static_cast<int>(std::ceil(n.radius_m / res_ - kEps)) + 1;
  for (const CellIndex& off : disk(rad)) {
    const int x = n.cell.x + off.x, y = n.cell.y + off.y;
    if (!map_.inBounds(x, y)) continue;
    auto& c = cover_[map_.index(x, y)];
    if (c > 0) --c;
  }
  released.push_back(CellRect{n.cell.x - rad, n.cell.y - rad, n.cell.x + rad + 1, n.cell.y + rad + 1});
}

}  // namespace gvdtg::gvd
