// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/suite.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/reference_tour.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::experiments {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const io::SuiteFile& suite, const io::SuiteMapEntry& e, const std::string& what) {
  throw InvalidParamsError(suite.path + ":" + std::to_string(e.line) + ": map '" + e.name + "': " + what);
}

SuiteMap makeMap(const io::SuiteFile& suite, const io::SuiteMapEntry& e) {
  SuiteMap m;
  m.entry = e;
  if (e.generated()) {
    try {
      const GeneratedMap clean = generateMap(e.family, e.seed);
      const SlamVariant v = parseVariant(e.variant);
      const GeneratedMap g = v == SlamVariant::Clean ? clean : applyVariant(clean, v, e.seed);
      m.family = e.family;
      m.grid = g.grid;
      m.labels_json = labelsJson(g);
    } catch (const InvalidParamsError& err) {
      fail(suite, e, err.what());
    }
  } else {
    const fs::path file = fs::path(suite.path).parent_path() / e.file;
    try {
      m.grid = io::loadMap(file.string()).grid;
    } catch (const Error& err) {
      fail(suite, e, err.what());
    }
    m.family = "real";
  }
  return m;
}

}  // namespace

std::vector<SuiteMap> resolveSuite(const io::SuiteFile& suite, const std::vector<std::string>& known_planners,
                                   double robot_radius_m) {
  for (const std::string& p : suite.planners) {
    if (std::find(known_planners.begin(), known_planners.end(), p) == known_planners.end()) {
      throw InvalidParamsError(suite.path + ": unknown planner '" + p + "' in 'planners'");
    }
  }
  std::vector<SuiteMap> maps;
  for (const io::SuiteMapEntry& e : suite.maps) {
    SuiteMap m = makeMap(suite, e);
    const std::string hash = contentHash(m.grid);
    if (hash != e.hash) {
      fail(suite, e,
           "its ground truth hashes to " + hash + ", the suite file says " + e.hash +
               " (the generator or the map file changed: a suite is frozen, see docs/bench.md)");
    }
    if (!m.grid.inBounds(m.grid.worldToCell(e.start.position())) ||
        sim::collides(m.grid, e.start.position(), robot_radius_m)) {
      fail(suite, e, "its start is outside the map or too close to an obstacle");
    }
    maps.push_back(std::move(m));
  }
  return maps;
}

double suiteTimeLimit(double free_area_m2, double reference_time_s) {
  return std::max({300.0, 2.25 * free_area_m2, 1.5 * reference_time_s});
}

io::SuiteMapEntry completeSuiteEntry(io::SuiteMapEntry entry, const OccupancyGrid& grid, const Pose2& start,
                                     bool reference, double robot_radius_m) {
  entry.hash = contentHash(grid);
  entry.start = start;
  const std::vector<std::uint8_t> reach = sim::reachableFreeCells(grid, start.position(), robot_radius_m);
  const double cells = static_cast<double>(std::count(reach.begin(), reach.end(), std::uint8_t{1}));
  entry.free_area_m2 = cells * grid.resolution() * grid.resolution();
  double reference_time_s = 0.0;
  if (reference) {
    const ReferenceTour r = computeReferenceTour(grid, start);
    entry.reference_length_m = r.tour_length_m;
    reference_time_s = r.tour_time_s;
  }
  entry.time_limit_s = std::ceil(suiteTimeLimit(entry.free_area_m2, reference_time_s));
  return entry;
}

}  // namespace gvdtg::experiments
