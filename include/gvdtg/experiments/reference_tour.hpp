// SPDX-License-Identifier: BSD-3-Clause
// The known-map reference: with the whole ground truth known, a small set of viewpoints whose
// 360° lidar scans see the coverage target (greedy set cover), and a tour from the start through
// them (nearest neighbour + 2-opt over grid path distances). A reference, not a proven optimum.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::experiments {

/// Parameters of the known-map reference.
struct ReferenceTourParams {
  double spacing_m = 0.25;  ///< candidate viewpoint lattice spacing [m], > 0
  /// The lattice is made coarser (whole cells) until the start's component holds at most this
  /// many candidates, > 0: each costs a 360° scan, and a floor of 20 000 m² holds 340 000 at 0.25 m.
  std::size_t max_candidates = 40000;
  /// Grid path distances between viewpoints are searched up to this far [m], > 0; a pair farther
  /// apart gets max(this, octile distance), a lower bound. The tour's driven legs are exact.
  double exact_leg_m = 30.0;
  int threads = 1;  ///< threads for the scans and the distance searches, >= 1 (the result does not depend on it)
  double coverage_target =
      0.95;  ///< stop the set cover once this fraction of the reachable free cells is seen, in (0, 1]
  double robot_radius_m = 0.105;  ///< robot disk radius [m], > 0 (coverage set and footprint)
  double clearance_m = 0.05;      ///< extra clearance beyond the radius of the tour's grid paths [m], ≥ 0
  double range_min_m = 0.12;      ///< lidar readings below this are dropped [m], ≥ 0
  double range_max_m = 3.5;       ///< lidar range [m], > range_min
  double angular_step_rad = 0.017453292519943295;  ///< beam spacing of the 360° scan [rad], in (0, π] (1°)
  double v_max_mps = 0.3;                          ///< forward speed for the tour time [m/s], > 0
  double omega_max_radps = 0.3;                    ///< turn rate for the tour time [rad/s], > 0
  bool count_start_scan = true;                    ///< the scan taken at the start counts as seen before any viewpoint
  void validate() const;
};

/// The cells (sorted row-major indices into the grid) of `counted` that a noise-free 360° scan from `p`
/// marks Free: every cell a beam passes through before its first blocking cell, up to the range.
/// A beam whose return is closer than range_min marks nothing (as the simulator drops it).
std::vector<std::uint32_t> visibleCells(const OccupancyGrid& ground_truth, Point2 p,
                                        const std::vector<std::uint8_t>& counted, const ReferenceTourParams& params);

/// Greedy set cover: repeatedly picks the set adding the most not-yet-covered elements (ties: the
/// lowest index) until `target_count` elements are covered or no set adds anything. `covered` is
/// the initial coverage (1 = already covered, size = universe) and is updated. Returns the picks.
std::vector<std::size_t> greedySetCover(const std::vector<std::vector<std::uint32_t>>& sets,
                                        std::vector<std::uint8_t>& covered, std::size_t target_count);

/// The same greedy set cover over `set_count` sets produced on demand by `set_of(i)` (duplicate-free
/// element indices, any order), so the sets need not all be held at once. Same picks.
using SetOf = std::function<std::vector<std::uint32_t>(std::size_t)>;
std::vector<std::size_t> greedySetCover(std::size_t set_count, const SetOf& set_of, std::vector<std::uint8_t>& covered,
                                        std::size_t target_count);

/// The same with the sets' gains over the initial `covered` given (`gains[i]` for set i, e.g.
/// computed in parallel): same picks.
std::vector<std::size_t> greedySetCover(const std::vector<std::size_t>& gains, const SetOf& set_of,
                                        std::vector<std::uint8_t>& covered, std::size_t target_count);

/// Open tour from vertex 0 over every vertex by nearest neighbour (ties: the lowest index) on the
/// symmetric distance matrix `d` (n×n row-major). Returns the order, starting with 0.
std::vector<std::size_t> nearestNeighbourTour(const std::vector<double>& d, std::size_t n);

/// Improves an open tour (first vertex fixed, free end) by 2-opt segment reversals until no
/// reversal shortens it by more than 1e-9. Never lengthens the tour.
void twoOpt(const std::vector<double>& d, std::size_t n, std::vector<std::size_t>& tour);

/// Length of an open tour on `d`.
double tourLength(const std::vector<double>& d, std::size_t n, const std::vector<std::size_t>& tour);

struct ReferenceTour {
  std::vector<Point2> viewpoints;   ///< chosen viewpoints in tour order (start excluded)
  std::vector<Point2> polyline;     ///< the driven tour: start, shortcut grid paths, each viewpoint
  std::size_t candidates = 0;       ///< candidate viewpoints considered
  double spacing_m = 0.0;           ///< the lattice spacing used (see max_candidates) [m]
  std::size_t estimated_pairs = 0;  ///< viewpoint pairs farther apart than exact_leg_m (estimated distance)
  std::size_t reachable_cells = 0;  ///< size of the coverage universe (reachableFreeCells)
  double coverage = 0.0;            ///< fraction of the universe seen by the start (if counted) and the viewpoints
  double grid_length_m = 0.0;       ///< tour length over 8-connected grid path distances [m]
  double tour_length_m = 0.0;       ///< length of `polyline` [m] (shortcut grid paths, ≤ grid_length)
  double turn_rad = 0.0;            ///< sum of |heading change| at the polyline vertices, from the start yaw [rad]
  double tour_time_s = 0.0;         ///< tour_length / v_max + turn / ω_max [s]
};

/// The known-map reference from `start` (see the file comment). Candidates: lattice cells (every
/// `spacing`) in the start's component of the map inflated by radius + clearance (Unknown blocks).
/// @throw InvalidParamsError when params are invalid, the start lies outside the map or the
///        inflated start cell is blocked.
ReferenceTour computeReferenceTour(const OccupancyGrid& ground_truth, const Pose2& start,
                                   const ReferenceTourParams& params = {});

}  // namespace gvdtg::experiments
