// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/gvd/denoiser.hpp"

#include <algorithm>
#include <string>

#include "gvdtg/common/error.hpp"

namespace gvdtg::gvd {

VoteCount voteCountFromString(std::string_view s) {
  if (s == "free") return VoteCount::Free;
  if (s == "known") return VoteCount::Known;
  throw InvalidParamsError("denoise.count: '" + std::string(s) + "' is not one of free | known");
}

const char* toString(VoteCount c) {
  return c == VoteCount::Free ? "free" : "known";
}

void DenoiseParams::validate() const {
  if (window < 3 || window > 15 || window % 2 == 0) {
    throw InvalidParamsError("denoise.window = " + std::to_string(window) + "; expected an odd value in 3..15");
  }
  if (vote_threshold < 0 || vote_threshold >= window * window - 1) {
    throw InvalidParamsError("denoise.vote_threshold = " + std::to_string(vote_threshold) + "; expected 0.." +
                             std::to_string(window * window - 2));
  }
}

Denoiser::Denoiser(DenoiseParams params) : params_(params) {
  params_.validate();
}

CellRect Denoiser::update(const OccupancyGrid& explored, const MapDelta& delta) {
  for (std::size_t i : delta.changed) {
    if (i >= explored.size()) {
      throw OutOfBoundsError("Denoiser::update(): changed index " + std::to_string(i) + " outside a " +
                             std::to_string(explored.width()) + "x" + std::to_string(explored.height()) + " map");
    }
  }
  const bool reset = map_.empty() || delta.full_reset || !map_.sameGeometry(explored);
  CellRect changed_rect;
  auto note = [&](int x, int y) { changed_rect = changed_rect.united(CellRect{x, y, x + 1, y + 1}); };
  if (reset) {
    map_ = explored;
    changed_rect = explored.bounds();
  } else {
    for (std::size_t i : delta.changed) {
      if (map_[i] != explored[i]) {
        map_[i] = explored[i];
        const CellIndex c = explored.cellOf(i);
        note(c.x, c.y);
      }
    }
  }
  const CellRect crop = delta.bbox.intersected(explored.bounds());
  const int half = params_.window / 2;
  const bool count_known = params_.count == VoteCount::Known;
  for (int y = crop.y0; y < crop.y1; ++y) {
    for (int x = crop.x0; x < crop.x1; ++x) {
      if (map_(x, y) != CellState::Unknown) continue;
      int n = 0;
      for (int qy = std::max(0, y - half); qy <= std::min(explored.height() - 1, y + half); ++qy) {
        for (int qx = std::max(0, x - half); qx <= std::min(explored.width() - 1, x + half); ++qx) {
          const CellState s = explored(qx, qy);
          n += (s == CellState::Free || (count_known && s == CellState::Occupied)) ? 1 : 0;
        }
      }
      if (n > params_.vote_threshold) {
        map_(x, y) = CellState::Free;
        note(x, y);
      }
    }
  }
  return reset ? explored.bounds() : changed_rect;
}

}  // namespace gvdtg::gvd
