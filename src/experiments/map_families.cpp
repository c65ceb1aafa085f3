// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/map_families.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>

#include "experiments/internal/map_canvas.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"

namespace gvdtg::experiments {

using namespace detail;

namespace {

struct Family {
  const char* name;
  std::function<FloorPlan(Rng&)> build;
};

const std::vector<Family>& families() {
  static const std::vector<Family> f{
      {"office", buildOffice},
      {"apartment", buildApartment},
      {"hall-sparse", [](Rng& r) { return buildHall(r, false); }},
      {"hall-dense", [](Rng& r) { return buildHall(r, true); }},
      {"warehouse", buildWarehouse},
      {"maze", buildMaze},
      {"cave", buildCave},
      {"partitioned", buildPartitioned},
      {"mixed", buildMixed},
  };
  return f;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Nearest free cell of r to each target (ties: the lowest row, then column), or {-1, -1}.
std::vector<CellIndex> nearestFree(const OccupancyGrid& g, const CellRect& r, const std::vector<CellIndex>& targets) {
  std::vector<CellIndex> best(targets.size(), CellIndex{-1, -1});
  std::vector<long long> best_d(targets.size(), -1);
  const CellRect b = r.intersected(g.bounds());
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      if (g(x, y) != CellState::Free) continue;
      for (std::size_t k = 0; k < targets.size(); ++k) {
        const long long dx = x - targets[k].x, dy = y - targets[k].y, dd = dx * dx + dy * dy;
        if (best_d[k] < 0 || dd < best_d[k]) best_d[k] = dd, best[k] = {x, y};
      }
    }
  return best;
}

}  // namespace

namespace detail {

Door toDoor(const CellDoor& d) {
  const double mid = 0.5 * (d.across0 + d.across1) * kRes, lo = d.span0 * kRes, hi = d.span1 * kRes;
  Door out;
  out.a = d.vertical ? Point2{mid, lo} : Point2{lo, mid};
  out.b = d.vertical ? Point2{mid, hi} : Point2{hi, mid};
  out.width_m = (d.span1 - d.span0) * kRes;
  out.room_a = d.room_a;
  out.room_b = d.room_b;
  return out;
}

void relabel(GeneratedMap& m) {
  std::vector<Room> kept;
  for (Room& r : m.rooms) {
    const CellRect b = r.bbox.intersected(m.grid.bounds());
    std::size_t n = 0;
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) n += m.grid(x, y) == CellState::Free ? 1 : 0;
    if (n == 0) continue;
    r.area_m2 = static_cast<double>(n) * kRes * kRes;
    std::vector<CellIndex> targets{{(b.x0 + b.x1) / 2, (b.y0 + b.y1) / 2}};
    for (int j = 1; j <= 3; ++j)
      for (int i = 1; i <= 3; ++i)
        targets.push_back({b.x0 + b.width() * (2 * i - 1) / 6, b.y0 + b.height() * (2 * j - 1) / 6});
    const std::vector<CellIndex> near = nearestFree(m.grid, b, targets);
    r.centre = m.grid.cellToWorld(near[0]);
    r.cells_sample.clear();
    for (std::size_t k = 1; k < near.size(); ++k)
      if (std::find(r.cells_sample.begin(), r.cells_sample.end(), near[k]) == r.cells_sample.end())
        r.cells_sample.push_back(near[k]);
    kept.push_back(r);
  }
  m.rooms = kept;
  const auto known = [&](int id) {
    for (const Room& r : m.rooms)
      if (r.id == id) return id;
    return -1;
  };
  std::vector<Door> doors;
  for (Door d : m.doors) {
    d.width_m = doorClearWidth(m.grid, d);
    if (d.width_m <= 0.0) continue;  // the floor plan's repairs closed it
    d.room_a = known(d.room_a);
    d.room_b = known(d.room_b);
    doors.push_back(d);
  }
  m.doors = doors;
}

GeneratedMap finishPlan(FloorPlan d, const std::string& family, const std::string& name) {
  Canvas& c = d.c;
  c.border();
  thickenWalls(c);
  fixDiagonals(c);
  CellIndex s = findStart(c, d.start_hint, 0.6);
  if (s.x < 0) s = findStart(c, d.start_hint, 0.5);
  if (s.x < 0) throw Error(name + ": no free cell with 0.5 m clearance for the start");
  keepComponent(c, s);
  fixDiagonals(c);
  fillUnreachable(c, s, 40);
  GeneratedMap m;
  m.family = family;
  m.name = name;
  m.grid = toGrid(c);
  const Point2 p = m.grid.cellToWorld(s);
  m.start = {p.x, p.y, d.start_yaw};
  for (std::size_t i = 0; i < d.rooms.size(); ++i)
    m.rooms.push_back({static_cast<int>(i), d.rooms[i].kind, {}, {}, 0.0, d.rooms[i].rect});
  for (const CellDoor& dd : d.doors) m.doors.push_back(toDoor(dd));
  relabel(m);
  m.free_area_m2 = reachableFreeArea(m.grid, m.start.position(), 0.105);
  // Generous: the default planner needs up to about 3.5 s per m² on room-heavy SLAM variants.
  m.time_limit_s = 50.0 * std::ceil((300.0 + 4.0 * m.free_area_m2) / 50.0);
  const std::vector<std::string> bad = checkMap(m);
  if (!bad.empty()) throw Error(bad.front());
  return m;
}

}  // namespace detail

std::vector<std::string> familyNames() {
  std::vector<std::string> v;
  for (const Family& f : families()) v.emplace_back(f.name);
  return v;
}

GeneratedMap generateMap(const std::string& family, std::uint64_t seed) {
  const Family* fam = nullptr;
  for (const Family& f : families())
    if (family == f.name) fam = &f;
  if (fam == nullptr) {
    throw InvalidParamsError("generateMap: unknown family '" + family + "' (seed " + std::to_string(seed) +
                             "); known: " + joined(familyNames()));
  }
  const std::string name = family + "-s" + std::to_string(seed);
  std::string why;
  // A draw that fails a guarantee or leaves too little of the floor free is replaced by the next
  // sub-seed: deterministic, and rare.
  for (std::uint64_t sub = 0; sub < 8; ++sub) {
    Rng rng(mixSeed(family, seed, sub));
    try {
      GeneratedMap m = finishPlan(fam->build(rng), family, name);
      const double floor_m2 = (m.grid.width() - 2 * kBorder) * (m.grid.height() - 2 * kBorder) * kRes * kRes;
      if (m.free_area_m2 >= 0.25 * floor_m2) return m;
      why = name + ": only " + std::to_string(m.free_area_m2) + " m^2 reachable";
    } catch (const InvalidParamsError&) {
      throw;
    } catch (const Error& e) {
      why = e.what();
    }
  }
  throw Error("generateMap: family '" + family + "' seed " + std::to_string(seed) + " failed every draw: " + why);
}

std::vector<SlamVariant> allVariants() {
  return {SlamVariant::Clean, SlamVariant::Speckle,     SlamVariant::Ragged, SlamVariant::Pillars,
          SlamVariant::Leaks, SlamVariant::NarrowDoors, SlamVariant::All};
}

std::string variantName(SlamVariant v) {
  static const std::array<const char*, 7> names{"clean", "speckle",      "ragged", "pillars",
                                                "leaks", "narrow-doors", "slam"};
  return names.at(static_cast<std::size_t>(v));
}

SlamVariant parseVariant(const std::string& name) {
  std::vector<std::string> known;
  for (const SlamVariant v : allVariants()) {
    if (variantName(v) == name) return v;
    known.push_back(variantName(v));
  }
  throw InvalidParamsError("parseVariant: unknown variant '" + name + "'; known: " + joined(known));
}

std::string contentHash(const OccupancyGrid& g) {
  std::uint64_t h = 1469598103934665603ull;
  const auto byte = [&h](std::uint8_t b) { h = (h ^ b) * 1099511628211ull; };
  const auto word = [&](std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) byte(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  const auto real = [&](double d) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    word(bits, 8);
  };
  word(static_cast<std::uint32_t>(g.width()), 4);
  word(static_cast<std::uint32_t>(g.height()), 4);
  real(g.resolution());
  real(g.origin().x);
  real(g.origin().y);
  for (const CellState s : g.data()) byte(static_cast<std::uint8_t>(s));
  static const char* hex = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 0; i < 16; ++i) out[static_cast<std::size_t>(15 - i)] = hex[(h >> (4 * i)) & 0xF];
  return out;
}

std::string labelsJson(const GeneratedMap& m) {
  using J = nlohmann::ordered_json;
  J rooms = J::array(), doors = J::array();
  for (const Room& r : m.rooms) {
    J cells = J::array();
    for (const CellIndex& c : r.cells_sample) cells.push_back({c.x, c.y});
    rooms.push_back({{"id", r.id},
                     {"kind", r.kind},
                     {"bbox", {r.bbox.x0, r.bbox.y0, r.bbox.x1, r.bbox.y1}},
                     {"centre", {r.centre.x, r.centre.y}},
                     {"area_m2", r.area_m2},
                     {"cells_sample", cells}});
  }
  for (const Door& d : m.doors)
    doors.push_back({{"a", {d.a.x, d.a.y}},
                     {"b", {d.b.x, d.b.y}},
                     {"width_m", d.width_m},
                     {"room_a", d.room_a},
                     {"room_b", d.room_b}});
  J j{{"family", m.family},
      {"name", m.name},
      {"variant", m.variant},
      {"hash", contentHash(m.grid)},
      {"size_cells", {m.grid.width(), m.grid.height()}},
      {"resolution", m.grid.resolution()},
      {"start", {m.start.x, m.start.y, m.start.yaw}},
      {"free_area_m2", m.free_area_m2},
      {"time_limit_s", m.time_limit_s},
      {"rooms", rooms},
      {"doors", doors}};
  return j.dump(2) + "\n";
}

void saveGeneratedMap(const GeneratedMap& m, const std::string& dir) {
  io::MapMetadata meta;
  meta.start = m.start;
  meta.time_limit_s = m.time_limit_s;
  io::saveMap(m.grid, dir + "/" + m.name + ".yaml", meta);
  io::writeFileAtomic(dir + "/" + m.name + ".labels.json", labelsJson(m));
}

}  // namespace gvdtg::experiments
