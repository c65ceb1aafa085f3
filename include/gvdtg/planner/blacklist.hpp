// SPDX-License-Identifier: BSD-3-Clause
// Places the robot failed to reach, with why and when, and the rule that lets the planner try them
// again once the map around them has changed enough.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::planner {

/// When a blacklisted place is tried again. An entry is retried once at least `retry_min_cells`
/// cells within `retry_radius_m` of it changed state since it was blacklisted (summed over cycles,
/// so the map has to change there, not flicker once) and `retry_backoff_s · 2^k` seconds passed
/// since it was blacklisted, where k counts its earlier retries; after `max_retries` retries it
/// stays. An entry that failed because its path ran into Occupied cells (attachBlock(): a person
/// standing in a corridor, a door that closed) is also retried as soon as none of those cells is
/// Occupied any more, however far from the entry they are: the cause is gone, and waiting for
/// changes near the entry would leave every target behind the obstacle blacklisted.
/// Independently, the planner's last check before it ends `stuck` may retry each entry once
/// more when the raw map shows it reachable (Blacklist::recheck()).
struct BlacklistParams {
  double radius_m = 0.5;          ///< points this close to an entry are blacklisted [m], >= 0
  double retry_radius_m = 1.0;    ///< changed cells this close to an entry count towards its retry [m], >= 0
  int retry_min_cells = 20;       ///< changed cells needed for a retry, >= 1
  double retry_backoff_s = 20.0;  ///< wait before the first retry, doubled for each later one [s], >= 0
  int max_retries = 3;            ///< retries from map changes; 0 = an entry stays for the run, >= 0
  void validate(const char* section) const;
};

/// One blacklisted place.
struct BlacklistEntry {
  Point2 at;
  double since_s = 0.0;            ///< planner time it was (last) blacklisted [s]
  std::string reason;              ///< what the driver or the planner said
  int retries = 0;                 ///< times it was lifted by map changes
  int changed_cells = 0;           ///< cells changed within retry_radius_m since since_s
  bool active = true;              ///< false while it is being retried
  bool rechecked = false;          ///< the final check before `stuck` has retried it
  std::vector<Point2> blocked_by;  ///< centres of the Occupied cells its path ran into [m]
};

/// One line on `e` for users: "blacklisted at T s: reason", its retries, what blocked its path,
/// whether the final check re-checked it.
std::string describe(const BlacklistEntry& e);

/// Centres [m] of the Occupied cells of `map` that a disk of `radius_m` moved along `path`
/// overlaps, except those the disk overlaps at the path's start (under the robot): what blocked
/// the path. At most `max_cells` of them, the first along the path.
std::vector<Point2> cellsBlockingPath(const OccupancyGrid& map, const std::vector<Point2>& path, double radius_m,
                                      std::size_t max_cells = 64);

class Blacklist {
 public:
  explicit Blacklist(BlacklistParams params = {});

  /// Blacklists `p` at time `t` for `reason`. A retried (inactive) entry within radius_m is
  /// blacklisted again, keeping its retry count, so the back-off grows for a place that keeps failing.
  void add(Point2 p, double t, std::string reason);
  /// Whether an active entry lies within radius_m of `p`.
  bool contains(Point2 p) const;
  /// The active entry nearest to `p` within radius_m, or nullptr.
  const BlacklistEntry* find(Point2 p) const;
  /// Records that the active entry within radius_m of `p` failed because `cells` (centres, from
  /// cellsBlockingPath()) blocked its path; false when there is no such entry or no cell.
  bool attachBlock(Point2 p, std::vector<Point2> cells);
  /// Counts the changed cells near each active entry and lifts those whose retry is due at `t`,
  /// and those whose blocking cells are all clear in `map` (within max_retries).
  /// Returns the number lifted.
  int onMapChange(const OccupancyGrid& map, const MapDelta& delta, double t);
  /// The final check before `stuck`: lifts every active entry within radius_m of `p` that this
  /// check has not lifted before. Returns the number lifted.
  int recheck(Point2 p);
  /// Positions of the active entries.
  std::vector<Point2> active() const;
  /// Positions of the active entries the final check may not lift again.
  std::vector<Point2> rechecked() const;
  const std::vector<BlacklistEntry>& entries() const { return entries_; }
  const BlacklistParams& params() const { return params_; }

 private:
  /// Index of the nearest entry of that state within radius_m, entries_.size() when none.
  std::size_t nearest(Point2 p, bool active) const;
  BlacklistParams params_;
  std::vector<BlacklistEntry> entries_;
};

}  // namespace gvdtg::planner
