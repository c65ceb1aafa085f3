// SPDX-License-Identifier: BSD-3-Clause
// The pieces the map families are built from: an integer PRNG, a cell canvas that rooms and
// corridors are carved out of, door and clutter helpers, and the repairs that make a floor plan meet
// the guarantees. Integer geometry only, so the output does not depend on floating-point details.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/experiments/map_families.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::experiments::detail {

inline constexpr double kRes = 0.05;  // m/cell
inline constexpr int kBorder = 4;     // outer wall [cells]
inline constexpr int kWall = 3;       // inner wall [cells]
inline constexpr int kKeep = 12;      // clutter keeps this far from every obstacle [cells] (0.6 m)

/// splitmix64: small, fast and fully specified, so every platform draws the same numbers.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform integer in [lo, hi] (hi >= lo).
  int uniform(int lo, int hi);
  /// True with probability num/den.
  bool chance(int num, int den) { return uniform(0, den - 1) < num; }

 private:
  std::uint64_t state_;
};

/// Mixes a family name and a seed (and a sub-seed) into one PRNG seed.
std::uint64_t mixSeed(const std::string& tag, std::uint64_t seed, std::uint64_t sub);

/// A map under construction: 1 = occupied, 0 = free; row 0 is the bottom. Outside reads occupied.
class Canvas {
 public:
  Canvas() = default;
  Canvas(int w, int h, std::uint8_t fill)
      : w_(w), h_(h), c_(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}
  int width() const { return w_; }
  int height() const { return h_; }
  bool in(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_; }
  std::size_t idx(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x);
  }
  bool occ(int x, int y) const { return !in(x, y) || c_[idx(x, y)] != 0; }
  bool freeAt(int x, int y) const { return !occ(x, y); }
  void set(int x, int y, std::uint8_t v) {
    if (in(x, y)) c_[idx(x, y)] = v;
  }
  /// Sets [x0, x1) × [y0, y1), clipped to the canvas.
  void fill(int x0, int y0, int x1, int y1, std::uint8_t v);
  void carve(const CellRect& r) { fill(r.x0, r.y0, r.x1, r.y1, 0); }
  void block(const CellRect& r) { fill(r.x0, r.y0, r.x1, r.y1, 1); }
  /// Occupies the cells whose centre is within r cells of cell (cx, cy)'s centre.
  void disk(int cx, int cy, int r);
  /// True when every cell of r grown by `margin` is free.
  bool allFree(const CellRect& r, int margin) const;
  /// Occupies the outer `kBorder` cells.
  void border();
  const std::vector<std::uint8_t>& data() const { return c_; }
  std::vector<std::uint8_t>& data() { return c_; }

 private:
  int w_ = 0, h_ = 0;
  std::vector<std::uint8_t> c_;
};

/// A door in cell coordinates: the opening [span0, span1) along the wall, through the wall cells
/// [across0, across1). `vertical` = the wall runs along y (the opening spans rows).
struct CellDoor {
  bool vertical = false;
  int across0 = 0, across1 = 0, span0 = 0, span1 = 0;
  int room_a = -1, room_b = -1;
};

struct PlanRoom {
  std::string kind;
  CellRect rect;
};

struct FloorPlan {
  Canvas c;
  std::vector<PlanRoom> rooms;
  std::vector<CellDoor> doors;
  CellIndex start_hint;
  double start_yaw = 0.0;
  int roomAt(int x, int y) const;                           ///< index of the room whose rect holds the cell, else -1
  int addRoom(const std::string& kind, const CellRect& r);  ///< carves r and labels it; returns its id
};

/// A floor plan of a random size, side in [min_m, max_m] metres, all occupied.
FloorPlan newPlan(Rng& rng, int min_w_m, int max_w_m, int min_h_m, int max_h_m);
/// The free interior of a floor plan: inside the border.
CellRect interior(const FloorPlan& d);

/// Carves a door `width` cells wide through the wall [across0, across0 + thick) between the two
/// free sides, somewhere in [span_lo, span_hi), where both sides are free over the door and two
/// cells beyond it; labels it with the rooms found on both sides. False when no place fits.
bool carveDoor(FloorPlan& d, Rng& rng, bool vertical, int across0, int thick, int span_lo, int span_hi, int width);

/// Boxes and round pillars of side [min_side, max_side] cells at random in `area`, each keeping
/// `keep` cells from every occupied cell, so they narrow passages but never below `keep`.
/// Returns how many were placed.
int clutter(Canvas& c, Rng& rng, const CellRect& area, int attempts, int min_side, int max_side, int keep);

/// Removes diagonal-only gaps (occupies one cell of each free corner-only pair).
void fixDiagonals(Canvas& c);
/// Thickens 1-cell walls to two cells.
void thickenWalls(Canvas& c);
/// 4-connected labels of free cells (-1 occupied); `count` receives the number of components.
std::vector<int> freeComponents(const Canvas& c, int* count);
/// Occupies every free cell outside the 4-connected component of `keep`.
void keepComponent(Canvas& c, CellIndex keep);
/// 1 where a disk of radius_m centred on the cell touches an occupied cell.
std::vector<std::uint8_t> blockedMask(const Canvas& c, double radius_m);
/// 1 for every centre a disk of radius_m reaches from `start` (4-connected, never touching an
/// occupied cell).
std::vector<std::uint8_t> reachCentres(const Canvas& c, CellIndex start, double radius_m);
/// 1 for every cell the disk of radius_m covers from a centre 4-connected to `start` in the free
/// part of blockedMask(c, radius_m). Empty start (blocked) gives all zeros.
std::vector<std::uint8_t> diskReach(const Canvas& c, CellIndex start, double radius_m);
/// The free cell nearest `hint` whose clearance is >= clearance_m; {-1, -1} if none.
CellIndex findStart(const Canvas& c, CellIndex hint, double clearance_m);
/// Distance [m] from the centre of cell p to the nearest occupied cell's square, looking `window`
/// cells around p: at most window * kRes.
double clearance(const Canvas& c, CellIndex p, int window);
/// Labels the 4-connected blobs of free cells a 0.25 m disk from `start` does not cover (-1
/// elsewhere); `sizes` receives each blob's cell count.
std::vector<int> unreachedBlobs(const Canvas& c, CellIndex start, std::vector<int>* sizes);
/// Fills the free regions a 0.25 m disk from `start` cannot reach (except corner blobs of at
/// most `max_blob` cells), then re-fixes diagonals and thin walls; repeats until nothing changes.
void fillUnreachable(Canvas& c, CellIndex start, int max_blob);

OccupancyGrid toGrid(const Canvas& c);
Canvas fromGrid(const OccupancyGrid& g);

/// The family builders (each fills a FloorPlan of its own size).
FloorPlan buildOffice(Rng& rng);
FloorPlan buildApartment(Rng& rng);
FloorPlan buildHall(Rng& rng, bool dense);
FloorPlan buildWarehouse(Rng& rng);
FloorPlan buildMaze(Rng& rng);
FloorPlan buildCave(Rng& rng);
FloorPlan buildPartitioned(Rng& rng);
FloorPlan buildMixed(Rng& rng);

/// Region builders the families share: each works inside `area` of an all-occupied canvas.
/// Offices: rows of rooms off horizontal corridors joined by vertical ones; returns the corridors.
std::vector<CellRect> officeWing(FloorPlan& d, Rng& rng, const CellRect& area);
void mazeBlock(FloorPlan& d, Rng& rng, const CellRect& area, int pitch);
void hallBlock(FloorPlan& d, Rng& rng, const CellRect& area, int attempts, int keep);

/// Turns a finished floor plan into a map: repairs, start, labels. Throws Error when a check fails.
GeneratedMap finishPlan(FloorPlan d, const std::string& family, const std::string& name);

/// Recomputes the labels' areas, centres and samples and drops rooms left without free cells.
void relabel(GeneratedMap& m);

/// A labelled door in cells: the line through the wall's middle and the opening [s0, s1) along it.
struct DoorCells {
  bool vertical = false;  ///< the wall runs along y: line is a column, the span rows
  int line = 0, s0 = 0, s1 = 0;
  bool free(const OccupancyGrid& g, int across, int along) const {
    return vertical ? g.isFree(across, along) : g.isFree(along, across);
  }
};
DoorCells doorCells(const OccupancyGrid& g, const Door& d);

/// Converts floor plan doors to labelled doors.
Door toDoor(const CellDoor& d);

}  // namespace gvdtg::experiments::detail
