// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/morphological_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "gvdtg/common/error.hpp"

namespace gvdtg::frontier {

void FrontierParams::validate() const {
  if (min_overlap_pixels < 0) {
    throw InvalidParamsError("frontier.min_overlap_pixels = " + std::to_string(min_overlap_pixels) + " must be >= 0");
  }
  if (!(max_obstacle_ratio >= 0.0 && max_obstacle_ratio <= 1.0)) {
    throw InvalidParamsError("frontier.max_obstacle_ratio = " + std::to_string(max_obstacle_ratio) +
                             " must lie in [0, 1]");
  }
  if (crop_margin_cells < 0 || crop_margin_cells > 10) {
    throw InvalidParamsError("frontier.crop_margin_cells = " + std::to_string(crop_margin_cells) +
                             " must lie in [0, 10]");
  }
}

const char* toString(FrontierVerdict v) {
  switch (v) {
    case FrontierVerdict::NoUnknown:
      return "no_unknown";
    case FrontierVerdict::OpenFrontier:
      return "open_frontier";
    case FrontierVerdict::SmallContact:
      return "small_contact";
    case FrontierVerdict::ObstacleEdge:
      return "obstacle_edge";
    case FrontierVerdict::Frontier:
      return "frontier";
    case FrontierVerdict::NaiveFrontier:
      return "naive_frontier";
  }
  return "?";
}

namespace {

CellRect cropRect(CellIndex c, double radius_cells, int margin) {
  const int r = static_cast<int>(std::ceil(radius_cells)) + margin;
  return {c.x - r, c.y - r, c.x + r + 1, c.y + r + 1};
}

}  // namespace

FrontierVerdict classifyCell(const OccupancyGrid& map, CellIndex centre, double radius_cells,
                             const FrontierParams& params) {
  const CellRect rect = cropRect(centre, radius_cells, params.crop_margin_cells);
  const double rr = (radius_cells + params.crop_margin_cells) * (radius_cells + params.crop_margin_cells);
  const int w = rect.width();
  const int h = rect.height();
  // The disk-shaped crop as one byte per cell, bits kUnknown / kFree / kObstacle (0 outside the
  // disk); cells off the map count as obstacle (the map edge is a wall). A frame of empty cells
  // around it lets the 3 x 3 pass below read every neighbour without a bounds test.
  constexpr std::uint8_t kUnknown = 1, kFree = 2, kObstacle = 4;
  const int fw = w + 2;
  thread_local std::vector<std::uint8_t> crop;
  crop.assign(static_cast<std::size_t>(fw) * static_cast<std::size_t>(h + 2), 0);
  int n_unknown = 0;
  int n_obstacle = 0;
  for (int y = rect.y0; y < rect.y1; ++y) {
    std::uint8_t* row = crop.data() + static_cast<std::size_t>(y - rect.y0 + 1) * static_cast<std::size_t>(fw) + 1;
    for (int x = rect.x0; x < rect.x1; ++x) {
      const double dx = x - centre.x;
      const double dy = y - centre.y;
      if (dx * dx + dy * dy > rr + 1e-9) continue;
      switch (map.get(x, y)) {
        case CellState::Unknown:
          row[x - rect.x0] = kUnknown;
          ++n_unknown;
          break;
        case CellState::Free:
          row[x - rect.x0] = kFree;
          break;
        case CellState::Occupied:
          row[x - rect.x0] = kObstacle;
          ++n_obstacle;
          break;
      }
    }
  }
  if (n_unknown == 0) return FrontierVerdict::NoUnknown;
  if (params.test == FrontierTest::Naive) return FrontierVerdict::NaiveFrontier;
  if (n_obstacle == 0) return FrontierVerdict::OpenFrontier;

  // The paper's morphology: dilate each mask by the 8-neighbourhood (3 x 3), contact = dilated
  // unknown AND dilated free, edge = contact AND dilated obstacle, counted over the crop. One
  // cell's three dilations are the OR of its 3 x 3 neighbours' bits.
  int n_contact = 0;
  int n_edge = 0;
  for (int y = 1; y <= h; ++y) {
    const std::uint8_t* up = crop.data() + static_cast<std::size_t>(y - 1) * static_cast<std::size_t>(fw);
    const std::uint8_t* mid = up + fw;
    const std::uint8_t* down = mid + fw;
    for (int x = 1; x <= w; ++x) {
      const std::uint8_t any =
          up[x - 1] | up[x] | up[x + 1] | mid[x - 1] | mid[x] | mid[x + 1] | down[x - 1] | down[x] | down[x + 1];
      if ((any & (kUnknown | kFree)) != (kUnknown | kFree)) continue;
      ++n_contact;
      n_edge += (any & kObstacle) != 0 ? 1 : 0;
    }
  }
  if (n_contact < params.min_overlap_pixels) return FrontierVerdict::SmallContact;
  const double ratio = static_cast<double>(n_edge) / static_cast<double>(n_contact);
  if (ratio > params.max_obstacle_ratio) return FrontierVerdict::ObstacleEdge;
  return FrontierVerdict::Frontier;
}

MorphologicalDetector::MorphologicalDetector(FrontierParams params) : params_(params) {
  params_.validate();
}

FrontierVerdict MorphologicalDetector::verdict(int node_id) const {
  const auto it = entries_.find(node_id);
  if (it == entries_.end()) {
    throw Error("MorphologicalDetector::verdict(): node " + std::to_string(node_id) + " is unknown");
  }
  return it->second.verdict;
}

CellRect MorphologicalDetector::prepareChanges(const OccupancyGrid& map, const MapDelta& delta) {
  // A summed-area table of the changed cells over their box: "did a cell of this crop change"
  // is O(1) per node instead of a scan of every change.
  const CellRect box = delta.bbox.intersected(CellRect{0, 0, map.width(), map.height()});
  const auto bw = static_cast<std::size_t>(std::max(0, box.width())) + 1;
  if (!delta.full_reset && !box.empty()) {
    sat_.assign(bw * (static_cast<std::size_t>(box.height()) + 1), 0);
    for (const std::size_t i : delta.changed) {
      const CellIndex c = map.cellOf(i);
      if (box.contains(c.x, c.y))
        ++sat_[static_cast<std::size_t>(c.y - box.y0 + 1) * bw + static_cast<std::size_t>(c.x - box.x0 + 1)];
    }
    for (std::size_t y = 1; y <= static_cast<std::size_t>(box.height()); ++y) {
      std::uint32_t row = 0;
      for (std::size_t x = 1; x < bw; ++x) {
        row += sat_[y * bw + x];
        sat_[y * bw + x] = row + sat_[(y - 1) * bw + x];
      }
    }
  }
  return box;
}

bool MorphologicalDetector::changedIn(const CellRect& box, const CellRect& crop) const {
  const CellRect r = crop.intersected(box);
  if (r.empty()) return false;
  const auto bw = static_cast<std::size_t>(box.width()) + 1;
  const auto x0 = static_cast<std::size_t>(r.x0 - box.x0), x1 = static_cast<std::size_t>(r.x1 - box.x0);
  const auto y0 = static_cast<std::size_t>(r.y0 - box.y0), y1 = static_cast<std::size_t>(r.y1 - box.y0);
  return sat_[y1 * bw + x1] + sat_[y0 * bw + x0] != sat_[y0 * bw + x1] + sat_[y1 * bw + x0];
}

void MorphologicalDetector::retest(const OccupancyGrid& map, const GvdNode& n, const CellRect& crop) {
  ++last_retested_;
  const double rc = n.radius_m / map.resolution();
  max_reach_ = std::max(max_reach_, (crop.width() - 1) / 2);
  entries_[n.id] = Entry{crop, classifyCell(map, n.cell, rc, params_)};
}

std::vector<int> MorphologicalDetector::update(const OccupancyGrid& map, const std::vector<GvdNode>& nodes,
                                               const MapDelta& delta) {
  last_retested_ = 0;
  std::unordered_set<int> alive;
  alive.reserve(nodes.size());
  const CellRect box = prepareChanges(map, delta);
  for (const GvdNode& n : nodes) {
    alive.insert(n.id);
    const CellRect crop = cropRect(n.cell, n.radius_m / map.resolution(), params_.crop_margin_cells);
    auto it = entries_.find(n.id);
    if (it == entries_.end() || it->second.crop != crop || delta.full_reset || changedIn(box, crop))
      retest(map, n, crop);
  }
  for (auto it = entries_.begin(); it != entries_.end();) {
    it = alive.count(it->first) ? std::next(it) : entries_.erase(it);
  }
  frontiers_.clear();
  for (const auto& [id, e] : entries_) {
    if (isFrontier(e.verdict)) frontiers_.push_back(id);
  }
  std::sort(frontiers_.begin(), frontiers_.end());
  return frontiers_;
}

std::vector<int> MorphologicalDetector::update(const OccupancyGrid& map, const std::vector<GvdNode>& added,
                                               const std::vector<int>& removed, const std::vector<const GvdNode*>& near,
                                               const MapDelta& delta) {
  if (delta.full_reset) throw InvalidParamsError("MorphologicalDetector::update(): a full reset needs every node");
  last_retested_ = 0;
  // frontiers_ stays sorted: each verdict that changes moves its id in or out.
  auto setFrontier = [&](int id, bool on) {
    const auto it = std::lower_bound(frontiers_.begin(), frontiers_.end(), id);
    const bool in = it != frontiers_.end() && *it == id;
    if (on && !in) frontiers_.insert(it, id);
    if (!on && in) frontiers_.erase(it);
  };
  for (const int id : removed) {
    if (entries_.erase(id) > 0) setFrontier(id, false);
  }
  const CellRect box = prepareChanges(map, delta);
  auto visit = [&](const GvdNode& n, bool fresh) {
    const CellRect crop = cropRect(n.cell, n.radius_m / map.resolution(), params_.crop_margin_cells);
    const auto it = entries_.find(n.id);
    if (!fresh && it != entries_.end() && it->second.crop == crop && !changedIn(box, crop)) return;
    retest(map, n, crop);
    setFrontier(n.id, isFrontier(entries_.at(n.id).verdict));
  };
  for (const GvdNode& n : added) visit(n, true);
  for (const GvdNode* n : near) visit(*n, false);
  return frontiers_;
}

}  // namespace gvdtg::frontier
