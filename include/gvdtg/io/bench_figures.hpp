// SPDX-License-Identifier: BSD-3-Clause
// Benchmark figures: coverage against time (one panel per map, one line per planner with its
// spread shaded) and the maps × planners grid of trajectory panels.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/io/figures.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg::io {

using CoverageCurve = std::vector<std::pair<double, double>>;  ///< (t [s], coverage in [0, 1]), t ascending

/// Several runs' coverage on a common time grid.
struct CoverageBand {
  std::vector<double> t;     ///< 0, step, 2·step, … up to t_end (t_end included)
  std::vector<double> mean;  ///< mean over the curves at t
  std::vector<double> min;   ///< smallest value at t
  std::vector<double> max;   ///< largest value at t
};

/// Resamples every curve at t = 0, step, …, t_end: a curve's value at t is that of its last sample
/// at or before t (its first sample's value before it starts; after its end it keeps its last
/// value: the run stopped there). Empty curves are skipped; no curve → empty band.
/// @throw InvalidParamsError for step_s ≤ 0 or t_end_s < 0.
CoverageBand coverageBand(const std::vector<CoverageCurve>& curves, double t_end_s, double step_s = 1.0);

/// One planner's line in a panel.
struct CoverageSeries {
  std::string planner;
  std::vector<CoverageCurve> curves;  ///< one per run
};

/// One map's panel.
struct CoveragePanel {
  std::string map;
  double time_limit_s = 0.0;  ///< the time axis ends here [s] (at the longest curve when larger)
  std::vector<CoverageSeries> series;
};

/// Panels side by side (up to 4 per row), coverage 0–100 % against time; each planner gets one
/// colour (same colour across panels), its mean drawn as a line over the min–max band shaded.
RgbImage renderCoverageFigure(const std::vector<CoveragePanel>& panels);

/// A planner's time ratios to the best baseline, one per map (any order).
struct RatioSeries {
  std::string planner;
  std::vector<double> ratios;
};

/// The per-map time ratios of each planner, sorted ascending, on a log axis, with the parity line
/// (1) and the win line (0.97); `title` above. Ratios <= 0 are left out.
RgbImage renderRatioFigure(const std::vector<RatioSeries>& series, const std::string& title);

/// One panel of the trajectory grid; `ground_truth` null = blank panel.
struct TrajectoryCell {
  const OccupancyGrid* ground_truth = nullptr;
  std::vector<sim::TrajectorySample> trajectory;
};

/// A grid of renderTrajectoryFigure() panels (no colour bars): row r = `row_labels[r]` (maps),
/// column c = `col_labels[c]` (planners), labels drawn left and on top; `title` above all. Each
/// panel is scaled to fit `panel_px` × `panel_px`. @throw InvalidParamsError when `cells` does not
/// have rows × columns entries or panel_px < 32.
RgbImage renderTrajectoryGrid(const std::vector<std::string>& row_labels, const std::vector<std::string>& col_labels,
                              const std::vector<std::vector<TrajectoryCell>>& cells, const std::string& title,
                              int panel_px = 360);

}  // namespace gvdtg::io
