// SPDX-License-Identifier: BSD-3-Clause
// Faults a real robot meets, as seeded models the episode switches on (FaultParams,
// docs/simulator.md "Faults"): lost scans, short returns and glass; a map the planner sees only
// every few seconds; people walking about; doors that close and open; a pose estimate that drifts
// and is corrected now and then.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/lidar.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::sim {

/// One fault class (a bit of a FaultSet).
enum class Fault : unsigned { Dropouts = 1, SlowMaps = 2, Movers = 4, Doors = 8, PoseDrift = 16 };
using FaultSet = unsigned;

/// Every class, in the order the names list them.
inline constexpr FaultSet kAllFaults = 31;

/// Parses "a,b,..." or "all" ("" = none). @throw InvalidParamsError naming an unknown class and the known ones.
FaultSet parseFaults(const std::string& text);
/// The canonical comma list of `set` ("" for none).
std::string faultNames(FaultSet set);
inline bool hasFault(FaultSet set, Fault f) {
  return (set & static_cast<unsigned>(f)) != 0;
}

/// splitmix64 with its own uniform and exponential draws, so that a fault's random stream is the
/// same on every platform (std's distributions are not specified bit for bit).
class FaultRng {
 public:
  explicit FaultRng(std::uint64_t seed) : state_(seed) {}
  /// The stream of class `f` for run seed `seed`: independent of the other classes and the lidar noise.
  static FaultRng forFault(std::uint64_t seed, Fault f);
  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Exponential with the given mean (> 0).
  double exponential(double mean);
  /// Standard normal (Box-Muller on two uniform draws).
  double normal();

 private:
  std::uint64_t state_;
};

// ---- dropouts ----

/// When the scan stream stops and which beams return short. Losses last uniform (0,
/// dropout_max_s]; the gap after one is exponential of mean 1 / dropout_rate_hz but at least 1 s,
/// so two losses never merge.
class ScanDropouts {
 public:
  ScanDropouts(const FaultParams& p, std::uint64_t seed);
  /// Whether the scan due at time `t_s` is lost; `t_s` must not decrease between calls.
  bool lost(double t_s);
  /// Replaces beams, each with spurious_probability, by a return at uniform [range_min,
  /// spurious_max_range_m] when that is shorter than the beam's own reading. Returns how many.
  int addSpuriousReturns(Scan& scan);

 private:
  FaultParams p_;
  FaultRng rng_;
  double loss_start_ = 0.0;
  double loss_end_ = 0.0;
};

/// The glass cells (1) of `truth`: glass_panels stretches of glass_panel_length_m along wall
/// faces, each grown from a seeded Occupied cell next to a Free one along the face.
std::vector<std::uint8_t> placeGlass(const OccupancyGrid& truth, const FaultParams& p, std::uint64_t seed);

// ---- movers ----

/// People-sized disks walking at a seeded speed along grid paths between seeded free points,
/// pausing at each, blind to the robot.
class Crowd {
 public:
  /// Starts mover_count movers at free points at least mover_start_clear_m from `robot`, reachable
  /// by their disk on `truth` (none when there is no such point).
  Crowd(const OccupancyGrid& truth, const FaultParams& p, std::uint64_t seed, Point2 robot);
  /// Moves every mover by `dt_s`; a mover whose next position `blocked(position, radius)` (a door
  /// closed across its way) stops there and picks a new goal after a pause.
  void step(double dt_s, const std::function<bool(Point2, double)>& blocked);
  const std::vector<Disk>& disks() const { return disks_; }

 private:
  struct Walker {
    std::vector<Point2> path;
    std::size_t next = 0;
    double speed = 0.0;
    double pause_left = 0.0;
  };
  void newGoal(std::size_t i);
  std::vector<Point2> pathTo(Point2 from, CellIndex goal) const;
  bool randomCell(CellIndex& out, Point2 away_from, double clear_m);

  const OccupancyGrid& truth_;
  FaultParams p_;
  FaultRng rng_;
  std::vector<std::uint8_t> blocked_;  // the truth inflated by the mover radius
  std::vector<Disk> disks_;
  std::vector<Walker> walkers_;
};

/// How the robot disk of `radius_m`, moving from `from` to `to`, meets mover `d`: whether the
/// disk at `to` overlaps it, and whether the move heads towards its centre (a positive component
/// along from → centre). A contact counts only when both hold: a mover walking into a robot
/// standing or driving away is the mover's doing.
struct MoverTouch {
  bool overlaps = false;
  bool towards = false;
};
MoverTouch moverTouch(Point2 from, Point2 to, double radius_m, const Disk& d);

// ---- doors ----

/// A door as a segment across its opening, through the middle of the wall [m].
struct DoorSpan {
  Point2 a, b;
  bool operator==(const DoorSpan&) const = default;
};

/// The Free cells of `truth` a closed door fills: those the segment crosses, one or two cells
/// thick (two where it runs on a cell edge). Ascending indices.
std::vector<std::size_t> doorCells(const OccupancyGrid& truth, const DoorSpan& door);

/// Which doors close at times and when: door_share of them, seeded, alternate open and closed
/// intervals (exponential, door_mean_open_s, door_mean_closed_s), starting open. A closing waits
/// while the robot or a mover is within door_keep_clear_m of the door.
class DoorSchedule {
 public:
  /// `horizon_s`: a door counts as closing when its first closing falls within it.
  DoorSchedule(const OccupancyGrid& truth, const std::vector<DoorSpan>& doors, const FaultParams& p, std::uint64_t seed,
               double horizon_s);
  /// `truth` with every door that closes within the horizon closed: the map the coverage target is counted on.
  OccupancyGrid closedWorld(const OccupancyGrid& truth) const;
  /// Applies the changes due at `t_s` to `world` (door cells Occupied when closed, Free when open);
  /// a closing waits while a disk of `keep_clear` is within door_keep_clear_m of the door's
  /// cells. True when a cell changed.
  bool update(double t_s, OccupancyGrid& world, const std::vector<Disk>& keep_clear);
  int closings() const { return closings_; }
  std::size_t closingDoors() const { return doors_.size(); }
  /// The doors closed now.
  std::vector<DoorSpan> closedSpans() const;

 private:
  struct Door {
    DoorSpan span;
    std::vector<std::size_t> cells;
    Point2 centre;
    double half_length = 0.0;
    bool closed = false;
    double next_change = 0.0;
  };
  FaultParams p_;
  FaultRng rng_;
  std::vector<Door> doors_;  // only the doors that close within the horizon
  int closings_ = 0;
};

// ---- pose drift ----

/// The pose a robot believes it has, as a SLAM front end gives it: dead reckoning from the true
/// motion with noise that grows with the distance driven and the angle turned, a loop closure
/// every drift_correction_period_s that sets it back to the true pose, and rare jumps by
/// drift_jump_m / drift_jump_rad in a seeded direction between two closures.
class PoseDrift {
 public:
  PoseDrift(const FaultParams& p, std::uint64_t seed, const Pose2& start);
  /// Moves the estimate by the true motion `before` -> `after` (one step), with noise: forward
  /// drift_translation_m_per_sqrt_m · sqrt(d), sideways half that, heading
  /// drift_heading_rad_per_sqrt_m · sqrt(d) + drift_heading_rad_per_sqrt_rad · sqrt(|turn|).
  void move(const Pose2& before, const Pose2& after);
  /// Applies what is due at `t_s` (`t_s` must not decrease between calls): a jump, or a loop
  /// closure that sets the estimate to `truth`. True when a closure happened.
  bool update(double t_s, const Pose2& truth);
  const Pose2& estimate() const { return estimate_; }
  int corrections() const { return corrections_; }
  int jumps() const { return jumps_; }

 private:
  FaultParams p_;
  FaultRng rng_;
  Pose2 estimate_;
  double next_correction_ = 0.0;
  double next_jump_ = 0.0;
  int corrections_ = 0;
  int jumps_ = 0;
};

}  // namespace gvdtg::sim
