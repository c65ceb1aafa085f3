// SPDX-License-Identifier: BSD-3-Clause
// Generated benchmark worlds: parametric map families (offices, apartments, halls, warehouses,
// mazes, caves, partitioned and mixed floors) drawn from a seed, and SLAM-style edits of them
// (speckle, ragged walls, stray pillars, ray leaks, narrowed doors), so a planner is judged on
// worlds nobody tuned it for. Every map is built from integer cell geometry and an own integer
// PRNG, so the same (family, seed) gives the same cells on every machine.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::experiments {

/// An opening in a wall: the segment across the opening through the middle of the wall [m],
/// its clear width [m] and the rooms on either side (-1 = corridor, hall or open space).
struct Door {
  Point2 a, b;
  double width_m = 0.0;
  int room_a = -1;
  int room_b = -1;
};

/// A room of the ground truth: a few of its free cells, its bounding box, a free cell near its
/// middle and its free area.
struct Room {
  int id = 0;
  std::string kind;                     ///< "office", "bedroom", "chamber", "hall", ...
  std::vector<CellIndex> cells_sample;  ///< up to 9 free cells spread over the room
  Point2 centre;                        ///< a free cell centre near the middle [m]
  double area_m2 = 0.0;                 ///< free cells inside bbox [m²]
  CellRect bbox;                        ///< the room's interior [cells]
};

struct GeneratedMap {
  std::string family, name;  ///< name e.g. "office-s3", a variant "office-s3-speckle"
  OccupancyGrid grid;        ///< Free / Occupied only, 0.05 m cells, closed border
  Pose2 start;               ///< free, clearance >= 0.5 m
  std::vector<Room> rooms;
  std::vector<Door> doors;
  double free_area_m2 = 0.0;      ///< free area reachable from the start by a 0.105 m disk
  double time_limit_s = 0.0;      ///< a generous exploration time limit for the map [s]
  std::string variant = "clean";  ///< variantName() of the SLAM edits applied
};

/// The families, in a fixed order.
std::vector<std::string> familyNames();

/// One map of `family` drawn from `seed`. Deterministic across machines.
/// @throw InvalidParamsError naming the family and the known names for an unknown family.
GeneratedMap generateMap(const std::string& family, std::uint64_t seed);

/// SLAM-style edits. All applies every edit at once.
enum class SlamVariant { Clean, Speckle, Ragged, Pillars, Leaks, NarrowDoors, All };

/// Every variant in order, Clean first.
std::vector<SlamVariant> allVariants();
/// "clean", "speckle", "ragged", "pillars", "leaks", "narrow-doors", "slam".
std::string variantName(SlamVariant v);
/// @throw InvalidParamsError naming the value and the known names.
SlamVariant parseVariant(const std::string& name);

/// `clean` edited as a SLAM map might look. Keeps >= 90 % of the clean reachable free area (a
/// draw that does not is replaced by the next sub-seed), the start, the closed border, one free
/// component and door clear widths >= 0.55 m; only thin slits the robot cannot use are added.
/// @throw InvalidParamsError if `clean` is empty or its start is not free.
GeneratedMap applyVariant(const GeneratedMap& clean, SlamVariant v, std::uint64_t seed);

/// Hex FNV-1a 64 over width, height, resolution, origin and the cells (16 lowercase hex digits).
std::string contentHash(const OccupancyGrid& g);

/// The rooms and doors as JSON: {"family", "name", "variant", "hash", "start", "free_area_m2", ...,
/// "rooms": [...], "doors": [...]}.
std::string labelsJson(const GeneratedMap& m);

/// Writes `<dir>/<name>.yaml` + `.pgm` (map_server, with the start and time limit) and
/// `<dir>/<name>.labels.json`. @throw IoError naming the path.
void saveGeneratedMap(const GeneratedMap& m, const std::string& dir);

/// What checkMap() holds a map to.
struct MapChecks {
  bool wall_thickness = true;     ///< no 1-cell walls (speckle maps waive it)
  bool reach_025 = true;          ///< every free region reachable by a 0.25 m disk (clean maps)
  double min_door_width_m = 0.6;  ///< least clear width of every labelled door
  double min_side_m = 20.0;       ///< least width and height of the map [m]
  double max_side_m = 40.0;       ///< greatest width and height of the map [m]
};

/// The guarantees a generated map must meet: Free/Occupied only, closed border, one 4-connected
/// free component, no diagonal-only gaps, start free with clearance >= 0.5 m, sides within
/// [min_side_m, max_side_m] and the checks selected in `checks`. Returns one line per violation
/// (empty = all hold).
std::vector<std::string> checkMap(const GeneratedMap& m, const MapChecks& checks = {});

/// Free area [m²] covered by a disk of `radius_m` moving from `start` without touching an
/// occupied cell (the disk's footprint cells over its reachable centres).
double reachableFreeArea(const OccupancyGrid& g, Point2 start, double radius_m);

/// The clear width [m] of a door as it is in `g`: the least free run through the door's middle,
/// measured along the door on its line and the lines one cell to either side.
double doorClearWidth(const OccupancyGrid& g, const Door& d);

}  // namespace gvdtg::experiments
