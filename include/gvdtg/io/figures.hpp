// SPDX-License-Identifier: BSD-3-Clause
// The trajectory figure of an episode (like the paper's trajectory figures), as PNG.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg::io {

struct FigureOptions {
  int min_size_px = 800;   ///< the map is scaled up by a whole factor until its longer side reaches this [px], > 0
  int max_scale = 16;      ///< largest scale factor [px per cell], ≥ 1
  bool colour_bar = true;  ///< a time colour bar with labels under the map
  std::vector<Point2> boundary;  ///< the exploration boundary, outlined (empty = none) [m]
};

/// An 8-bit RGB raster, row 0 at the top, 3 bytes per pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  /// The pixel at column `u`, row `v` (from the top) as {r, g, b}.
  std::array<std::uint8_t, 3> at(int u, int v) const {
    const std::size_t i =
        (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Colours of the figure ({r, g, b}).
namespace figure_colours {
inline constexpr std::array<std::uint8_t, 3> kObstacle{45, 45, 45};           ///< ground truth Occupied
inline constexpr std::array<std::uint8_t, 3> kOutside{110, 110, 110};         ///< ground truth Unknown
inline constexpr std::array<std::uint8_t, 3> kUnexploredFree{175, 175, 175};  ///< free, never seen
inline constexpr std::array<std::uint8_t, 3> kExploredFree{238, 238, 238};    ///< free in the explored map
inline constexpr std::array<std::uint8_t, 3> kStart{0, 170, 0};               ///< dot at the start
inline constexpr std::array<std::uint8_t, 3> kEnd{220, 0, 0};                 ///< star at the end
inline constexpr std::array<std::uint8_t, 3> kBoundary{200, 0, 200};          ///< the exploration boundary
}  // namespace figure_colours

/// Renders the ground truth (grey shades, obstacles dark), the explored free space (lighter), the
/// trajectory coloured by time (turbo colour map, blue = start, red = end), a dot at the start and
/// a star at the end, and the exploration boundary when set. Map row 0 is drawn at the bottom.
/// `explored` may be empty (not drawn).
/// @throw InvalidMapError when `explored` is not empty and differs from `ground_truth` in geometry.
RgbImage renderTrajectoryFigure(const OccupancyGrid& ground_truth, const OccupancyGrid& explored,
                                const std::vector<sim::TrajectorySample>& trajectory, const FigureOptions& opts = {});

/// Renders and writes a PNG atomically. @throw IoError naming the path.
void writeTrajectoryPng(const std::string& path, const OccupancyGrid& ground_truth, const OccupancyGrid& explored,
                        const std::vector<sim::TrajectorySample>& trajectory, const FigureOptions& opts = {});

/// Encodes `image` as PNG and writes it atomically. @throw IoError naming the path.
void writePng(const std::string& path, const RgbImage& image);

}  // namespace gvdtg::io
