// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/figures.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"
#include "io/internal/figure_canvas.hpp"

namespace gvdtg::io {

namespace internal {

MapCanvas renderMapCanvas(const OccupancyGrid& gt, const OccupancyGrid& explored, const FigureOptions& opts,
                          const char* who) {
  if (!explored.empty() && !explored.sameGeometry(gt)) {
    throw InvalidMapError(std::string(who) + ": the explored map's geometry differs from the ground truth's");
  }
  const int w = gt.width();
  const int h = gt.height();
  if (w == 0 || h == 0) throw InvalidMapError(std::string(who) + ": the map is empty");
  const int longer = std::max(w, h);
  MapCanvas canvas;
  canvas.scale = std::clamp((std::max(opts.min_size_px, 1) + longer - 1) / longer, 1, std::max(opts.max_scale, 1));
  canvas.height_cells = h;
  canvas.resolution = gt.resolution();
  canvas.origin = gt.origin();
  cv::Mat cells(h, w, CV_8UC3);
  namespace fc = figure_colours;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::array<std::uint8_t, 3> c = fc::kOutside;
      switch (gt(x, y)) {
        case CellState::Occupied:
          c = fc::kObstacle;
          break;
        case CellState::Unknown:
          c = fc::kOutside;
          break;
        case CellState::Free:
          c = !explored.empty() && explored(x, y) == CellState::Free ? fc::kExploredFree : fc::kUnexploredFree;
          break;
      }
      cells.at<cv::Vec3b>(h - 1 - y, x) = bgr(c);  // map row 0 at the bottom
    }
  }
  cv::resize(cells, canvas.image, cv::Size(w * canvas.scale, h * canvas.scale), 0, 0, cv::INTER_NEAREST);
  return canvas;
}

void writePngAtomic(const std::string& path, const cv::Mat& img, const char* who) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", img, png)) throw IoError(std::string(who) + ": PNG encoding failed for '" + path + "'");
  writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

RgbImage toRgbImage(const cv::Mat& img) {
  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  RgbImage out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return out;
}

}  // namespace internal

namespace {

using internal::bgrScalar;
using internal::kShift;
namespace fc = figure_colours;

// The turbo colour map as 256 BGR entries.
cv::Mat turboLut() {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat lut;
  cv::applyColorMap(ramp, lut, cv::COLORMAP_TURBO);
  return lut;
}

std::vector<cv::Point> starPolygon(cv::Point2d c, double r_outer) {
  std::vector<cv::Point> pts;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 == 0 ? r_outer : 0.45 * r_outer;
    const double a = -M_PI / 2 + i * M_PI / 5;  // first tip up
    pts.emplace_back(static_cast<int>(std::lround(c.x + r * std::cos(a))),
                     static_cast<int>(std::lround(c.y + r * std::sin(a))));
  }
  return pts;
}

cv::Mat render(const OccupancyGrid& gt, const OccupancyGrid& explored, const std::vector<sim::TrajectorySample>& traj,
               const FigureOptions& opts) {
  internal::MapCanvas canvas = internal::renderMapCanvas(gt, explored, opts, "renderTrajectoryFigure()");
  cv::Mat& map_img = canvas.image;
  const int scale = canvas.scale;
  auto toPx = [&](double x, double y) { return canvas.toPx({x, y}); };
  const cv::Mat lut = turboLut();
  const double t0 = traj.empty() ? 0.0 : traj.front().t;
  const double t1 = traj.empty() ? 0.0 : traj.back().t;
  auto colourAt = [&](double t) {
    const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
    const cv::Vec3b c = lut.at<cv::Vec3b>(0, std::clamp(static_cast<int>(f * 255.0 + 0.5), 0, 255));
    return cv::Scalar(c[0], c[1], c[2]);
  };
  const int thickness = std::max(2, scale / 2);
  auto fixed = [](cv::Point2d p) { return internal::MapCanvas::fixedPx(p); };
  if (opts.boundary.size() >= 3) {
    std::vector<cv::Point> outline;
    for (const Point2& v : opts.boundary) outline.push_back(fixed(toPx(v.x, v.y)));
    cv::polylines(map_img, std::vector<std::vector<cv::Point>>{outline}, true, bgrScalar(fc::kBoundary), thickness,
                  cv::LINE_AA, kShift);
  }
  for (std::size_t i = 1; i < traj.size(); ++i) {
    const cv::Point2d a = toPx(traj[i - 1].x, traj[i - 1].y);
    const cv::Point2d b = toPx(traj[i].x, traj[i].y);
    cv::line(map_img, fixed(a), fixed(b), colourAt(traj[i].t), thickness, cv::LINE_AA, kShift);
  }
  if (!traj.empty()) {
    const int marker = std::max(6, 3 * scale);
    const cv::Point2d e = toPx(traj.back().x, traj.back().y);
    const std::vector<std::vector<cv::Point>> outline{starPolygon(e, 2.0 * marker + 3)};
    const std::vector<std::vector<cv::Point>> star{starPolygon(e, 2.0 * marker)};
    cv::fillPoly(map_img, outline, cv::Scalar(0, 0, 0), cv::LINE_AA);
    cv::fillPoly(map_img, star, bgrScalar(fc::kEnd), cv::LINE_AA);
    const cv::Point2d s = toPx(traj.front().x, traj.front().y);
    cv::circle(map_img, fixed(s), (marker + 2) << kShift, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(map_img, fixed(s), marker << kShift, bgrScalar(fc::kStart), cv::FILLED, cv::LINE_AA, kShift);
  }
  if (!opts.colour_bar) return map_img;

  // Colour bar: the time ramp with its end labels, under the map.
  const int bar_h = 44;
  cv::Mat out(map_img.rows + bar_h, map_img.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  map_img.copyTo(out(cv::Rect(0, 0, map_img.cols, map_img.rows)));
  const int margin = 60;
  const int bar_w = std::max(10, out.cols - 2 * margin);
  for (int u = 0; u < bar_w; ++u) {
    const int idx = std::clamp(u * 255 / std::max(1, bar_w - 1), 0, 255);
    cv::line(out, {margin + u, map_img.rows + 8}, {margin + u, map_img.rows + 22},
             cv::Scalar(lut.at<cv::Vec3b>(0, idx)), 1);
  }
  char label[64];
  std::snprintf(label, sizeof label, "t = %.0f s", t0);
  cv::putText(out, label, {4, map_img.rows + 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(label, sizeof label, "%.0f s", t1);
  int base = 0;
  const cv::Size sz = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
  cv::putText(out, label, {out.cols - sz.width - 4, map_img.rows + 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return out;
}

}  // namespace

RgbImage renderTrajectoryFigure(const OccupancyGrid& ground_truth, const OccupancyGrid& explored,
                                const std::vector<sim::TrajectorySample>& trajectory, const FigureOptions& opts) {
  return internal::toRgbImage(render(ground_truth, explored, trajectory, opts));
}

void writeTrajectoryPng(const std::string& path, const OccupancyGrid& ground_truth, const OccupancyGrid& explored,
                        const std::vector<sim::TrajectorySample>& trajectory, const FigureOptions& opts) {
  internal::writePngAtomic(path, render(ground_truth, explored, trajectory, opts), "writeTrajectoryPng()");
}

void writePng(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    throw IoError("writePng(): image of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                  " px with " + std::to_string(image.rgb.size()) + " bytes is malformed, for '" + path + "'");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr_img;
  cv::cvtColor(rgb, bgr_img, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr_img, png)) throw IoError("writePng(): PNG encoding failed for '" + path + "'");
  writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace gvdtg::io
