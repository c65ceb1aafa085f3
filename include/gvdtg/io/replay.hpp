// SPDX-License-Identifier: BSD-3-Clause
// The replay file of an exploration episode (docs/replay.md): one JSON line per planning cycle
// holding what changed since the previous cycle (map cells, and every named circle and polyline
// layer of the planner's DebugLayers) and what the planner answered (frontiers, target with its
// cost terms, runners-up, path, stage times), between a header line and an end line (trajectory,
// coverage curve, outcome).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/planner/exploration_planner.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg::io {

inline constexpr int kReplayVersion = 3;
/// The older version parseReplay() still reads (its three fixed layers become named layers).
inline constexpr int kReplayVersionCompat = 2;

/// The header line: what was explored, by whom, on which grid.
struct ReplayInfo {
  std::string map;      ///< map name
  std::string planner;  ///< planner name
  std::uint64_t seed = 0;
  int width = 0, height = 0;  ///< grid size [cells]
  double resolution = 0.0;    ///< [m/cell]
  Point2 origin{};            ///< world position of cell (0, 0)'s corner [m]
  Pose2 start{};
  double time_limit_s = 0.0;
  double coverage_target = 0.0;
  std::vector<Point2> boundary;  ///< the exploration boundary [m]; empty = none (header key omitted)
  friend bool operator==(const ReplayInfo&, const ReplayInfo&) = default;
};

/// `length` consecutive cells (row-major index, from `index`) that all became `state`.
struct CellRun {
  std::size_t index = 0;
  std::size_t length = 0;
  CellState state = CellState::Unknown;
  friend bool operator==(const CellRun&, const CellRun&) = default;
};

/// A polyline of a polyline layer as the replay names it: an id given by the recorder (the same
/// polyline keeps its id from cycle to cycle within its layer) and the points.
struct ReplayPolyline {
  int id = -1;
  std::vector<Point2> points;
  friend bool operator==(const ReplayPolyline&, const ReplayPolyline&) = default;
};

/// What changed in one named layer since the previous cycle: ids gone (applied first), then
/// entries new or moved (a moved entry is removed and added again).
template <typename T>
struct ReplayLayerDelta {
  std::string name;
  std::vector<T> added;
  std::vector<int> removed;
  friend bool operator==(const ReplayLayerDelta&, const ReplayLayerDelta&) = default;
};

/// One planning cycle. Map and graph layers are deltas against the previous cycle (the first
/// cycle's are against an all-Unknown map and empty layers); the other fields are complete.
/// Values are rounded as written (docs/replay.md), so a read replay equals the recorded one.
struct ReplayCycle {
  int index = 0;     ///< 0, 1, 2, …
  double t_s = 0.0;  ///< simulated time [s]
  Pose2 pose{};
  double coverage = 0.0;
  double plan_ms = 0.0;                                  ///< wall-clock duration of plan() [ms]
  std::vector<std::pair<std::string, double>> stage_ms;  ///< per planning stage [ms], may be empty
  PlanStatus status = PlanStatus::Goal;
  std::string reason;
  std::vector<CellRun> map_runs;  ///< changed cells, ascending index, non-overlapping
  /// The circle layers that changed (circles by id), one entry per name; an unchanged layer has
  /// none. Present layers in the planner's order, then the layers it no longer has.
  std::vector<ReplayLayerDelta<DebugCircle>> circles;
  /// The polyline layers that changed (polylines by recorder id), as `circles`.
  std::vector<ReplayLayerDelta<ReplayPolyline>> polylines;
  std::vector<Point2> frontiers;
  std::vector<Point2> blacklisted;
  Point2 goal{};  ///< meaningful when status is Goal
  std::vector<Point2> path;
  std::optional<DebugCandidate> chosen;
  std::vector<DebugCandidate> runners_up;
  std::vector<DebugCandidate> dropped;  ///< DebugLayers::dropped: candidates dropped before costing, with why
  std::vector<sim::Disk> movers;        ///< faults `movers`: the people at the cycle (the planner does not know them)
  std::vector<sim::DoorSpan> closed_doors;  ///< faults `doors`: the doors closed at the cycle
  /// The change of the circle layer `name`, or nullptr when it did not change this cycle.
  const ReplayLayerDelta<DebugCircle>* circleDelta(std::string_view name) const;
  /// The change of the polyline layer `name`, or nullptr when it did not change this cycle.
  const ReplayLayerDelta<ReplayPolyline>* polylineDelta(std::string_view name) const;
  friend bool operator==(const ReplayCycle&, const ReplayCycle&) = default;
};

/// The end line: outcome, the whole trajectory (exploration then return) and the coverage curve.
struct ReplayEnd {
  std::string end_reason;
  bool success = false;
  double coverage = 0.0;
  double exploration_time_s = 0.0;
  double distance_m = 0.0;
  std::vector<sim::TrajectorySample> trajectory;
  std::vector<std::pair<double, double>> coverage_curve;  ///< (t [s], coverage)
  friend bool operator==(const ReplayEnd&, const ReplayEnd&) = default;
};

struct Replay {
  ReplayInfo info;
  std::vector<ReplayCycle> cycles;
  ReplayEnd end;
  friend bool operator==(const Replay&, const Replay&) = default;
};

/// Builds a Replay while an episode runs: give it every PlanCycle (runEpisode's observer), then
/// the final metrics. It keeps the previous cycle's map and layers to compute the deltas. A layer
/// name the planner gives twice is recorded once, from its first layer (as DebugLayers finds it).
class ReplayRecorder {
 public:
  /// `info` gives the grid; every map passed to addCycle() must have that size.
  explicit ReplayRecorder(ReplayInfo info);
  /// @throw InvalidParamsError when the map's size differs from the header's.
  void addCycle(const sim::PlanCycle& cycle);
  /// Fills the end line from the episode's metrics.
  void finish(const sim::Metrics& metrics);
  const Replay& replay() const { return replay_; }

 private:
  Replay replay_;
  /// The polylines of one layer in the previous cycle: rounded polyline → id, and the next id.
  struct PolylineIds {
    std::map<std::vector<std::int64_t>, int> ids;
    int next_id = 0;
  };
  std::vector<CellState> map_;                                              ///< the map of the previous cycle
  std::map<std::string, std::map<int, DebugCircle>, std::less<>> circles_;  ///< by layer name, id
  std::map<std::string, PolylineIds, std::less<>> polylines_;               ///< by layer name
};

/// The replay as JSON lines (header, cycles, end), each line ending in '\n'.
std::string replayText(const Replay& replay);

/// Parses replayText(). `source` names the text in errors.
/// @throw IoError "<source> line N: …" on malformed JSON, a missing or mistyped key, a wrong
/// format/version, or cycle deltas outside the grid. Reads versions kReplayVersion and
/// kReplayVersionCompat (whose "gvd", "topo" and "edges" become the layers "gvd_nodes",
/// "topo_nodes" and "edges").
Replay parseReplay(std::string_view text, const std::string& source = "replay");

/// Writes replayText() to `path` atomically. @throw IoError naming the path.
void writeReplay(const std::string& path, const Replay& replay);

/// Reads and parses a replay file. @throw IoError naming the path (and line).
Replay readReplay(const std::string& path);

/// The map and layers at a cycle, rebuilt by applying the cycles from the first in order.
class ReplayState {
 public:
  using Circles = std::map<int, DebugCircle>;            ///< by id
  using Polylines = std::map<int, std::vector<Point2>>;  ///< by recorder id
  explicit ReplayState(const ReplayInfo& info);
  /// Applies one cycle's deltas. @throw IoError when a run leaves the grid.
  void apply(const ReplayCycle& cycle);
  const OccupancyGrid& map() const { return map_; }
  /// Every circle layer seen so far, by name (a layer emptied since stays, empty).
  const std::map<std::string, Circles, std::less<>>& circles() const { return circles_; }
  const std::map<std::string, Polylines, std::less<>>& polylines() const { return polylines_; }
  /// The circle layer `name`; empty when there is none.
  const Circles& circleLayer(std::string_view name) const;
  /// The polyline layer `name`; empty when there is none.
  const Polylines& polylineLayer(std::string_view name) const;

 private:
  OccupancyGrid map_;
  std::map<std::string, Circles, std::less<>> circles_;
  std::map<std::string, Polylines, std::less<>> polylines_;
};

}  // namespace gvdtg::io
