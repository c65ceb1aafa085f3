// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/morphological_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <unordered_set>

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
    case FrontierVerdict::NoUnknown: return "no_unknown";
    case FrontierVerdict::OpenFrontier: return "open_frontier";
    case FrontierVerdict::SmallContact: return "small_contact";
    case FrontierVerdict::ObstacleEdge: return "obstacle_edge";
    case FrontierVerdict::Frontier: return "frontier";
    case FrontierVerdict::NaiveFrontier: return "naive_frontier";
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
  // Masks over the disk-shaped crop; cells off the map count as obstacle (the map edge is a wall).
  cv::Mat unknown = cv::Mat::zeros(h, w, CV_8U);
  cv::Mat free = cv::Mat::zeros(h, w, CV_8U);
  cv::Mat obstacle = cv::Mat::zeros(h, w, CV_8U);
  int n_unknown = 0;
  int n_obstacle = 0;
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      const double dx = x - centre.x;
      const double dy = y - centre.y;
      if (dx * dx + dy * dy > rr + 1e-9) continue;
      const int my = y - rect.y0;
      const int mx = x - rect.x0;
      switch (map.get(x, y)) {
        case CellState::Unknown:
          unknown.at<std::uint8_t>(my, mx) = 1;
          ++n_unknown;
          break;
        case CellState::Free: free.at<std::uint8_t>(my, mx) = 1; break;
        case CellState::Occupied:
          obstacle.at<std::uint8_t>(my, mx) = 1;
          ++n_obstacle;
          break;
      }
    }
  }
  if (n_unknown == 0) return FrontierVerdict::NoUnknown;
  if (params.test == FrontierTest::Naive) return FrontierVerdict::NaiveFrontier;
  if (n_obstacle == 0) return FrontierVerdict::OpenFrontier;

  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});  // 8-neighbourhood
  cv::Mat du, df, dob;
  cv::dilate(unknown, du, kernel);
  cv::dilate(free, df, kernel);
  cv::dilate(obstacle, dob, kernel);
  const cv::Mat contact = du.mul(df);
  const int n_contact = cv::countNonZero(contact);
  if (n_contact < params.min_overlap_pixels) return FrontierVerdict::SmallContact;
  const int n_edge = cv::countNonZero(contact.mul(dob));
  const double ratio = static_cast<double>(n_edge) / static_cast<double>(n_contact);
  if (ratio > params.max_obstacle_ratio) return FrontierVerdict::ObstacleEdge;
  return FrontierVerdict::Frontier;
}

MorphologicalDetector::MorphologicalDetector(FrontierParams params) : params_(params) { params_.validate(); }

FrontierVerdict MorphologicalDetector::verdict(int node_id) const {
  const auto it = entries_.find(node_id);
  if (it == entries_.end()) {
    throw Error("MorphologicalDetector::verdict(): node " + std::to_string(node_id) + " is unknown");
  }
  return it->second.verdict;
}

std::vector<int> MorphologicalDetector::update(const OccupancyGrid& map, const std::vector<GvdNode>& nodes,
                                               const MapDelta& delta) {
  last_retested_ = 0;
  std::unordered_set<int> alive;
  alive.reserve(nodes.size());
  // Changed cells bucketed coarsely so a node's crop can be checked without scanning every change.
  for (const GvdNode& n : nodes) {
    alive.insert(n.id);
    const double rc = n.radius_m / map.resolution();
    const CellRect crop = cropRect(n.cell, rc, params_.crop_margin_cells);
    auto it = entries_.find(n.id);
    bool retest = it == entries_.end() || it->second.crop != crop || delta.full_reset;
    if (!retest && !delta.bbox.intersected(crop).empty()) {
      for (const std::size_t i : delta.changed) {
        const CellIndex c = map.cellOf(i);
        if (crop.contains(c.x, c.y)) {
          retest = true;
          break;
        }
      }
    }
    if (!retest) continue;
    ++last_retested_;
    entries_[n.id] = Entry{crop, classifyCell(map, n.cell, rc, params_)};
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

}  // namespace gvdtg::frontier
