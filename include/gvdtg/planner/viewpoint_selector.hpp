// SPDX-License-Identifier: BSD-3-Clause
// The paper's viewpoint cost (eq. viewpoint_selection) and real-time target switching with
// hysteresis and a blacklist whose entries are retried when the map near them changes.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/planner/blacklist.hpp"
#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::planner {

/// The cost terms of a GVD-TG candidate target (paper eq. viewpoint_selection); its debug output
/// carries them as DebugCandidate terms.
struct TargetCost {
  Point2 target;
  bool direct = false;   ///< straight collision-free line from the robot
  double d_t = 0.0;      ///< Euclidean distance when direct [m]
  double t = 0.0;        ///< topological path length (incl. D_e) otherwise [m]
  int n = 0;             ///< topological nodes on the path
  double d_e = 0.0;      ///< end node → target [m]
  double theta_t = 0.0;  ///< heading change [rad], in [0, pi]
  double tour_m = 0.0;   ///< extension: onward tour from this target through the other candidates [m], 0 when off
  double total = 0.0;    ///< C (+ tour_weight · tour_m when the tour ordering is on)
  int node_id = -1;      ///< GVD node of the frontier
  friend bool operator==(const TargetCost&, const TargetCost&) = default;
};

/// The debug form of `c`: the terms under the names of the paper (D_t when direct, else T, N, D_e;
/// theta_t; tour when the tour ordering added one).
DebugCandidate debugCandidate(const TargetCost& c);

enum class Selection {
  CostFunction,  ///< the paper's cost
  Nearest,       ///< path length only (ablation: "nearest-target")
};

struct ViewpointParams {
  double alpha = 1.0;  // >= 0
  double beta = 1.0;   // >= 0; a term of the topological cost
  Selection selection = Selection::CostFunction;
  /// Extension beyond the paper: the first target is the one minimising C + tour_weight·(length
  /// of a short open tour from it through every other candidate, nearest neighbour + 2-opt over
  /// graph distances), so the robot clears a pocket on its way instead of coming back for it.
  bool tour = true;
  double tour_weight = 1.0;      // >= 0
  int tour_max_candidates = 40;  // >= 2
  /// Deferred pockets (extension beyond the paper; 0 = off, the paper's choice) [m²], >= 0: a
  /// candidate whose stand point sees less than this much Unknown (GvdtgPlanner::visibleUnknown())
  /// and lies farther than pocket_grab_m from the robot is a pocket. While any other candidate
  /// exists, pockets stay out of the onward tour and rank behind every other candidate, so the
  /// leftover shadows behind boxes do not outbid the doors to unexplored rooms. Default 4 from the
  /// sweep over S2 + S4 × seeds 1-40 (docs/planner.md, deferred pockets).
  double pocket_gain_m2 = 4.0;
  double pocket_range_m = 3.5;  // > 0; plus r_max for an open-space frontier node
  double pocket_grab_m = 1.0;   // >= 0; a straight-line distance
  /// Extension: the first turn, θ_t at omega_max_radps, costed as the distance driven in that
  /// time at v_max_mps, times this (>= 0; 0 = the paper's cost): a target behind the robot costs
  /// about π m more than one ahead, the 10.5 s a reversal takes at 0.3 rad/s. Default 1 from the
  /// dev suite sweep (docs/planner.md, switching in seconds).
  double turn_weight = 1.0;
  bool switching = true;       // off: keep a target until reached
  double switch_margin = 0.5;  // in [0, 1): switch when a candidate costs < (1 − margin)·current
  /// ... and when it saves at least this many seconds, estimated as the route and the onward tour
  /// at v_max_mps plus the first turn at omega_max_radps (>= 0; 0 = no such floor, the paper's
  /// rule): near a target its own cost, and with it the margin, shrinks to nothing, and two
  /// targets a second apart then take turns, the robot turning back and forth between them.
  /// Default 20 from the dev suite sweep (docs/planner.md, switching in seconds).
  double switch_min_s = 20.0;
  /// The robot's limits for those estimates; not params-file keys: GvdtgPlanner copies them from
  /// ExplorerParams.
  double v_max_mps = 0.3;
  double omega_max_radps = 0.3;
  double same_target_m = 0.6;
  int max_failures = 2;  // >= 1
  /// The blacklist and its retry rule (BlacklistParams, which documents each field).
  double blacklist_radius_m = 0.5;
  double retry_radius_m = 1.0;
  int retry_min_cells = 20;
  double retry_backoff_s = 20.0;
  int max_retries = 3;
  BlacklistParams blacklistParams() const {
    return {blacklist_radius_m, retry_radius_m, retry_min_cells, retry_backoff_s, max_retries};
  }
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("alpha", alpha, "weight of heading (direct) / node count (topological) terms");
    v.field("beta", beta, "weight of the heading term on D_e");
    v.choice("selection", selection, {{"cost", Selection::CostFunction}, {"nearest", Selection::Nearest}});
    v.field("tour", tour,
            "extension: first target minimises C + tour_weight * onward tour through the other candidates");
    v.field("tour_weight", tour_weight, "weight of the onward tour length");
    v.field("tour_max_candidates", tour_max_candidates, "only the cheapest this many candidates (by C) enter the tour");
    v.field("pocket_gain_m2", pocket_gain_m2,
            "> 0: stand points seeing less Unknown than this are pockets, deferred [m2]");
    v.field("pocket_range_m", pocket_range_m, "ray length of that visibility count [m]");
    v.field("pocket_grab_m", pocket_grab_m, "a pocket this close to the robot is not deferred [m]");
    v.field("turn_weight", turn_weight, "extension: + this * (first turn time) * v_max, in metres");
    v.field("switching", switching, "re-evaluate and switch targets every tick");
    v.field("switch_margin", switch_margin, "switch only when cheaper by this fraction");
    v.field("switch_min_s", switch_min_s, "... and by at least this many seconds (estimated) [s]");
    v.field("same_target_m", same_target_m, "a candidate this close continues the current target [m]");
    v.field("max_failures", max_failures, "failures before a target is blacklisted");
    v.field("blacklist_radius_m", blacklist_radius_m, "blacklist radius [m]");
    v.field("retry_radius_m", retry_radius_m, "map changes this close to a blacklist entry count for its retry [m]");
    v.field("retry_min_cells", retry_min_cells, "an entry is retried after this many changed cells ...");
    v.field("retry_backoff_s", retry_backoff_s, "... and this long after it was blacklisted, doubled per retry [s]");
    v.field("max_retries", max_retries, "retries of an entry after map changes (0: blacklisted for the run)");
  }
};

/// The time `c` takes, estimated for the switching floor: its route (D_t, or T) and its onward
/// tour at p.v_max_mps, its first heading change at p.omega_max_radps [s].
double estimatedSeconds(const TargetCost& c, const ViewpointParams& p);

/// Heading change [rad, in [0, π]] from `robot`'s yaw to the direction of `toward`.
double headingChange(const Pose2& robot, Point2 toward);

/// Length of an open tour starting at each candidate and visiting all the others, for a
/// symmetric n × n distance matrix `d` (row-major): nearest neighbour, then 2-opt moves that keep
/// the start. A heuristic (not the optimum); result[i] = the tour length starting at i [m].
std::vector<double> onwardTourLengths(const std::vector<double>& d, std::size_t n);

/// Length of the open path visiting `tour` (indices into the n × n matrix `d`) in order [m].
double openTourLength(const std::vector<double>& d, std::size_t n, const std::vector<std::size_t>& tour);

/// The orders behind onwardTourLengths(): result[i] starts at i and lists every index once.
std::vector<std::vector<std::size_t>> onwardTourOrders(const std::vector<double>& d, std::size_t n);

/// Fills `c.total` from its terms: direct → D_t + α·θ_t·D_t; otherwise T + α·N·T + β·θ_t·D_e;
/// plus turn_weight·θ_t·v_max_mps/omega_max_radps. With Selection::Nearest, total = D_t or T.
void evaluateCost(TargetCost& c, const ViewpointParams& p);

class ViewpointSelector {
 public:
  /// How many of the current target's last tour terms the switching test takes the smallest of.
  static constexpr std::size_t kTourMemory = 10;
  explicit ViewpointSelector(ViewpointParams params = {});

  /// Chooses among costed, reachable candidates (their `total` filled by evaluateCost). Skips
  /// blacklisted ones; keeps the current target unless it vanished or a candidate is cheaper by
  /// the margin (of the current target's C, its tour term excluded). The current target's tour
  /// term counts at the smallest value it had over its last kTourMemory choices. Returns the
  /// index into `candidates`, or nullopt when none is eligible.
  std::optional<std::size_t> choose(const std::vector<TargetCost>& candidates);

  /// The driver could not reach `goal` at time `t` [s] because of `reason`. After max_failures
  /// reports it is blacklisted.
  void reportFailure(Point2 goal, double t, const std::string& reason);
  /// Blacklists immediately (e.g. no path at all).
  void blacklist(Point2 p, double t, std::string reason);
  /// Retries blacklist entries whose map changed enough (Blacklist::onMapChange()).
  void onMapChange(const OccupancyGrid& map, const MapDelta& delta, double t);
  bool isBlacklisted(Point2 p) const { return blacklist_.contains(p); }
  std::vector<Point2> blacklisted() const { return blacklist_.active(); }
  Blacklist& blacklistEntries() { return blacklist_; }
  const Blacklist& blacklistEntries() const { return blacklist_; }

  std::optional<Point2> current() const { return current_; }
  void clearCurrent() { current_.reset(); }
  const ViewpointParams& params() const { return params_; }

 private:
  struct Failure {
    Point2 at;
    int count;
  };
  ViewpointParams params_;
  std::optional<Point2> current_;
  std::deque<double> current_tours_;  // the current target's tour_m, newest last
  Blacklist blacklist_;
  std::vector<Failure> failures_;
};

}  // namespace gvdtg::planner
