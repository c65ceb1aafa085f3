// SPDX-License-Identifier: BSD-3-Clause
// Incremental map denoising by trusted-neighbourhood voting (paper Algorithm 1).
#pragma once

#include <string_view>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::gvd {

/// What the vote counts in the window around an unknown cell.
enum class VoteCount {
  Free,   ///< free neighbours (the paper's text)
  Known,  ///< free or occupied neighbours (the paper's Algorithm 1)
};

/// "free" | "known". @throw InvalidParamsError for anything else.
VoteCount voteCountFromString(std::string_view s);
const char* toString(VoteCount c);

struct DenoiseParams {
  int window = 5;          // 3..15
  int vote_threshold = 3;  // 0..window²-1
  VoteCount count = VoteCount::Free;
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("window", window, "vote window side [cells], odd");
    v.field("vote_threshold", vote_threshold, "unknown -> free when the count is > this");
    v.choice("count", count, {{"free", VoteCount::Free}, {"known", VoteCount::Known}});
  }
};

/// Holds the denoised working map. Each update copies the raw state of the changed cells and
/// then votes every Unknown cell inside the delta's bounding box (the paper's M_crop) over its
/// window in the raw explored map. Cells outside the box are never touched; an Occupied cell is
/// never changed by a vote; the raw map is only read.
class Denoiser {
 public:
  /// @throw InvalidParamsError if `params` is invalid.
  explicit Denoiser(DenoiseParams params = {});

  /// Brings the working map up to date with `explored`, given the cells that changed since the
  /// previous call. The first call, a geometry change or `delta.full_reset` copies `explored`
  /// whole and votes over `delta.bbox`. Returns the rectangle holding every working-map cell whose
  /// state changed in this call (empty if none); after a reset, the whole map.
  /// @throw OutOfBoundsError if a changed index lies outside `explored`.
  CellRect update(const OccupancyGrid& explored, const MapDelta& delta);

  /// The denoised working map (empty before the first update).
  const OccupancyGrid& map() const { return map_; }
  const DenoiseParams& params() const { return params_; }
  /// Forgets the working map; the next update starts from scratch.
  void reset() { map_ = OccupancyGrid(); }

 private:
  DenoiseParams params_;
  OccupancyGrid map_;
};

}  // namespace gvdtg::gvd
