// SPDX-License-Identifier: BSD-3-Clause
// Connectivity-constrained mean shift over GVD nodes (paper eqs. bandwith, points_connectable,
// mean, label_rule), KD-tree accelerated and incremental per planning cycle.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/point_index.hpp"

namespace gvdtg::topology {

struct MeanShiftParams {
  double quantile = 0.3;                         // q of eq. (bandwith), in (0, 1)
  std::size_t exact_bandwidth_max_nodes = 2000;  // >= 2; above, r_m is sampled
  std::size_t bandwidth_sample_pairs = 200000;   // >= 100; drawn seeded
  double bandwidth_max_m = 3.0;                  // >= 0; the cap bounds the cost, chosen on S1-S4 (docs/planner.md)
  double bandwidth_tolerance = 0.25;             // > 0
  double bandwidth_recheck_growth = 0.25;        // > 0
  int max_iterations = 50;                       // >= 1
  double convergence_epsilon_m = 1e-3;           // > 0
  double merge_fraction = 0.5;                   // in (0, 2]; merged centres must also be connected
  bool constrained = true;                       // off: no connectivity anywhere, for comparison
  bool use_kdtree = true;                        // off: the benchmark reference
  std::uint32_t seed = 1;                        ///< seed of the pair sampler
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("quantile", quantile, "bandwidth quantile q of pairwise distances");
    v.field("exact_bandwidth_max_nodes", exact_bandwidth_max_nodes, "exact bandwidth up to this many nodes");
    v.field("bandwidth_sample_pairs", bandwidth_sample_pairs, "pairs sampled above that");
    v.field("bandwidth_max_m", bandwidth_max_m, "> 0: cap of the quantile bandwidth [m]; 0 = uncapped (paper)");
    v.field("bandwidth_tolerance", bandwidth_tolerance, "relative drift that triggers a full re-cluster");
    v.field("bandwidth_recheck_growth", bandwidth_recheck_growth, "node count growth that triggers a re-estimate");
    v.field("max_iterations", max_iterations, "mean-shift iterations per seed");
    v.field("convergence_epsilon_m", convergence_epsilon_m, "convergence step [m]");
    v.field("merge_fraction", merge_fraction, "merge centres closer than this * bandwidth");
    v.field("constrained", constrained, "connectivity constraint on (off: plain mean shift)");
    v.field("use_kdtree", use_kdtree, "KD-tree neighbour search (off: linear scan)");
  }
};

/// A topological node: a cluster centre in free space and the GVD nodes labelled to it.
struct TopoNode {
  int id = -1;               ///< stable while the cluster lives; never reused
  Point2 position;           ///< the converged mean-shift centre [m]
  CellIndex cell;            ///< grid cell of `position`
  std::vector<int> members;  ///< GVD node ids, ascending
};

/// What the last compute()/update() did.
struct MeanShiftStats {
  bool full_recluster = false;  ///< every node was re-seeded (first call, bandwidth drift, map reset)
  double bandwidth_m = 0.0;     ///< r_m in use
  std::size_t nodes = 0;        ///< GVD nodes held
  std::size_t seeds_run = 0;    ///< nodes whose mean shift was run this cycle
  std::size_t stranded = 0;     ///< nodes whose own cell is blocked (no label)
  std::size_t centres = 0;
  std::size_t centres_created = 0;
  std::size_t centres_removed = 0;
  std::size_t labels_changed = 0;  ///< nodes whose label differs from the previous cycle (incl. new ones)
};

/// q-quantile of the pairwise distances of `pts` (eq. bandwith). Exact (all n(n-1)/2 pairs) when
/// pts.size() <= exact_max_nodes, else estimated from `sample_pairs` pairs drawn uniformly with a
/// std::mt19937 seeded by `seed`. Returns 0 for fewer than 2 points.
/// @throw InvalidParamsError if q is not in (0, 1).
double pairwiseDistanceQuantile(const std::vector<Point2>& pts, double q, std::size_t exact_max_nodes,
                                std::size_t sample_pairs, std::uint32_t seed);

/// What one MeanShift::update() (or compute()) changed, for a stage that follows the clusters
/// (TopoGraph::update()).
struct MeanShiftChanges {
  std::uint64_t update = 0;          ///< the call's number: 1 for the first update() or compute()
  bool full = false;                 ///< every node was re-clustered; the lists below are not filled
  std::vector<int> centres_created;  ///< ascending (ids count up)
  std::vector<int> centres_erased;
  std::vector<int> relabelled;  ///< GVD node ids attached to or detached from a centre (repeats possible)
};

class MeanShift {
 public:
  /// @throw InvalidParamsError if params are invalid.
  explicit MeanShift(MeanShiftParams params = {});

  /// Forgets all state and clusters `nodes` from scratch. The oracle must hold the current map.
  /// @throw InvalidParamsError on duplicate node ids.
  const MeanShiftStats& compute(const std::vector<GvdNode>& nodes, ConnectivityOracle& oracle);

  /// One planning cycle: `added` nodes are new (ids not yet held), `removed` ids disappear;
  /// `mask_delta` is what oracle.update() returned this cycle. Re-seeds only the touched nodes
  /// (see docs/topology.md), keeps the other labels and centres.
  /// @throw InvalidParamsError if an added id is already held.
  const MeanShiftStats& update(const std::vector<GvdNode>& added, const std::vector<int>& removed,
                               const MapDelta& mask_delta, ConnectivityOracle& oracle);

  /// All centres, ascending id; `with_members` = false leaves `members` empty (O(centres)).
  std::vector<TopoNode> topoNodes(bool with_members = true) const;
  /// The centre `id`, if it exists.
  std::optional<TopoNode> topoNode(int id) const;
  /// Number of centres (topoNodes().size(), O(1)).
  std::size_t centreCount() const { return centres_.size(); }
  /// Whether the centre `id` exists (O(1)).
  bool hasCentre(int id) const { return centres_.count(id) > 0; }
  /// A centre's position and cell; false when there is no centre `id`.
  bool centre(int id, Point2& position, CellIndex& cell) const;
  const MeanShiftChanges& changes() const { return changes_; }
  /// Calls f(id, position, cell) for every centre, in no particular order (O(centres)).
  template <class F>
  void forEachCentre(F&& f) const {
    for (const auto& [id, c] : centres_) f(id, c.position, c.cell);
  }
  /// Centre id of a GVD node; -1 when unknown id or stranded (its own cell is blocked).
  int labelOf(int gvd_id) const;
  const std::unordered_map<int, int>& labels() const { return label_; }
  /// The GVD node `id` or nullptr.
  const GvdNode* node(int id) const;
  const std::unordered_map<int, GvdNode>& nodes() const { return nodes_; }
  /// Spatial index over the held GVD node positions.
  const PointIndex& index() const { return index_; }
  double bandwidth() const { return bandwidth_; }
  const MeanShiftStats& stats() const { return stats_; }
  const MeanShiftParams& params() const { return params_; }

  /// Runs the (constrained or plain) mean shift from `start` over the held nodes; returns the
  /// converged centre and the neighbour count of its last window. Exposed for tests. Reuses
  /// buffers of this object: not for concurrent calls on one MeanShift.
  std::pair<Point2, std::size_t> shiftFrom(Point2 start, ConnectivityOracle& oracle) const;

 private:
  struct Centre {
    Point2 position;
    CellIndex cell;
    std::vector<int> members;  // unsorted; kept small by erase-by-swap
    double reach_m = 0.0;      // >= the distance of every member (of any member it ever had)
  };
  struct Memo;  // cell -> converged mode of an earlier trajectory in the same recluster()
  std::pair<Point2, std::size_t> shift(Point2 start, ConnectivityOracle& oracle, Memo* memo) const;
  /// The window of `p` (the held nodes within the bandwidth) into scratch_.window / cells.
  void gatherWindow(Point2 p) const;
  /// update()'s steps: the held nodes (returns the removed positions; added ids are touched), the
  /// bandwidth (returns whether every node is re-clustered), the nodes a mask change touches.
  std::vector<Point2> followNodes(const std::vector<GvdNode>& added, const std::vector<int>& removed,
                                  std::unordered_set<int>& touched);
  bool followBandwidth(bool full_reset);
  void touchMaskChange(const MapDelta& mask_delta, ConnectivityOracle& oracle, std::unordered_set<int>& touched) const;
  /// recluster()'s steps: the seeds' modes (the passable seeds into live_seeds), strongest first;
  /// the modes merged into centres; the seeds' labels; untouched nodes moved to a closer new centre.
  struct Mode;
  std::vector<Mode> shiftSeeds(const std::vector<int>& seeds, ConnectivityOracle& oracle, std::vector<int>& live_seeds);
  void mergeModes(const std::vector<Mode>& modes, ConnectivityOracle& oracle);
  void labelSeeds(const std::vector<int>& live_seeds, ConnectivityOracle& oracle);
  void preferNewCentres(const std::unordered_set<int>& seed_set, int first_new, ConnectivityOracle& oracle);
  void estimateBandwidth();
  void detach(int gvd_id);
  void attach(int gvd_id, int centre_id);
  int nearestCentre(const GvdNode& n, ConnectivityOracle& oracle) const;
  int newCentre(Point2 p, CellIndex c);
  void recluster(const std::vector<int>& seeds, ConnectivityOracle& oracle,
                 const std::unordered_map<int, int>& previous_label);

  /// Position and cell of every held node with an id in [0, dense_.size()), by id: the mean-shift
  /// windows read them without a hash lookup per neighbour (ids outside use nodes_).
  struct Held {
    Point2 position;
    CellIndex cell;
    bool live = false;
  };
  void holdDense(const GvdNode& n);
  void dropDense(int id);
  const GvdNode& heldNode(int id) const { return nodes_.at(id); }
  /// The cell of the held node `id` (from dense_ when it is there).
  CellIndex heldCell(int id) const {
    if (id >= 0 && static_cast<std::size_t>(id) < dense_.size() && dense_[static_cast<std::size_t>(id)].live) {
      return dense_[static_cast<std::size_t>(id)].cell;
    }
    return nodes_.at(id).cell;
  }

  /// shift()'s per-call buffers, kept between calls so a window allocates nothing.
  struct Scratch {
    std::vector<Neighbour> nb;
    std::vector<Point2> window;  // positions of the neighbours, in radiusSearch order
    std::vector<CellIndex> cells;
    std::vector<std::uint8_t> linked;
    std::vector<std::size_t> visited;
    std::vector<Neighbour> centres;  // nearestCentre(), recluster()'s merge test
  };
  mutable Scratch scratch_;
  /// nearestCentre()'s candidates (distance, id, cell), kept between calls.
  struct CentreCandidate {
    double d;
    int id;
    CellIndex cell;
    bool operator<(const CentreCandidate& o) const { return d < o.d || (d == o.d && id < o.id); }
  };
  mutable std::vector<CentreCandidate> centre_order_;

  MeanShiftParams params_;
  std::unordered_map<int, GvdNode> nodes_;
  std::vector<Held> dense_;
  PointIndex index_;
  std::unordered_map<int, Centre> centres_;
  PointIndex centre_index_;  // the centres' positions, id = centre id
  std::unordered_map<int, int> label_;
  double bandwidth_ = 0.0;
  std::size_t nodes_at_estimate_ = 0;
  int next_centre_id_ = 0;
  MeanShiftStats stats_;
  MeanShiftChanges changes_;
};

}  // namespace gvdtg::topology
