// SPDX-License-Identifier: BSD-3-Clause
// Benchmark suite files (bench/suites/NAME.yaml, docs/bench.md): which maps, planners and seeds a
// suite runs. This reads and checks the file's form; experiments::resolveSuite() makes its maps.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/common/types.hpp"

namespace gvdtg::io {

/// One map of a suite: a generated one (family + seed + variant) or a map_server YAML file.
struct SuiteMapEntry {
  int line = 0;                     ///< line of the entry in the suite file (1-based), for errors
  std::string name;                 ///< unique within the suite: the result folder and table label
  std::string file;                 ///< map YAML (relative to the repository root), or empty
  std::string family;               ///< generator family when generated (experiments::familyNames())
  std::uint64_t seed = 0;           ///< generator seed
  std::string variant = "clean";    ///< SLAM-style variant of a generated map
  std::string hash;                 ///< experiments::contentHash() of the ground truth the entry must give
  Pose2 start;                      ///< start pose [m, m, rad]
  double time_limit_s = 0.0;        ///< exploration time limit [s], > 0
  double reference_length_m = 0.0;  ///< known-map reference tour length [m], 0 = not recorded
  double free_area_m2 = 0.0;        ///< reachable free area [m²], as the suite's generator measured it
  bool generated() const { return file.empty(); }
};

struct SuiteFile {
  std::string path;  ///< where it was read from
  std::string name;
  std::string description;
  std::vector<std::string> planners;
  std::string seeds;   ///< seed list text, e.g. "1-3" (experiments::parseSeeds)
  std::string config;  ///< params file the suite runs with, as written (relative to the suite file); empty: defaults
  /// `config` as a path usable from here (resolved against the suite file's folder), or empty.
  std::string configPath() const;
  std::vector<SuiteMapEntry> maps;
};

/// Reads a suite file. Keys: name, description, planners (list), seeds (text), config (a params
/// file, optional; it must exist), maps (list of
/// {name, file | family + seed [+ variant], hash, start: [x, y, yaw], time_limit, reference_length,
/// free_area}). @throw InvalidParamsError "PATH:LINE: …" naming the key, for a missing or unknown
/// key, a wrong type, a duplicate map name, or a map with both or neither of file and family;
/// IoError when the file cannot be read.
SuiteFile loadSuiteFile(const std::string& path);

/// The suite file text of `suite` (what loadSuiteFile() reads back; path is not written).
std::string suiteFileText(const SuiteFile& suite);

}  // namespace gvdtg::io
