// SPDX-License-Identifier: BSD-3-Clause
// A simulated 2D lidar: exact ray casting on the ground truth plus seeded Gaussian range noise.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::sim {

/// Distance [m] from `origin` along direction `angle_rad` to the first ground-truth blocking cell
/// (see blocksGroundTruth), found by an exact sub-cell grid traversal (Amanatides & Woo 1987).
/// Returns `max_range_m` when nothing blocks within it, and 0 if the origin cell itself blocks.
double castRay(const OccupancyGrid& ground_truth, Point2 origin, double angle_rad, double max_range_m);

/// A disk a beam can hit besides the ground truth (a mover).
struct Disk {
  Point2 c;
  double r = 0.0;
  bool operator==(const Disk&) const = default;
};

/// What a scan sees besides the ground truth's cells: moving disks, and glass cells that return
/// nothing to a beam arriving more obliquely than `glass_min_incidence_rad` off their face's normal.
struct ScanExtras {
  const std::vector<Disk>* disks = nullptr;
  const std::vector<std::uint8_t>* glass = nullptr;  ///< per cell of the ground truth, 1 = glass
  double glass_min_incidence_rad = 0.0;
};

/// castRay() with `extras`: the nearest of the first blocking cell and the disks. A beam whose
/// first blocking cell is glass met obliquely returns nothing (`max_range_m`, *no_return set).
double castRay(const OccupancyGrid& ground_truth, Point2 origin, double angle_rad, double max_range_m,
               const ScanExtras& extras, bool* no_return);

/// One sweep. Beam i points at `pose.yaw + angle_min + i·angle_step`.
struct Scan {
  Pose2 pose;                     ///< sensor pose (the robot centre)
  double angle_min = 0.0;         ///< first beam, relative to pose.yaw [rad]
  double angle_step = 0.0;        ///< [rad]
  double range_min = 0.0;         ///< [m]
  double range_max = 0.0;         ///< [m]
  std::vector<float> ranges;      ///< measured range [m]; NaN when below range_min (dropped)
  std::vector<std::uint8_t> hit;  ///< 1 = the beam returned from an obstacle, 0 = max range (no return)
  std::size_t size() const { return ranges.size(); }
  double beamAngle(std::size_t i) const { return pose.yaw + angle_min + static_cast<double>(i) * angle_step; }
};

class Lidar {
 public:
  /// @throw InvalidParamsError when `params` is invalid.
  Lidar(const LidarParams& params, std::uint64_t seed);
  /// Number of beams per scan: ⌊fov/step⌋ + 1, or ⌊2π/step⌋ when the field of view is a full circle.
  std::size_t beamCount() const { return beams_; }
  /// Casts every beam from `pose` on `ground_truth`; advances the noise generator.
  Scan scan(const OccupancyGrid& ground_truth, const Pose2& pose);
  /// The same with what `extras` adds; the noise stream advances exactly as scan()'s.
  Scan scan(const OccupancyGrid& ground_truth, const Pose2& pose, const ScanExtras& extras);

 private:
  LidarParams params_;
  std::size_t beams_ = 0;
  double angle_min_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace gvdtg::sim
