// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/params_file.hpp"

#include <fstream>
#include <sstream>
#include <string_view>

#include "io/internal/param_binder.hpp"

namespace gvdtg::io {
namespace {

// The sub-sections of the section "sim".
template <typename MakeVisitor>
void forEachSimSection(sim::SimParams& p, MakeVisitor&& make) {
  make("robot", p.robot);
  make("lidar", p.lidar);
  make("mapper", p.mapper);
  make("follower", p.follower);
  make("episode", p.episode);
  make("faults", p.faults);
}

// Visits every section of the params file with a section visitor made by `make(name)`.
template <typename MakeVisitor>
void forEachSection(ParamsFile& p, MakeVisitor&& make) {
  make("explorer", p.gvdtg.explorer);
  make("denoise", p.gvdtg.denoise);
  make("gvd", p.gvdtg.gvd);
  make("connectivity", p.gvdtg.connectivity);
  make("mean_shift", p.gvdtg.mean_shift);
  make("graph", p.gvdtg.graph);
  make("frontier", p.gvdtg.frontier);
  make("viewpoint", p.gvdtg.viewpoint);
  make("nearest_frontier", p.nearest_frontier);
  make("explore_lite", p.explore_lite);
  make("boundary", p.boundary);
}

}  // namespace

ParamsFile parseParams(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidParamsError(origin + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  ParamsFile out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw InvalidParamsError(origin + ": must be a mapping of sections");
  std::set<std::string> sections;
  forEachSection(out, [&](const char* name, auto& params) {
    sections.insert(name);
    SectionReader r(root[name], origin, name);
    params.visit(r);
    r.rejectUnknownKeys();
  });
  sections.insert("sim");
  if (const YAML::Node sim = root["sim"]) {
    if (!sim.IsMap()) throw InvalidParamsError(origin + ": sim must be a mapping of sub-sections");
    std::set<std::string> subs;
    forEachSimSection(out.sim, [&](const char* name, auto& params) {
      subs.insert(name);
      SectionReader r(sim[name], origin, std::string("sim.") + name);
      params.visit(r);
      r.rejectUnknownKeys();
    });
    for (const auto& kv : sim) {
      const std::string k = kv.first.as<std::string>();
      if (!subs.count(k)) {
        std::string known;
        for (const auto& n : subs) known += (known.empty() ? "" : ", ") + n;
        throw InvalidParamsError(origin + ": unknown section 'sim." + k + "' (known: " + known + ")");
      }
    }
  }
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!sections.count(k)) {
      std::string known;
      for (const auto& s : sections) known += (known.empty() ? "" : ", ") + s;
      throw InvalidParamsError(origin + ": unknown section '" + k + "' (known: " + known + ")");
    }
  }
  try {
    out.gvdtg.validate();
    out.nearest_frontier.validate();
    out.explore_lite.validate();
    out.boundary.validate();
    out.sim.validate();
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError(origin + ": " + e.what());
  }
  out.sim.episode.boundary = out.boundary.polygon;
  return out;
}

ParamsFile loadParams(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("params file '" + path + "' cannot be opened (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseParams(ss.str(), path);
}

std::string dumpParams(const ParamsFile& params, ParamsScope scope) {
  ParamsFile p = params;
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // enough that the shipped defaults read back (nearly) bit-exact
  out << YAML::BeginMap;
  const auto wanted = [scope](std::string_view name) {
    switch (scope) {
      case ParamsScope::Everything:
        return true;
      case ParamsScope::NearestFrontier:
        return name == "nearest_frontier" || name == "boundary";
      case ParamsScope::ExploreLite:
        return name == "explore_lite" || name == "boundary";
      case ParamsScope::Gvdtg:
        return name != "nearest_frontier" && name != "explore_lite";
    }
    return true;
  };
  forEachSection(p, [&](const char* name, auto& section) {
    if (!wanted(name)) return;
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    SectionWriter w(out);
    section.visit(w);
    out << YAML::EndMap;
  });
  out << YAML::Key << "sim" << YAML::Value << YAML::BeginMap;
  forEachSimSection(p.sim, [&](const char* name, auto& section) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    SectionWriter w(out);
    section.visit(w);
    out << YAML::EndMap;
  });
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string("# gvdtg params file: every key with its default. Absent keys keep the default.\n") + out.c_str() +
         "\n";
}

}  // namespace gvdtg::io
