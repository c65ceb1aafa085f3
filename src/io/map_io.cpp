// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/map_io.hpp"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace fs = std::filesystem;
namespace {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<double> value;  // 0..255 per pixel, row 0 = top
};

std::string readWholeFile(const std::string& path, const char* what) {
  // A folder opens as an ifstream on Linux and reads as empty: say what it is instead.
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IoError(std::string(what) + " '" + path + "' is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(std::string(what) + " '" + path + "' cannot be opened (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void checkDimensions(const std::string& path, long long w, long long h) {
  if (w <= 0 || h <= 0) {
    throw InvalidMapError("image '" + path + "': size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
  }
  if (w > kMaxMapDimension || h > kMaxMapDimension) {
    throw InvalidMapError("image '" + path + "': size " + std::to_string(w) + "x" + std::to_string(h) +
                          " exceeds the limit of " + std::to_string(kMaxMapDimension) + "x" +
                          std::to_string(kMaxMapDimension) + " cells");
  }
}

// Strict PGM reader (P5 binary 8/16 bit, P2 ascii): a truncated file is an error, not a partial map.
GrayImage readPgm(const std::string& path, const std::string& bytes) {
  std::size_t pos = 2;
  auto skipSpaceAndComments = [&] {
    while (pos < bytes.size()) {
      if (bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(bytes[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
  };
  auto readInt = [&](const char* field) -> long long {
    skipSpaceAndComments();
    if (pos >= bytes.size() || !std::isdigit(static_cast<unsigned char>(bytes[pos]))) {
      throw InvalidMapError("image '" + path + "': malformed PGM header (" + field + ")");
    }
    long long v = 0;
    while (pos < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[pos]))) {
      v = v * 10 + (bytes[pos] - '0');
      if (v > 1000000000LL) throw InvalidMapError("image '" + path + "': PGM " + field + " is too large");
      ++pos;
    }
    return v;
  };
  const bool binary = bytes[1] == '5';
  const long long w = readInt("width");
  const long long h = readInt("height");
  const long long maxval = readInt("maxval");
  checkDimensions(path, w, h);
  if (maxval <= 0 || maxval > 65535) {
    throw InvalidMapError("image '" + path + "': PGM maxval " + std::to_string(maxval) + " not in 1..65535");
  }
  GrayImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const double scale = 255.0 / static_cast<double>(maxval);
  if (binary) {
    ++pos;  // exactly one whitespace after maxval
    const std::size_t bpp = maxval > 255 ? 2 : 1;
    // Checked before allocating: a short file claiming 20000x20000 must not cost 3 GB (found by fuzzing).
    if (bytes.size() < pos + n * bpp) {
      throw InvalidMapError("image '" + path + "': truncated PGM: expected " + std::to_string(n * bpp) +
                            " bytes of pixels for " + std::to_string(w) + "x" + std::to_string(h) + ", found " +
                            std::to_string(bytes.size() > pos ? bytes.size() - pos : 0));
    }
    img.value.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      unsigned v = static_cast<unsigned char>(bytes[pos + i * bpp]);
      if (bpp == 2) v = (v << 8) | static_cast<unsigned char>(bytes[pos + i * bpp + 1]);
      img.value[i] = std::min(static_cast<double>(v), static_cast<double>(maxval)) * scale;
    }
  } else {
    // Each ASCII pixel takes at least two bytes (a digit and a separator, the last one may end the file).
    if (bytes.size() < pos + 2 * n - 1) {
      throw InvalidMapError("image '" + path + "': truncated PGM: " + std::to_string(w) + "x" + std::to_string(h) +
                            " pixels cannot fit in " + std::to_string(bytes.size() - std::min(pos, bytes.size())) +
                            " bytes");
    }
    img.value.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      skipSpaceAndComments();
      if (pos >= bytes.size()) {
        throw InvalidMapError("image '" + path + "': truncated PGM: " + std::to_string(i) + " of " + std::to_string(n) +
                              " pixels present");
      }
      img.value[i] = static_cast<double>(std::min(readInt("pixel"), maxval)) * scale;
    }
  }
  return img;
}

GrayImage readOtherImage(const std::string& path, const std::string& bytes) {
  // PNG: check the IHDR size before decoding so a huge image is refused without allocating it.
  if (bytes.size() >= 24 && bytes.compare(1, 3, "PNG") == 0) {
    auto be32 = [&](std::size_t o) {
      return (static_cast<long long>(static_cast<unsigned char>(bytes[o])) << 24) |
             (static_cast<long long>(static_cast<unsigned char>(bytes[o + 1])) << 16) |
             (static_cast<long long>(static_cast<unsigned char>(bytes[o + 2])) << 8) |
             static_cast<long long>(static_cast<unsigned char>(bytes[o + 3]));
    };
    checkDimensions(path, be32(16), be32(20));
  }
  if (bytes.empty()) throw InvalidMapError("image '" + path + "': empty file");
  std::vector<unsigned char> buf(bytes.begin(), bytes.end());
  cv::Mat m;
  try {
    m = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InvalidMapError("image '" + path + "': cannot be decoded (" + e.what() + ")");
  }
  if (m.empty()) throw InvalidMapError("image '" + path + "': unreadable or truncated image");
  checkDimensions(path, m.cols, m.rows);
  GrayImage img;
  img.width = m.cols;
  img.height = m.rows;
  img.value.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  const int ch = m.channels();
  const int colour = ch >= 3 ? 3 : 1;  // alpha ignored; colour averaged as map_server does
  const double scale = m.depth() == CV_16U ? 255.0 / 65535.0 : 1.0;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) {
      double sum = 0.0;
      for (int k = 0; k < colour; ++k) {
        sum += m.depth() == CV_16U ? m.ptr<std::uint16_t>(r)[c * ch + k] : m.ptr<std::uint8_t>(r)[c * ch + k];
      }
      img.value[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(c)] =
          sum / colour * scale;
    }
  }
  return img;
}

GrayImage readImage(const std::string& path) {
  const std::string bytes = readWholeFile(path, "image");
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) return readPgm(path, bytes);
  return readOtherImage(path, bytes);
}

template <typename T>
T getScalar(const YAML::Node& root, const std::string& file, const std::string& key, const char* type_name) {
  const YAML::Node n = root[key];
  if (!n) throw InvalidMapError(file + ": missing key '" + key + "'");
  if (!n.IsScalar()) throw InvalidMapError(file + ": key '" + key + "' must be " + type_name);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw InvalidMapError(file + ": key '" + key + "' must be " + type_name + ", got '" + n.Scalar() + "'");
  }
}

std::vector<double> getNumberList(const YAML::Node& root, const std::string& file, const std::string& key,
                                  std::size_t min_len, std::size_t max_len) {
  const YAML::Node n = root[key];
  if (!n) throw InvalidMapError(file + ": missing key '" + key + "'");
  const std::string expect =
      "a list of " + std::to_string(min_len) + (min_len == max_len ? "" : "-" + std::to_string(max_len)) + " numbers";
  if (!n.IsSequence() || n.size() < min_len || n.size() > max_len) {
    throw InvalidMapError(file + ": key '" + key + "' must be " + expect);
  }
  std::vector<double> out;
  for (const auto& e : n) {
    double v = 0.0;
    try {
      v = e.as<double>();
    } catch (const YAML::Exception&) {
      throw InvalidMapError(file + ": key '" + key + "' must be " + expect + ", got '" +
                            (e.IsScalar() ? e.Scalar() : std::string("?")) + "'");
    }
    if (!std::isfinite(v)) throw InvalidMapError(file + ": key '" + key + "' holds a non-finite number");
    out.push_back(v);
  }
  return out;
}

double threshold(const YAML::Node& root, const std::string& file, const std::string& key) {
  const double v = getScalar<double>(root, file, key, "a number");
  if (!(v >= 0.0 && v <= 1.0)) {
    throw InvalidMapError(file + ": key '" + key + "' = " + std::to_string(v) + " must lie in [0, 1]");
  }
  return v;
}

}  // namespace

LoadedMap loadMap(const std::string& yaml_path) {
  if (!fs::exists(yaml_path)) throw IoError("map file '" + yaml_path + "' does not exist");
  const std::string text = readWholeFile(yaml_path, "map file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidMapError(yaml_path + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  if (!root.IsMap()) throw InvalidMapError(yaml_path + ": must be a YAML mapping of map_server keys");

  LoadedMap out;
  out.yaml_path = yaml_path;
  out.name = fs::path(yaml_path).stem().string();
  MapMetadata& meta = out.meta;
  meta.image = getScalar<std::string>(root, yaml_path, "image", "a file name");
  const double resolution = getScalar<double>(root, yaml_path, "resolution", "a number");
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw InvalidMapError(yaml_path + ": key 'resolution' = " + std::to_string(resolution) + " must be finite and > 0");
  }
  if (resolution > 100.0) {
    throw InvalidMapError(yaml_path + ": key 'resolution' = " + std::to_string(resolution) +
                          " m/cell is implausibly large (limit 100)");
  }
  const auto origin = getNumberList(root, yaml_path, "origin", 2, 3);
  if (origin.size() == 3 && std::abs(origin[2]) > 1e-9) {
    throw InvalidMapError(yaml_path + ": key 'origin' has yaw " + std::to_string(origin[2]) +
                          "; rotated maps are not supported (yaw must be 0)");
  }
  meta.negate = root["negate"] ? getScalar<int>(root, yaml_path, "negate", "0 or 1") != 0 : false;
  meta.occupied_thresh = threshold(root, yaml_path, "occupied_thresh");
  meta.free_thresh = threshold(root, yaml_path, "free_thresh");
  if (meta.free_thresh > meta.occupied_thresh) {
    throw InvalidMapError(yaml_path + ": 'free_thresh' (" + std::to_string(meta.free_thresh) +
                          ") must not exceed 'occupied_thresh' (" + std::to_string(meta.occupied_thresh) + ")");
  }
  if (root["mode"]) {
    meta.mode = getScalar<std::string>(root, yaml_path, "mode", "trinary or scale");
    if (meta.mode != "trinary" && meta.mode != "scale") {
      throw InvalidMapError(yaml_path + ": key 'mode' = '" + meta.mode + "' must be 'trinary' or 'scale'");
    }
  }
  if (root["start"]) {
    const auto s = getNumberList(root, yaml_path, "start", 2, 3);
    meta.start = Pose2{s[0], s[1], s.size() == 3 ? s[2] : 0.0};
  }
  if (root["time_limit"]) {
    const double t = getScalar<double>(root, yaml_path, "time_limit", "a number of seconds");
    if (!std::isfinite(t) || t <= 0.0) {
      throw InvalidMapError(yaml_path + ": key 'time_limit' = " + std::to_string(t) + " must be > 0");
    }
    meta.time_limit_s = t;
  }

  fs::path image_path(meta.image);
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  const GrayImage img = readImage(image_path.string());

  out.grid = OccupancyGrid(img.width, img.height, resolution, {origin[0], origin[1]});
  for (int r = 0; r < img.height; ++r) {
    const int y = img.height - 1 - r;  // image row 0 is the top of the map
    for (int x = 0; x < img.width; ++x) {
      const double v =
          img.value[static_cast<std::size_t>(r) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)];
      const double p = meta.negate ? v / 255.0 : (255.0 - v) / 255.0;
      CellState s = CellState::Unknown;
      if (p > meta.occupied_thresh) {
        s = CellState::Occupied;
      } else if (p < meta.free_thresh) {
        s = CellState::Free;
      }
      out.grid(x, y) = s;
    }
  }
  return out;
}

void writeFileAtomic(const std::string& path, std::string_view content) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw IoError("cannot create folder '" + target.parent_path().string() + "': " + ec.message());
  }
  const fs::path tmp = target.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot write '" + tmp.string() + "' (folder not writable?)");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw IoError("write to '" + tmp.string() + "' failed (disk full?)");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError("cannot rename '" + tmp.string() + "' to '" + path + "'");
  }
}

std::string mapPgm(const OccupancyGrid& grid) {
  std::string pgm = "P5\n" + std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + grid.size());
  for (int y = 0; y < grid.height(); ++y) {
    const int r = grid.height() - 1 - y;
    for (int x = 0; x < grid.width(); ++x) {
      const CellState s = grid(x, y);
      const unsigned char v = s == CellState::Free ? 254 : s == CellState::Occupied ? 0 : 205;
      pgm[header + static_cast<std::size_t>(r) * static_cast<std::size_t>(grid.width()) + static_cast<std::size_t>(x)] =
          static_cast<char>(v);
    }
  }
  return pgm;
}

void saveMap(const OccupancyGrid& grid, const std::string& yaml_path, const MapMetadata& extras) {
  const fs::path yp(yaml_path);
  const std::string image_name = yp.stem().string() + ".pgm";
  const fs::path image_path = yp.parent_path() / image_name;
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "image" << YAML::Value << image_name;
  y << YAML::Key << "mode" << YAML::Value << "trinary";
  y << YAML::Key << "resolution" << YAML::Value << grid.resolution();
  y << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << grid.origin().x << grid.origin().y << 0.0
    << YAML::EndSeq;
  y << YAML::Key << "negate" << YAML::Value << 0;
  y << YAML::Key << "occupied_thresh" << YAML::Value << 0.65;
  y << YAML::Key << "free_thresh" << YAML::Value << 0.196;
  if (extras.start) {
    y << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginSeq << extras.start->x << extras.start->y
      << extras.start->yaw << YAML::EndSeq;
  }
  if (extras.time_limit_s) y << YAML::Key << "time_limit" << YAML::Value << *extras.time_limit_s;
  y << YAML::EndMap;
  writeFileAtomic(image_path.string(), mapPgm(grid));
  writeFileAtomic(yaml_path, std::string(y.c_str()) + "\n");
}

std::vector<sim::DoorSpan> loadDoorLabels(const std::string& yaml_path) {
  namespace fs = std::filesystem;
  const fs::path yaml(yaml_path);
  const fs::path labels = yaml.parent_path() / (yaml.stem().string() + ".labels.json");
  std::vector<sim::DoorSpan> out;
  std::ifstream in(labels);
  if (!in) return out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& d : j.at("doors")) {
      const auto a = d.at("a").get<std::vector<double>>();
      const auto b = d.at("b").get<std::vector<double>>();
      if (a.size() != 2 || b.size() != 2) throw IoError("a door's a and b must be [x, y]");
      out.push_back({{a[0], a[1]}, {b[0], b[1]}});
    }
  } catch (const nlohmann::json::exception& e) {
    throw IoError("labels file '" + labels.string() + "': " + e.what());
  } catch (const IoError& e) {
    throw IoError("labels file '" + labels.string() + "': " + e.what());
  }
  return out;
}

}  // namespace gvdtg::io
