// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/suite_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {

[[noreturn]] void fail(const std::string& path, const YAML::Node& at, const std::string& what) {
  throw InvalidParamsError(path + ":" + std::to_string(at.Mark().line + 1) + ": " + what);
}

template <typename T>
T read(const std::string& path, const YAML::Node& node, const char* key, const char* type) {
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    fail(path, node[key], std::string("'") + key + "' must be " + type);
  }
}

void checkKeys(const std::string& path, const YAML::Node& node, const std::set<std::string>& known) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) fail(path, kv.first, "unknown key '" + key + "'");
  }
}

SuiteMapEntry readMap(const std::string& path, const YAML::Node& m) {
  if (!m.IsMap()) fail(path, m, "a map entry must be a mapping {name: …, …}");
  checkKeys(
      path, m,
      {"name", "file", "family", "seed", "variant", "hash", "start", "time_limit", "reference_length", "free_area"});
  SuiteMapEntry e;
  e.line = m.Mark().line + 1;
  for (const char* key : {"name", "hash", "start", "time_limit"}) {
    if (!m[key]) fail(path, m, std::string("map entry without '") + key + "'");
  }
  e.name = read<std::string>(path, m, "name", "a string");
  e.hash = read<std::string>(path, m, "hash", "a string");
  if (m["file"] && m["family"]) fail(path, m, "map '" + e.name + "' has both 'file' and 'family'");
  if (m["file"]) {
    e.file = read<std::string>(path, m, "file", "a path");
  } else if (m["family"]) {
    e.family = read<std::string>(path, m, "family", "a family name");
    if (!m["seed"]) fail(path, m, "generated map '" + e.name + "' has no 'seed'");
    e.seed = read<std::uint64_t>(path, m, "seed", "a non-negative integer");
    if (m["variant"]) e.variant = read<std::string>(path, m, "variant", "a variant name");
  } else {
    fail(path, m, "map '" + e.name + "' has neither 'file' nor 'family'");
  }
  const auto s = read<std::vector<double>>(path, m, "start", "a list [x, y, yaw]");
  if (s.size() != 3) fail(path, m["start"], "'start' must be [x, y, yaw]");
  e.start = {s[0], s[1], s[2]};
  e.time_limit_s = read<double>(path, m, "time_limit", "a number of seconds");
  if (!(e.time_limit_s > 0.0)) fail(path, m["time_limit"], "'time_limit' must be > 0");
  if (m["reference_length"]) e.reference_length_m = read<double>(path, m, "reference_length", "a number");
  if (m["free_area"]) e.free_area_m2 = read<double>(path, m, "free_area", "a number");
  return e;
}

}  // namespace

SuiteFile loadSuiteFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("suite file '" + path + "' cannot be opened (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::ParserException& e) {
    throw InvalidParamsError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InvalidParamsError(path + ":1: a suite file is a mapping (name, planners, seeds, maps)");
  checkKeys(path, root, {"name", "description", "planners", "seeds", "config", "maps"});
  for (const char* key : {"name", "planners", "seeds", "maps"}) {
    if (!root[key]) fail(path, root, std::string("no '") + key + "' key");
  }
  SuiteFile s;
  s.path = path;
  s.name = read<std::string>(path, root, "name", "a string");
  if (root["description"]) s.description = read<std::string>(path, root, "description", "a string");
  s.planners = read<std::vector<std::string>>(path, root, "planners", "a list of planner names");
  s.seeds = read<std::string>(path, root, "seeds", "a seed list such as 1-3");
  if (root["config"]) {
    s.config = read<std::string>(path, root, "config", "a params file path");
    if (!std::filesystem::is_regular_file(s.configPath())) {
      fail(path, root["config"], "config '" + s.config + "': no such file (" + s.configPath() + ")");
    }
  }
  if (!root["maps"].IsSequence() || root["maps"].size() == 0)
    fail(path, root["maps"], "'maps' must be a non-empty list");
  std::set<std::string> names;
  for (const YAML::Node& m : root["maps"]) {
    SuiteMapEntry e = readMap(path, m);
    if (!names.insert(e.name).second) fail(path, m, "duplicate map name '" + e.name + "'");
    s.maps.push_back(std::move(e));
  }
  return s;
}

std::string SuiteFile::configPath() const {
  if (config.empty()) return {};
  const std::filesystem::path c(config);
  return (c.is_absolute() ? c : std::filesystem::path(path).parent_path() / c).lexically_normal().string();
}

std::string suiteFileText(const SuiteFile& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
  if (!s.description.empty()) out << YAML::Key << "description" << YAML::Value << s.description;
  out << YAML::Key << "planners" << YAML::Value << YAML::Flow << s.planners;
  out << YAML::Key << "seeds" << YAML::Value << YAML::DoubleQuoted << s.seeds;
  if (!s.config.empty()) out << YAML::Key << "config" << YAML::Value << s.config;
  out << YAML::Key << "maps" << YAML::Value << YAML::BeginSeq;
  for (const SuiteMapEntry& e : s.maps) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << e.name;
    if (e.generated()) {
      out << YAML::Key << "family" << YAML::Value << e.family << YAML::Key << "seed" << YAML::Value << e.seed;
      out << YAML::Key << "variant" << YAML::Value << e.variant;
    } else {
      out << YAML::Key << "file" << YAML::Value << e.file;
    }
    out << YAML::Key << "hash" << YAML::Value << e.hash;
    out << YAML::Key << "start" << YAML::Value << YAML::Flow << std::vector<double>{e.start.x, e.start.y, e.start.yaw};
    out << YAML::Key << "time_limit" << YAML::Value << e.time_limit_s;
    out << YAML::Key << "reference_length" << YAML::Value << e.reference_length_m;
    out << YAML::Key << "free_area" << YAML::Value << e.free_area_m2;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace gvdtg::io
