// SPDX-License-Identifier: BSD-3-Clause
// Hierarchical coverage-aware GVD sampling (paper Algorithm 2), maintained incrementally.
#pragma once

#include <bit>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <unordered_map>
#include <vector>

#include "gvdtg/common/worker_pool.hpp"
#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/gvd/gvd_node.hpp"

namespace gvdtg::gvd {

namespace internal {
class ObstacleIndex;
}

struct SamplerParams {
  double dense_window_m = 5.0;  // >= 0
  int step_high_cells = 1;      // Δs_h, >= 1
  int step_low_cells = 8;       // Δs_l, >= 1
  double r_min_m = 0.15;        // nodes need clearance r_g > r_min; the search starts at r_min, >= 0
  double r_max_m = 3.5;
  double delta_cells = 1.5;      // δ: obstacles with distance < d_min + δ form the set O, > 0
  double distinct_factor = 1.0;  // d_o > r, > 0
  bool hierarchy = true;
  bool coverage = true;  // off: no coverage map, every candidate is evaluated
  bool open_space_nodes = true;
  bool resample_dense_window = true;
  std::uint32_t seed = 0;  ///< seed of the shuffled visiting order
  /// In [1, 64]. Only SamplerStats::shared depends on it (a memo per thread): the proposals are
  /// taken in candidate order.
  int threads = 1;
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("dense_window_m", dense_window_m, "side of M_high around the robot [m]");
    v.field("step_high_cells", step_high_cells, "fine step inside M_high [cells]");
    v.field("step_low_cells", step_low_cells, "coarse step outside M_high [cells]");
    v.field("r_min_m", r_min_m, "minimum GVD radius [m]");
    v.field("r_max_m", r_max_m, "radius cap (lidar range) [m]");
    v.field("delta_cells", delta_cells, "equidistance tolerance [cells]");
    v.field("distinct_factor", distinct_factor, "obstacles distinct when apart > factor * d_min");
    v.field("hierarchy", hierarchy, "dense window on (off: fine step everywhere)");
    v.field("coverage", coverage, "coverage map M_c on");
    v.field("open_space_nodes", open_space_nodes, "nodes of radius r_max in open space");
    v.field("resample_dense_window", resample_dense_window, "revisit uncovered cells of M_high every cycle");
    v.field("threads", threads, "threads evaluating a pass's candidates (the nodes do not depend on it)");
  }
};

/// What the last update did.
struct SamplerStats {
  std::size_t candidates = 0;  ///< lattice cells evaluated
  std::size_t proposals = 0;   ///< candidates that yielded a node proposal
  std::size_t cached = 0;      ///< candidates whose evaluation was reused (nothing it read changed)
  std::size_t covered = 0;     ///< candidates whose retraction ended on a covered cell (not finished: discarded anyway)
  std::size_t shared =
      0;  ///< evaluated candidates whose retracted point an earlier one of the pass (on the same thread) had answered
  std::vector<int> added;    ///< ids born in the last update, ascending
  std::vector<int> removed;  ///< ids removed in the last update, ascending
};

/// GVD nodes {centre, clearance} over the free space of a (denoised) working map, kept across
/// planning cycles. Obstacles are Occupied cells and the map edge; Unknown does not stop radii.
/// Each update costs in proportion to the changed area (plus M_high), not to the map.
class HierarchicalSampler {
 public:
  /// @throw InvalidParamsError if `params` is invalid.
  explicit HierarchicalSampler(SamplerParams params = {});
  ~HierarchicalSampler();
  HierarchicalSampler(HierarchicalSampler&&) noexcept;
  HierarchicalSampler& operator=(HierarchicalSampler&&) noexcept;

  /// Brings the nodes up to date with `map`, whose cells may differ from the previous call's only
  /// inside `changed` (e.g. the rectangle returned by Denoiser::update). The first call, or a
  /// change of geometry, rebuilds. `robot` places M_high; `cycle` is stored as born_cycle.
  void update(const OccupancyGrid& map, CellRect changed, Pose2 robot, int cycle);
  /// Same, with the delta's bounding box; `delta.full_reset` rebuilds.
  void update(const OccupancyGrid& map, const MapDelta& delta, Pose2 robot, int cycle);
  /// Drops every node (ids are not reused), reseeds the visiting order and samples the whole map
  /// again: the result depends only on (params, map, robot).
  void rebuild(const OccupancyGrid& map, Pose2 robot, int cycle);

  /// All nodes, ascending id.
  std::vector<GvdNode> nodes() const;
  std::size_t size() const { return nodes_.size(); }
  /// The node with `id`, or nullptr.
  const GvdNode* node(int id) const;
  /// Number of live nodes whose coverage disk (⌈r⌉ + 1 cells, paper eq. M_c) holds the cell; 0
  /// when out of bounds or the coverage map is off.
  int coverageCount(CellIndex c) const;
  bool covered(CellIndex c) const { return coverageCount(c) > 0; }
  /// Per-cell coverage counts, row-major like the map (empty when coverage is off).
  const std::vector<std::uint16_t>& coverageMap() const { return cover_; }
  /// True when cell c lies in M_high of the last update.
  bool inDenseWindow(CellIndex c) const { return dense_.contains(c.x, c.y); }
  CellRect denseWindow() const { return dense_; }
  const SamplerStats& lastStats() const { return stats_; }
  const SamplerParams& params() const { return params_; }
  /// The working map as last seen.
  const OccupancyGrid& map() const { return map_; }
  /// Number of cached M_high evaluations (kept while nothing they read changes).
  std::size_t cachedEvaluations() const;
  /// Check for tests: re-evaluates every cached M_high candidate on the current map and returns
  /// how many cached answers differ (0 when the cache is exact). O(cache) evaluations.
  std::size_t staleCachedEvaluations() const;

 private:
  struct Proposal {
    CellIndex cell;
    double r_cells;
    std::size_t order;
  };
  /// What an evaluation read: obstacle-index queries (their answers depend only on which cells
  /// of `obstacles` are boundary obstacles) and map cells tested for Free / Occupied (`cells`).
  struct Reads {
    CellRect obstacles;
    CellRect cells;
  };
  /// A dense-window candidate's evaluation, valid while no cell it read changes.
  struct CachedEval {
    bool ok = false;
    bool covered = false;  ///< stopped at its retracted point `cell`, which was discardable()
    bool valid = true;     ///< false once a cell it read changed (kept to be overwritten in place)
    CellIndex cell;
    double r_cells = 0.0;
    Reads reads;
  };
  /// One slot of the dense-window cache: cell c lives in slot (c.y mod side, c.x mod side), so
  /// the cells of one window (side x side at most) never share a slot. `at` = the candidate
  /// cell, x = -1 when empty. A flat array, swept in memory order by invalidateEvals().
  struct EvalSlot {
    CellIndex at{-1, -1};
    CachedEval eval;
    bool holds(CellIndex c) const { return at.x == c.x && at.y == c.y; }
  };
  /// The slot that holds (or would hold) cell c's evaluation.
  EvalSlot& evalSlot(CellIndex c);
  enum class Eval { Rejected, Proposed, Covered };
  void sampleRects(const std::vector<CellRect>& rects, int cycle);
  /// Evaluates `cands` (in their order) and adds the proposals, largest radius first.
  void evaluateAndAdd(const std::vector<CellIndex>& cands, int cycle);
  /// A proposal on cell c would be dropped by this pass: a node sits there or (coverage) a disk covers it.
  bool discardable(CellIndex c) const;
  /// A pass's memo table by cell index: open addressing with linear probing, at most half full,
  /// no erase (a pass looks up a few million keys; std::unordered_map's node per entry cost more).
  template <class V>
  class FlatTable {
   public:
    /// The entry of `key`, and true if it was just made (value-initialised).
    std::pair<V*, bool> tryEmplace(std::size_t key) {
      if ((used_ + 1) * 2 > slots_.size()) grow();
      std::size_t i = slot(key);
      while (slots_[i].key != kEmpty) {
        if (slots_[i].key == key) return {&slots_[i].value, false};
        i = (i + 1) & (slots_.size() - 1);
      }
      slots_[i] = {key, V{}};
      ++used_;
      return {&slots_[i].value, true};
    }
    std::size_t size() const { return used_; }
    /// Calls f(value) for every entry, in no particular order.
    template <class F>
    void forEach(F&& f) const {
      for (const Slot& o : slots_) {
        if (o.key != kEmpty) f(o.value);
      }
    }

   private:
    static constexpr std::size_t kEmpty = ~std::size_t{0};
    struct Slot {
      std::size_t key = kEmpty;
      V value{};
    };
    std::size_t slot(std::size_t key) const {
      return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> shift_);
    }
    void grow() {
      std::vector<Slot> old(slots_.empty() ? 0 : slots_.size() * 2);
      old.swap(slots_);
      if (slots_.empty()) slots_.resize(1024);
      shift_ = 64 - std::countr_zero(slots_.size());
      for (const Slot& o : old) {
        if (o.key == kEmpty) continue;
        std::size_t i = slot(o.key);
        while (slots_[i].key != kEmpty) i = (i + 1) & (slots_.size() - 1);
        slots_[i] = o;
      }
    }
    std::vector<Slot> slots_;
    std::size_t used_ = 0;
    int shift_ = 64;
  };
  /// The answer at a retracted point (evaluateRetracted) and what it read, kept for one pass.
  struct RetractedAnswer {
    Eval e = Eval::Rejected;
    double r_cells = 0.0;
    Reads reads;
    std::size_t uses = 0;  ///< candidates of the pass that retracted to this point
  };
  /// What one pass has computed, by cell index (the map and the nodes do not change until its
  /// proposals are added): the answers at retracted points, and the nearest obstacle to the
  /// retraction steps that fall on a cell centre (walks away from an axis-aligned wall do, and
  /// many of them share their steps).
  struct PassMemo {
    FlatTable<RetractedAnswer> retracted;
    struct Step {
      CellIndex cell;      ///< the nearest obstacle, if found within `bound`
      double bound = 0.0;  ///< the largest bound asked so far
      bool found = false;
    };
    FlatTable<Step> steps;
  };
  /// Evaluates candidate c. With `defer`, stops with Covered (out.cell = the retracted point)
  /// once that point is discardable(): whatever the rest would answer, this pass drops it, since
  /// nodes and coverage only grow during a pass. `retracted`, if given, receives that point.
  /// `memo`, if given, answers what this pass already computed (the same answers and reads).
  Eval evaluate(CellIndex c, Proposal& out, Reads& reads, bool defer, CellIndex* retracted = nullptr,
                PassMemo* memo = nullptr) const;
  /// obstacles_->nearest(cell centre c, bound), through `memo`: the nearest obstacle within a
  /// bound does not depend on the bound once it lies within it (ties: the first in bucket order).
  double stepClearance(CellIndex c, double bound, PassMemo& memo) const;
  /// The rest of evaluate() at retracted point g (clearance of the walk's end bd): open space,
  /// too narrow, or a GVD point with the clearance as radius.
  Eval evaluateRetracted(CellIndex g, double bd, Proposal& out, Reads& reads) const;
  /// A candidate or retracted point `at` with no obstacle within r_max: a node of radius r_max
  /// there (`open_space_nodes`), else rejected.
  Eval openSpace(CellIndex at, Proposal& out) const;
  bool isGvdPoint(CellIndex g, double d_min, Reads& reads) const;
  /// Drops the cached evaluations that read a cell changed in this update (`any`: every changed
  /// cell, `occ`: cells whose Occupied-ness changed) or whose candidate left M_high.
  void invalidateEvals(CellRect rect, const std::vector<CellIndex>& any, const std::vector<CellIndex>& occ);
  void addNode(const Proposal& p, int cycle);
  void removeNode(int id, std::vector<CellRect>& released);
  void setDenseWindow(Pose2 robot);
  /// Half the side of M_high [cells].
  int denseHalf() const;
  const std::vector<CellIndex>& disk(int radius_cells);
  int nodeAt(std::size_t i) const;  ///< id of the node centred on cell i, or -1
  int nodeBucketOf(CellIndex c) const;

  SamplerParams params_;
  double res_ = 0.05;
  double r_min_c_ = 0.0;
  double r_max_c_ = 0.0;
  OccupancyGrid map_;
  std::unique_ptr<internal::ObstacleIndex> obstacles_;
  std::map<int, GvdNode> nodes_;
  std::vector<std::uint16_t> cover_;
  std::unordered_map<std::size_t, int> node_at_;  ///< cell index -> id of the node centred there
  std::vector<std::vector<int>> node_buckets_;    ///< node ids by centre, kNodeBucket-cell squares
  int nbx_ = 0;
  int nby_ = 0;
  std::vector<std::vector<CellIndex>> disks_;  ///< cached disk offsets by integer radius
  CellRect dense_;
  std::vector<EvalSlot> evals_;                   ///< M_high candidates' evaluations, see EvalSlot
  int eval_side_ = 0;                             ///< side of the largest dense window [cells]
  std::vector<std::uint32_t> sat_any_, sat_occ_;  ///< per-update scratch (summed-area tables)
  int next_id_ = 0;
  std::mt19937 rng_;
  std::unique_ptr<WorkerPool> pool_;  // params_.threads; a pointer so that the sampler stays movable
  static constexpr std::size_t kParallelCandidates = 256;  // smaller passes run on one thread
  static constexpr std::size_t kParallelChunk = 32;        // candidates per chunk a thread takes
  SamplerStats stats_;
};

}  // namespace gvdtg::gvd
