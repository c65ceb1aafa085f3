// SPDX-License-Identifier: BSD-3-Clause
// Shared drawing helpers of the io figures (trajectory, topology): the map raster scaled up by a
// whole factor, world → pixel conversion, colour conversion and atomic PNG writing. Private to io.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "gvdtg/io/figures.hpp"

namespace gvdtg::io::internal {

inline cv::Vec3b bgr(const std::array<std::uint8_t, 3>& c) {
  return {c[2], c[1], c[0]};
}
inline cv::Scalar bgrScalar(const std::array<std::uint8_t, 3>& c) {
  return {double(c[2]), double(c[1]), double(c[0])};
}

/// Sub-pixel precision (bits) used by the drawing calls with a `shift` argument.
inline constexpr int kShift = 4;

/// The map drawn cell by cell, scaled up, with the world → pixel mapping of that raster.
struct MapCanvas {
  cv::Mat image;  ///< BGR, map row 0 at the bottom
  int scale = 1;  ///< pixels per cell
  int height_cells = 0;
  double resolution = 0.05;
  Point2 origin;
  /// Pixel position (floating) of a world point.
  cv::Point2d toPx(Point2 p) const {
    return {(p.x - origin.x) / resolution * scale, height_cells * scale - (p.y - origin.y) / resolution * scale};
  }
  /// Fixed-point pixel position for drawing calls with shift = kShift.
  cv::Point fixed(Point2 p) const { return fixedPx(toPx(p)); }
  static cv::Point fixedPx(cv::Point2d q) {
    return {static_cast<int>(std::lround(q.x * (1 << kShift))), static_cast<int>(std::lround(q.y * (1 << kShift)))};
  }
  /// A length in metres as pixels.
  double metresToPx(double m) const { return m / resolution * scale; }
};

/// Draws `ground_truth` (Occupied dark, Unknown mid grey, Free light grey, or lighter where
/// `explored` is Free; `explored` may be empty) at the scale chosen from `opts`.
/// @throw InvalidMapError when the map is empty or `explored` differs in geometry.
MapCanvas renderMapCanvas(const OccupancyGrid& ground_truth, const OccupancyGrid& explored, const FigureOptions& opts,
                          const char* who);

/// Encodes `img` (BGR) as PNG and writes it atomically. @throw IoError naming the path.
void writePngAtomic(const std::string& path, const cv::Mat& img, const char* who);

/// `img` (BGR) as an RgbImage.
RgbImage toRgbImage(const cv::Mat& img);

}  // namespace gvdtg::io::internal
