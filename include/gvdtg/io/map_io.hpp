// SPDX-License-Identifier: BSD-3-Clause
// ROS map_server map files (YAML + PGM/PNG) <-> OccupancyGrid. The only room that opens files.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/faults.hpp"

namespace gvdtg::io {

/// The map_server keys of a map YAML, plus gvdtg's optional extras.
struct MapMetadata {
  std::string image;             ///< image path as written in the YAML (relative to it)
  std::string mode = "trinary";  ///< "trinary" or "scale" ("raw" is rejected)
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::optional<Pose2> start;          ///< gvdtg extra key `start: [x, y, yaw]`
  std::optional<double> time_limit_s;  ///< gvdtg extra key `time_limit: s`
};

struct LoadedMap {
  OccupancyGrid grid;
  MapMetadata meta;
  std::string yaml_path;
  std::string name;  ///< file stem of the YAML (e.g. "S2")
};

/// Maximum width or height accepted by the loader [cells].
inline constexpr int kMaxMapDimension = 20000;

/// Loads a map_server YAML and its image. Pixel p (0..255) → occupancy probability
/// (255 − p)/255 (or p/255 when negate); > occupied_thresh → Occupied, < free_thresh → Free,
/// else Unknown. Image row 0 is the top of the map.
/// @throw InvalidMapError / IoError with a message naming the file and the field at fault.
LoadedMap loadMap(const std::string& yaml_path);

/// The 8-bit binary PGM (P5) of `grid` that saveMap() writes: 254 free, 0 occupied, 205 unknown,
/// image row 0 at the top (the grid's last row).
std::string mapPgm(const OccupancyGrid& grid);

/// Writes `<yaml_path>` and an 8-bit PGM beside it (254 free, 0 occupied, 205 unknown,
/// trinary, thresholds 0.65/0.196) so that loadMap() reads back the same grid. Atomic per file.
/// @throw IoError if the files cannot be written.
void saveMap(const OccupancyGrid& grid, const std::string& yaml_path, const MapMetadata& extras = {});

/// The doors of the `<stem>.labels.json` beside a map YAML (written for generated maps, see
/// docs/map_families.md), as the simulator's doors fault closes them; empty when there is no
/// such file. @throw IoError naming the file when it exists but is malformed.
std::vector<sim::DoorSpan> loadDoorLabels(const std::string& yaml_path);

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a half-written file. Creates missing parent folders.
/// @throw IoError naming the path.
void writeFileAtomic(const std::string& path, std::string_view content);

}  // namespace gvdtg::io
