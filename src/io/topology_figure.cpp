// SPDX-License-Identifier: BSD-3-Clause
// The topology figure of `gvdtg topo` (see graph_output.hpp).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "gvdtg/io/graph_output.hpp"
#include "io/internal/figure_canvas.hpp"

namespace gvdtg::io {
namespace {

using internal::bgrScalar;
using internal::kShift;
namespace tc = topology_colours;

std::array<std::uint8_t, 3> edgeColour(topology::EdgeKind k) {
  switch (k) {
    case topology::EdgeKind::Gvd:
      return tc::kEdgeGvd;
    case topology::EdgeKind::Center:
      return tc::kEdgeCenter;
    case topology::EdgeKind::AStar:
      return tc::kEdgeAStar;
  }
  return tc::kEdgeGvd;
}

// A GVD node's colour: passages black, regions from a fixed palette by id (neighbouring ids
// are far apart in it), no region the plain node colour.
std::array<std::uint8_t, 3> regionColour(const TopologySnapshot& s, int region) {
  if (region < 0 || static_cast<std::size_t>(region) >= s.regions.size()) return tc::kGvdNode;
  if (s.regions[static_cast<std::size_t>(region)].passage) return {0, 0, 0};
  static constexpr std::array<std::uint8_t, 3> kPalette[] = {
      {230, 25, 75},  {60, 180, 75},  {0, 130, 200}, {245, 130, 48}, {145, 30, 180}, {70, 200, 200},
      {240, 50, 230}, {170, 110, 40}, {128, 128, 0}, {0, 0, 128},    {128, 0, 0},    {210, 180, 20}};
  return kPalette[(static_cast<std::size_t>(region) * 5) % std::size(kPalette)];
}

// Draws the disks, edges, nodes and robot of `s` onto the canvas.
void drawGraph(internal::MapCanvas& canvas, const TopologySnapshot& s) {
  cv::Mat& img = canvas.image;
  const double px_per_cell = canvas.scale;
  const int thin = 1;
  const int node_r = std::max(2, static_cast<int>(px_per_cell * 0.6));
  const int topo_r = std::max(5, static_cast<int>(px_per_cell * 1.6));

  // GVD disks: thin outlines, blended so that overlapping disks stay readable.
  cv::Mat disks = img.clone();
  for (const GvdNode& n : s.gvd_nodes) {
    cv::circle(disks, canvas.fixed(n.position),
               static_cast<int>(std::lround(canvas.metresToPx(n.radius_m) * (1 << kShift))), bgrScalar(tc::kGvdDisk),
               thin, cv::LINE_AA, kShift);
  }
  cv::addWeighted(disks, 0.55, img, 0.45, 0.0, img);

  // Region outlines (hulls of their nodes' disks) in the regions' colours, under the edges.
  for (const topology::Region& r : s.regions) {
    for (std::size_t i = 1; i < r.outline.size(); ++i) {
      cv::line(img, canvas.fixed(r.outline[i - 1]), canvas.fixed(r.outline[i]), bgrScalar(regionColour(s, r.id)), 2,
               cv::LINE_AA, kShift);
    }
  }

  // Edges: centre links thin, GVD links medium, A* joins thick (drawn last, on top).
  const topology::EdgeKind order[] = {topology::EdgeKind::Center, topology::EdgeKind::Gvd, topology::EdgeKind::AStar};
  for (const topology::EdgeKind kind : order) {
    const int thickness = kind == topology::EdgeKind::Center ? 1 : (kind == topology::EdgeKind::Gvd ? 2 : 3);
    for (const topology::Edge& e : s.edges) {
      if (e.kind != kind) continue;
      for (std::size_t i = 1; i < e.path.size(); ++i) {
        cv::line(img, canvas.fixed(e.path[i - 1]), canvas.fixed(e.path[i]), bgrScalar(edgeColour(kind)), thickness,
                 cv::LINE_AA, kShift);
      }
    }
  }

  // GVD node centres in their region's colour; frontier nodes get a red ring.
  const std::unordered_set<int> frontier(s.frontiers.begin(), s.frontiers.end());
  for (std::size_t i = 0; i < s.gvd_nodes.size(); ++i) {
    const GvdNode& n = s.gvd_nodes[i];
    const cv::Point c = canvas.fixed(n.position);
    if (frontier.count(n.id)) {
      cv::circle(img, c, (node_r + 4) << kShift, bgrScalar(tc::kFrontier), 2, cv::LINE_AA, kShift);
      cv::circle(img, c, (node_r + 1) << kShift, bgrScalar(tc::kFrontier), cv::FILLED, cv::LINE_AA, kShift);
    } else {
      const int region = i < s.gvd_region.size() ? s.gvd_region[i] : -1;
      cv::circle(img, c, node_r << kShift, bgrScalar(regionColour(s, region)), cv::FILLED, cv::LINE_AA, kShift);
    }
  }
  // Topological centres: bigger, outlined.
  for (const topology::TopoNode& t : s.topo_nodes) {
    const cv::Point c = canvas.fixed(t.position);
    cv::circle(img, c, (topo_r + 2) << kShift, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(img, c, topo_r << kShift, bgrScalar(tc::kTopoNode), cv::FILLED, cv::LINE_AA, kShift);
  }
  if (s.robot) {
    const cv::Point c = canvas.fixed(*s.robot);
    const int r = topo_r + 1;
    cv::rectangle(img, c - cv::Point((r + 2) << kShift, (r + 2) << kShift),
                  c + cv::Point((r + 2) << kShift, (r + 2) << kShift), cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA,
                  kShift);
    cv::rectangle(img, c - cv::Point(r << kShift, r << kShift), c + cv::Point(r << kShift, r << kShift),
                  bgrScalar(tc::kRobot), cv::FILLED, cv::LINE_AA, kShift);
  }
}

// `img` with a legend strip under it: one swatch per element of `s`, with counts.
cv::Mat withLegend(const cv::Mat& img, const TopologySnapshot& s) {
  std::size_t n_kind[3] = {0, 0, 0};
  for (const topology::Edge& e : s.edges) ++n_kind[static_cast<int>(e.kind)];
  struct Item {
    std::string label;
    int shape;  // 0 thin circle, 1 dot, 2 big dot, 3 line, 4 ring, 5 square
    std::array<std::uint8_t, 3> colour;
    int thickness;
  };
  const std::vector<Item> items{
      {"GVD disk", 0, tc::kGvdDisk, 1},
      {"GVD node (" + std::to_string(s.gvd_nodes.size()) + ")", 1, tc::kGvdNode, 0},
      {"topological node (" + std::to_string(s.topo_nodes.size()) + ")", 2, tc::kTopoNode, 0},
      {"frontier node (" + std::to_string(s.frontiers.size()) + ")", 4, tc::kFrontier, 0},
      {"edge gvd (" + std::to_string(n_kind[static_cast<int>(topology::EdgeKind::Gvd)]) + ")", 3, tc::kEdgeGvd, 2},
      {"edge center (" + std::to_string(n_kind[static_cast<int>(topology::EdgeKind::Center)]) + ")", 3, tc::kEdgeCenter,
       1},
      {"edge A* (" + std::to_string(n_kind[static_cast<int>(topology::EdgeKind::AStar)]) + ")", 3, tc::kEdgeAStar, 3},
      {"robot", 5, tc::kRobot, 0},
  };
  const double font = 0.5;
  const int row_h = 24;
  const int swatch_w = 34;
  // Lay the items out in rows that fit the image width.
  std::vector<std::pair<int, int>> pos;  // top-left of each item
  int x = 10, rows = 1;
  for (const Item& it : items) {
    int base = 0;
    const int w = swatch_w + 6 + cv::getTextSize(it.label, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base).width + 18;
    if (x + w > img.cols && x > 10) {
      x = 10;
      ++rows;
    }
    pos.emplace_back(x, (rows - 1) * row_h);
    x += w;
  }
  const int legend_h = rows * row_h + 10;
  cv::Mat out(img.rows + legend_h, img.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  img.copyTo(out(cv::Rect(0, 0, img.cols, img.rows)));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    const cv::Point tl(pos[i].first, img.rows + 6 + pos[i].second);
    const cv::Point mid(tl.x + swatch_w / 2, tl.y + row_h / 2);
    const cv::Scalar col = bgrScalar(it.colour);
    switch (it.shape) {
      case 0:
        cv::circle(out, mid, 9, col, 1, cv::LINE_AA);
        break;
      case 1:
        cv::circle(out, mid, 3, col, cv::FILLED, cv::LINE_AA);
        break;
      case 2:
        cv::circle(out, mid, 8, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
        cv::circle(out, mid, 6, col, cv::FILLED, cv::LINE_AA);
        break;
      case 3:
        cv::line(out, {tl.x, mid.y}, {tl.x + swatch_w, mid.y}, col, it.thickness, cv::LINE_AA);
        break;
      case 4:
        cv::circle(out, mid, 8, col, 2, cv::LINE_AA);
        cv::circle(out, mid, 4, col, cv::FILLED, cv::LINE_AA);
        break;
      case 5:
        cv::rectangle(out, mid - cv::Point(7, 7), mid + cv::Point(7, 7), cv::Scalar(0, 0, 0), cv::FILLED);
        cv::rectangle(out, mid - cv::Point(5, 5), mid + cv::Point(5, 5), col, cv::FILLED);
        break;
      default:
        break;
    }
    cv::putText(out, it.label, {tl.x + swatch_w + 6, mid.y + 5}, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  return out;
}

cv::Mat render(const OccupancyGrid& map, const TopologySnapshot& s, const FigureOptions& opts) {
  // The map itself is what was explored: pass it as both layers so Free is drawn light.
  internal::MapCanvas canvas = internal::renderMapCanvas(map, map, opts, "renderTopologyFigure()");
  drawGraph(canvas, s);
  return withLegend(canvas.image, s);
}

}  // namespace

RgbImage renderTopologyFigure(const OccupancyGrid& map, const TopologySnapshot& snapshot, const FigureOptions& opts) {
  return internal::toRgbImage(render(map, snapshot, opts));
}

void writeTopologyPng(const std::string& path, const OccupancyGrid& map, const TopologySnapshot& snapshot,
                      const FigureOptions& opts) {
  internal::writePngAtomic(path, render(map, snapshot, opts), "writeTopologyPng()");
}

}  // namespace gvdtg::io
