// SPDX-License-Identifier: BSD-3-Clause
// Log-odds occupancy mapping of lidar scans into the explored map the planner sees.
#pragma once

#include <cstddef>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/lidar.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::sim {

/// A cell whose trinary state changed.
struct CellChange {
  std::size_t index = 0;
  CellState before = CellState::Unknown;
  CellState after = CellState::Unknown;
};

/// Keeps a log-odds value per cell and the trinary map derived from it: a never-observed cell is
/// Unknown, an observed one Occupied when its log-odds exceed the threshold, else Free. Each beam
/// marks the cells it crosses as misses and, if it returned, the hit cell as a hit. Only beams are
/// traced: the gaps between diverging beams at long range stay Unknown, as on a real robot.
class LogOddsMapper {
 public:
  /// An all-Unknown map of the given geometry. @throw InvalidParamsError when `params` is invalid.
  LogOddsMapper(int width, int height, double resolution_m, Point2 origin, const MapperParams& params);
  /// Integrates one scan; returns the cells whose trinary state changed, ascending by index.
  std::vector<CellChange> integrate(const Scan& scan);
  /// Moves the cells of `block` (clipped to the map) by (dx, dy) cells, log-odds and state
  /// together, as a SLAM loop closure moves a part of its map; the cells the block leaves become
  /// Unknown (never observed), the cells it lands on take its values. Returns the cells whose
  /// state changed, ascending by index; they are in the changed box too.
  std::vector<CellChange> shiftBlock(const CellRect& block, int dx, int dy);
  /// Takes over the log-odds and states of `other` (same geometry), as a SLAM back end re-renders
  /// its map from corrected poses after a loop closure. Returns the cells whose state changed,
  /// ascending by index; they are in the changed box too. @throw InvalidParamsError on another geometry.
  std::vector<CellChange> assign(const LogOddsMapper& other);
  /// The trinary explored map.
  const OccupancyGrid& map() const { return map_; }
  /// Log-odds of a cell (0 if never observed).
  float logOdds(int x, int y) const { return logodds_[map_.index(x, y)]; }
  /// Bounding rectangle of the cells whose trinary state changed since the last call; resets it.
  CellRect takeChangedBox();
  /// The same rectangle without resetting it.
  CellRect changedBox() const { return changed_box_; }

 private:
  MapperParams params_;
  OccupancyGrid map_;
  std::vector<float> logodds_;
  std::vector<std::uint32_t> touched_stamp_;  // per scan: 2·scan_id = missed, 2·scan_id+1 = hit
  std::uint32_t scan_id_ = 0;
  std::vector<std::size_t> touched_;
  CellRect changed_box_;
};

}  // namespace gvdtg::sim
