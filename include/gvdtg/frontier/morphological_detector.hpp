// SPDX-License-Identifier: BSD-3-Clause
// Frontier test over GVD cells (paper section "Frontier Detection Based on Morphology").
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/gvd/gvd_node.hpp"

namespace gvdtg::frontier {

enum class FrontierTest {
  Morphological,  ///< the paper's test: dilation overlap count and obstacle ratio
  Naive,          ///< "unknown inside the GVD cell" (baseline / ablation)
};

struct FrontierParams {
  FrontierTest test = FrontierTest::Morphological;
  int min_overlap_pixels = 5;  // [cells]
  double max_obstacle_ratio = 0.8;
  int crop_margin_cells = 1;  // around the disk of radius r_g
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.choice("test", test, {{"morphological", FrontierTest::Morphological}, {"naive", FrontierTest::Naive}});
    v.field("min_overlap_pixels", min_overlap_pixels, "unknown/free contact below this: not a frontier");
    v.field("max_obstacle_ratio", max_obstacle_ratio, "contact share next to obstacles above this: not a frontier");
    v.field("crop_margin_cells", crop_margin_cells, "crop = GVD disk + this margin [cells]");
  }
};

/// Why a node was or was not judged a frontier (for tests, figures and the replay).
enum class FrontierVerdict {
  NoUnknown,      ///< the crop holds no unknown cell
  OpenFrontier,   ///< unknown and free, no obstacle: frontier
  SmallContact,   ///< unknown∩free overlap < min_overlap_pixels
  ObstacleEdge,   ///< overlap mostly next to obstacles (> max_obstacle_ratio)
  Frontier,       ///< passed both tests
  NaiveFrontier,  ///< naive test: unknown inside the cell
};

inline bool isFrontier(FrontierVerdict v) {
  return v == FrontierVerdict::OpenFrontier || v == FrontierVerdict::Frontier || v == FrontierVerdict::NaiveFrontier;
}
const char* toString(FrontierVerdict v);

/// Classifies one GVD cell of `map` (centre cell, radius in cells) — stateless.
FrontierVerdict classifyCell(const OccupancyGrid& map, CellIndex centre, double radius_cells,
                             const FrontierParams& params);

/// Keeps the verdict of every GVD node across cycles; re-tests only nodes that are new or whose
/// crop intersects the cycle's changed cells.
class MorphologicalDetector {
 public:
  explicit MorphologicalDetector(FrontierParams params = {});

  /// `nodes`: the current GVD nodes. `delta`: changes of `map` since the previous call.
  /// Returns the ids of the frontier nodes, ascending.
  std::vector<int> update(const OccupancyGrid& map, const std::vector<GvdNode>& nodes, const MapDelta& delta);
  /// The same answer from the change alone (delta not a full reset): the nodes `added` since the
  /// previous call, the ids `removed`, and `near`: the current nodes whose crop may hold a cell of
  /// `delta` (any superset of them will do). O(change), not O(nodes).
  std::vector<int> update(const OccupancyGrid& map, const std::vector<GvdNode>& added, const std::vector<int>& removed,
                          const std::vector<const GvdNode*>& near, const MapDelta& delta);
  /// The largest crop half-width [cells] of any node tested so far (near's reach beyond a change).
  int maxCropReach() const { return max_reach_; }

  const std::vector<int>& frontiers() const { return frontiers_; }
  FrontierVerdict verdict(int node_id) const;
  /// Nodes re-tested in the last update (for benchmarks and the incremental test).
  std::size_t lastRetested() const { return last_retested_; }
  const FrontierParams& params() const { return params_; }

 private:
  struct Entry {
    CellRect crop;
    FrontierVerdict verdict;
  };
  FrontierParams params_;
  std::unordered_map<int, Entry> entries_;
  std::vector<std::uint32_t> sat_;  // update() scratch: summed-area table of the changed cells
  int max_reach_ = 0;
  /// Fills sat_ for `delta` over its box (clipped to `map`), which it returns.
  CellRect prepareChanges(const OccupancyGrid& map, const MapDelta& delta);
  bool changedIn(const CellRect& box, const CellRect& crop) const;
  /// Tests node `n` again (its verdict and crop replace any kept ones).
  void retest(const OccupancyGrid& map, const GvdNode& n, const CellRect& crop);
  std::vector<int> frontiers_;
  std::size_t last_retested_ = 0;
};

}  // namespace gvdtg::frontier
