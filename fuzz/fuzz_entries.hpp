// SPDX-License-Identifier: BSD-3-Clause
// The fuzz entry functions, shared by the libFuzzer targets (fuzz/*.cpp) and the regression tests
// (tests/fuzz/), so a crash input replays through exactly the code that found it.
// Contract of each entry: return normally when the input is handled (loaded, planned, or rejected
// with a gvdtg::Error); anything else — a crash, a sanitizer report, an exception of another
// type, an InvariantViolation — is a bug.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

namespace gvdtg::fuzz {

/// A broken planner invariant. Deliberately not a gvdtg::Error, so no entry swallows it.
struct InvariantViolation : std::logic_error {
  using std::logic_error::logic_error;
};

/// Separates the YAML text from the image bytes in a map_loader input.
inline constexpr std::string_view kImageMarker = "\n#IMAGE\n";
/// The file name the image bytes are written to; seed YAMLs say `image: map.pgm`.
inline constexpr std::string_view kImageName = "map.pgm";

/// A per-process scratch folder for the loader's files (created once, reused every input).
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("gvdtg_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// map_loader: bytes = YAML text [kImageMarker image bytes]. Writes both to scratchDir() and
/// runs io::loadMap(). Returns true when the map loaded, false when it was rejected with a
/// gvdtg::Error. A loaded grid must match its own metadata (non-empty, within kMaxMapDimension).
inline bool fuzzMapLoader(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = in.find(kImageMarker);
  const std::string_view yaml = in.substr(0, cut);
  const std::string_view image =
      cut == std::string_view::npos ? std::string_view{} : in.substr(cut + kImageMarker.size());
  const auto dir = scratchDir();
  const auto yaml_path = dir / "map.yaml";
  {
    std::ofstream(yaml_path, std::ios::binary | std::ios::trunc)
        .write(yaml.data(), static_cast<std::streamsize>(yaml.size()));
    std::ofstream(dir / kImageName, std::ios::binary | std::ios::trunc)
        .write(image.data(), static_cast<std::streamsize>(image.size()));
  }
  try {
    const io::LoadedMap m = io::loadMap(yaml_path.string());
    const OccupancyGrid& g = m.grid;
    if (g.width() <= 0 || g.height() <= 0 || g.width() > io::kMaxMapDimension || g.height() > io::kMaxMapDimension ||
        g.size() != static_cast<std::size_t>(g.width()) * static_cast<std::size_t>(g.height()) ||
        !(g.resolution() > 0.0)) {
      throw InvariantViolation("loadMap returned an inconsistent grid " + std::to_string(g.width()) + "x" +
                               std::to_string(g.height()));
    }
    return true;
  } catch (const Error&) {
    return false;
  }
}

/// Reads the fuzz input front to back; past the end every read yields 0.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// A value in [lo, hi] from one byte.
  double unit(double lo, double hi) { return lo + (hi - lo) * byte() / 255.0; }
  int range(int lo, int hi) { return lo + byte() % (hi - lo + 1); }
  bool flag() { return (byte() & 1) != 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

inline CellState cellFromBits(unsigned b) {
  switch (b & 3U) {
    case 0:
      return CellState::Unknown;
    case 3:
      return CellState::Occupied;
    default:
      return CellState::Free;
  }
}

/// planner_cycle: bytes → grid size (≤ 64×64), resolution, a few planner params, the robot pose,
/// a cycle count (1..4), then per cell 4 bits: the explored state and the true state. Each cycle
/// plans on the explored map, checks the invariants, moves the robot to the goal (when it got
/// one) and reveals the true state of cells within a growing radius of the robot.
/// Invariants: a Goal's goal is a Free cell of workingMap(); every GVD node centre is a Free
/// cell of workingMap(). Returns the number of cycles that completed (0 when the planner rejected
/// the input with a gvdtg::Error).
inline int fuzzPlannerCycle(const std::uint8_t* data, std::size_t size) {
  ByteReader r(data, size);
  const int w = r.range(1, 64);
  const int h = r.range(1, 64);
  const double res = r.flag() ? 0.05 : 0.1;
  planner::GvdtgParams params;
  params.explorer.robot_radius_m = r.unit(0.02, 0.3);
  params.explorer.denoise = r.flag();
  params.explorer.grid_fallback = r.flag();
  params.gvd.r_min_m = r.unit(0.0, 0.4);
  params.gvd.r_max_m = params.gvd.r_min_m + r.unit(0.05, 3.5);
  params.gvd.step_low_cells = r.range(1, 12);
  params.gvd.dense_window_m = r.unit(0.0, 6.0);
  params.gvd.hierarchy = r.flag();
  params.viewpoint.switching = r.flag();
  const std::uint64_t seed = r.byte();
  Pose2 robot{r.unit(-0.2, w * res + 0.2), r.unit(-0.2, h * res + 0.2), r.unit(-3.14, 3.14)};
  const int cycles = r.range(1, 4);

  OccupancyGrid explored(w, h, res);
  std::vector<CellState> truth(explored.size());
  for (std::size_t i = 0; i < explored.size(); i += 2) {
    const unsigned b = r.byte();
    explored[i] = cellFromBits(b);
    truth[i] = explored[i] == CellState::Unknown ? cellFromBits(b >> 2) : explored[i];
    if (i + 1 < explored.size()) {
      explored[i + 1] = cellFromBits(b >> 4);
      truth[i + 1] = explored[i + 1] == CellState::Unknown ? cellFromBits(b >> 6) : explored[i + 1];
    }
  }

  int done = 0;
  try {
    planner::GvdtgPlanner planner(params, seed);
    for (int k = 0; k < cycles; ++k) {
      const Plan plan = planner.plan(PlanRequest{explored, robot, 1.0 * k});
      const OccupancyGrid& work = planner.workingMap();
      if (plan.status == PlanStatus::Goal) {
        const CellIndex g = work.worldToCell(plan.goal);
        if (!work.isFree(g.x, g.y)) {
          throw InvariantViolation("cycle " + std::to_string(k) + ": goal (" + std::to_string(plan.goal.x) + ", " +
                                   std::to_string(plan.goal.y) + ") is not a free cell of the working map");
        }
      }
      for (const GvdNode& n : planner.sampler().nodes()) {
        if (!work.isFree(n.cell.x, n.cell.y)) {
          throw InvariantViolation("cycle " + std::to_string(k) + ": GVD node " + std::to_string(n.id) + " at cell (" +
                                   std::to_string(n.cell.x) + ", " + std::to_string(n.cell.y) +
                                   ") is not free in the working map");
        }
      }
      ++done;
      if (plan.status == PlanStatus::Goal) robot = Pose2{plan.goal.x, plan.goal.y, robot.yaw};
      // Reveal the truth within (k + 2) · 4 cells of the robot.
      const CellIndex c = explored.worldToCell({robot.x, robot.y});
      const int rad = (k + 2) * 4;
      for (int y = std::max(0, c.y - rad); y <= std::min(h - 1, c.y + rad); ++y) {
        for (int x = std::max(0, c.x - rad); x <= std::min(w - 1, c.x + rad); ++x) {
          const std::size_t i = explored.index(x, y);
          if (explored[i] == CellState::Unknown) explored[i] = truth[i];
        }
      }
    }
  } catch (const Error&) {
    return done;
  }
  return done;
}

}  // namespace gvdtg::fuzz
