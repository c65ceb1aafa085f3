// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the sub-commands: parsing of coordinate options, the start pose and the
// output folder check.
#pragma once

#include <string>
#include <vector>

#include "gvdtg/io/map_io.hpp"

namespace gvdtg::cli {

/// Parses `text` as exactly `count` comma-separated finite numbers.
/// @throw InvalidParamsError naming `option` and the offending part; `what` describes the values.
std::vector<double> parseNumbers(const std::string& option, const std::string& text, int count, const char* what);

/// The start pose of a run on `map` (loaded from `map_path`): `start_text` ("x,y,yaw") when given,
/// else the map YAML's `start`. The robot disk of `radius_m` must lie inside the map and clear of
/// occupied and unknown cells. @throw InvalidParamsError naming the option, the map and the pose.
Pose2 startPose(const std::string& start_text, const io::LoadedMap& map, const std::string& map_path, double radius_m);

/// `text` as given to --faults, checked. @throw InvalidParamsError naming the option and the unknown class.
std::string checkedFaults(const std::string& text);

/// Makes sure `dir` exists (created if missing) and a file can be written into it; called after
/// every input is validated and before any work, so a bad --out fails early and writes nothing.
/// @throw IoError naming the folder.
void prepareOutDir(const std::string& dir);

}  // namespace gvdtg::cli
