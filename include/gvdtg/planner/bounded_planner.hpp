// SPDX-License-Identifier: BSD-3-Clause
// An exploration boundary around any planner (frontier_exploration's polygon, for every planner).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::planner {

/// The params-file section `boundary`.
struct BoundaryParams {
  /// The polygon to explore, vertices in order in the map frame [m]; empty = no boundary.
  std::vector<Point2> polygon;
  /// @throw InvalidParamsError unless empty or a polygon (validatePolygon()).
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("polygon", polygon, "explore only inside [[x, y], ...] (map frame) [m]; [] = everywhere");
  }
};

/// Explores only inside a polygon. The wrapped planner is handed the map with every Unknown cell
/// whose centre lies outside the polygon read as Occupied: no frontier touches them, so nothing
/// outside is a target, and no path is planned through them. Cells outside that the lidar has
/// seen keep their state (the robot may drive through explored space beyond the outline), and
/// when no frontier is left inside the planner answers Done. The masked copy is kept and updated
/// in the request's changed rectangle only, so the cost per call is that of the change.
class BoundedPlanner final : public ExplorationPlanner {
 public:
  /// @throw InvalidParamsError when `inner` is null or `polygon` is not empty and not a polygon.
  BoundedPlanner(std::unique_ptr<ExplorationPlanner> inner, std::vector<Point2> polygon);
  Plan plan(const PlanRequest& request) override;
  std::string_view name() const override { return inner_->name(); }
  void reportFailure(Point2 goal, const std::string& reason) override { inner_->reportFailure(goal, reason); }
  void reset() override;
  ReanchorResult reanchor(const MapFrame& from, const MapFrame& to) override;
  /// Replaces the polygon (empty = none) from the next plan() on; the wrapped planner keeps its
  /// state and sees the cells whose masking changed as a change.
  /// @throw InvalidParamsError as the constructor.
  void setPolygon(std::vector<Point2> polygon);
  const std::vector<Point2>& polygon() const { return polygon_; }

 private:
  std::unique_ptr<ExplorationPlanner> inner_;
  std::vector<Point2> polygon_;
  std::vector<std::uint8_t> inside_;  // polygonCells() of masked_'s frame; empty = not yet made
  OccupancyGrid masked_;
  bool full_ = true;  // the next plan() gives no changed rectangle (first call, new frame or polygon)
};

}  // namespace gvdtg::planner
