// SPDX-License-Identifier: BSD-3-Clause
#include "cli_util.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "gvdtg/common/error.hpp"
#include "gvdtg/sim/faults.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::cli {

std::vector<double> parseNumbers(const std::string& option, const std::string& text, int count, const char* what) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) parts.push_back(part);
  if (static_cast<int>(parts.size()) != count || text.empty() || text.back() == ',') {
    throw InvalidParamsError(option + " '" + text + "': expected " + std::to_string(count) + " numbers " + what);
  }
  std::vector<double> v;
  for (const std::string& p : parts) {
    double x = 0.0;
    try {
      std::size_t used = 0;
      x = std::stod(p, &used);
      if (used != p.size()) throw std::invalid_argument(p);
    } catch (const std::exception&) {
      throw InvalidParamsError(option + " '" + text + "': '" + p + "' is not a number");
    }
    if (!std::isfinite(x)) throw InvalidParamsError(option + " '" + text + "': values must be finite");
    v.push_back(x);
  }
  return v;
}

Pose2 startPose(const std::string& start_text, const io::LoadedMap& map, const std::string& map_path, double radius_m) {
  Pose2 start;
  if (!start_text.empty()) {
    const std::vector<double> v = parseNumbers("--start", start_text, 3, "x,y,yaw (metres, metres, radians)");
    start = {v[0], v[1], v[2]};
  } else if (map.meta.start) {
    start = *map.meta.start;
  } else {
    throw InvalidParamsError("map '" + map_path + "' has no 'start' key: pass --start x,y,yaw");
  }
  const OccupancyGrid& gt = map.grid;
  if (!gt.inBounds(gt.worldToCell(start.position()))) {
    std::ostringstream os;
    os << "start (" << start.x << ", " << start.y << ") lies outside the map '" << map_path << "' ("
       << gt.width() * gt.resolution() << " m x " << gt.height() * gt.resolution() << " m from origin ("
       << gt.origin().x << ", " << gt.origin().y << "))";
    throw InvalidParamsError(os.str());
  }
  if (sim::collides(gt, start.position(), radius_m)) {
    std::ostringstream os;
    os << "start (" << start.x << ", " << start.y << ") is in or too close to an obstacle: the robot disk of radius "
       << radius_m << " m overlaps an occupied or unknown cell";
    throw InvalidParamsError(os.str());
  }
  return start;
}

std::string checkedFaults(const std::string& text) {
  try {
    (void)sim::parseFaults(text);
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError("--faults '" + text + "': " + e.what());
  }
  return text;
}

void prepareOutDir(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path p(dir);
  std::error_code ec;
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
    throw IoError("output folder '" + dir + "' exists and is not a folder");
  }
  fs::create_directories(p, ec);
  if (ec) throw IoError("output folder '" + dir + "' cannot be created: " + ec.message());
  const fs::path probe = p / (".gvdtg-write-test-" + std::to_string(::getpid()));
  {
    std::ofstream f(probe);
    if (!f || !(f << "x") || !(f.flush())) {
      fs::remove(probe, ec);
      throw IoError("output folder '" + dir + "' is not writable");
    }
  }
  fs::remove(probe, ec);
}

}  // namespace gvdtg::cli
