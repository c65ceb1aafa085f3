// SPDX-License-Identifier: BSD-3-Clause
// Writes the benchmark suite files bench/suites/*.yaml (docs/bench.md): which generated maps
// (family, generator seed, SLAM-style variant) and map files each suite runs, with the content
// hash, start, reference tour and time limit of every map, so that `gvdtg bench --suite NAME`
// can check before any run that it explores the same worlds.
//
//   make_suites --root REPO --out bench/suites [--only NAME]
//
// `standard` and `holdout` are frozen once committed: a change to either is a commit of its own
// with before/after numbers of every planner (docs/bench.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/map_families.hpp"
#include "gvdtg/experiments/suite.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/suite_file.hpp"

namespace {

namespace fs = std::filesystem;
using gvdtg::experiments::completeSuiteEntry;
using gvdtg::io::SuiteFile;
using gvdtg::io::SuiteMapEntry;

const std::vector<std::string> kPlanners{"gvdtg", "nearest-frontier", "explore-lite"};

// The robot of standard-full-wide (bench/suites/configs/wide-robot.yaml): its reachable area and
// time limits, no reference tour (that is the default robot's).
constexpr double kWideRadiusM = 0.2;

SuiteMapEntry generated(const std::string& family, std::uint64_t seed, const std::string& variant,
                        double wide_radius_m = 0.0) {
  using namespace gvdtg::experiments;
  const GeneratedMap clean = generateMap(family, seed);
  const SlamVariant v = parseVariant(variant);
  const GeneratedMap m = v == SlamVariant::Clean ? clean : applyVariant(clean, v, seed);
  SuiteMapEntry e;
  e.name = family + "-s" + std::to_string(seed) + (variant == "clean" ? "" : "-" + variant);
  e.family = family;
  e.seed = seed;
  e.variant = variant;
  std::fprintf(stderr, "  %s\n", e.name.c_str());
  if (wide_radius_m > 0.0) return completeSuiteEntry(e, m.grid, m.start, false, wide_radius_m);
  return completeSuiteEntry(e, m.grid, m.start);
}

// `file` relative to the repository root; the suite file refers to it from bench/suites/.
SuiteMapEntry fromFile(const fs::path& root, const std::string& file, bool reference, double wide_radius_m = 0.0) {
  const gvdtg::io::LoadedMap map = gvdtg::io::loadMap((root / file).string());
  if (!map.meta.start) throw gvdtg::InvalidParamsError(file + " has no start key");
  SuiteMapEntry e;
  e.name = map.name;
  e.file = "../../" + file;
  std::fprintf(stderr, "  %s\n", e.name.c_str());
  if (wide_radius_m > 0.0) return completeSuiteEntry(e, map.grid, *map.meta.start, false, wide_radius_m);
  return completeSuiteEntry(e, map.grid, *map.meta.start, reference);
}

SuiteFile suite(const std::string& name, const std::string& description, const std::string& seeds) {
  SuiteFile s;
  s.name = name;
  s.description = description;
  s.planners = kPlanners;
  s.seeds = seeds;
  return s;
}

// Generator seeds: dev 101, standard 1-5 (one variant each), holdout 1001-1003. The holdout
// seeds are used for nothing else.
const std::vector<std::string> kStandardVariants{"clean", "speckle", "ragged", "leaks", "slam"};
// The real maps of standard: the bundled ones and the KTH floors up to 2000 m^2.
const std::vector<const char*> kStandardFiles{"maps/S1.yaml",
                                              "maps/S2.yaml",
                                              "maps/S3.yaml",
                                              "maps/S4.yaml",
                                              "maps/houseexpo_0a1b29.yaml",
                                              "maps/tuw_cave.yaml",
                                              "maps/aws_small_warehouse.yaml",
                                              "maps/kth/kth_50052751.yaml",
                                              "maps/kth/kth_50052754.yaml"};

SuiteFile makeSuite(const std::string& name, const fs::path& root) {
  const std::vector<std::string> families = gvdtg::experiments::familyNames();
  if (name == "dev") {
    SuiteFile s = suite("dev", "one clean map per family, one seed: the suite to iterate on", "1");
    for (const std::string& f : families) s.maps.push_back(generated(f, 101, "clean"));
    return s;
  }
  if (name == "smoke") {
    SuiteFile s = suite("smoke", "two small maps, one seed: CI checks that a suite runs end to end", "1");
    s.maps.push_back(fromFile(root, "maps/S1.yaml", true));
    s.maps.push_back(generated(families.front(), 7, "speckle"));
    return s;
  }
  if (name == "standard" || name == "standard-full-wide") {
    const bool wide = name == "standard-full-wide";
    const double r = wide ? kWideRadiusM : 0.0;
    SuiteFile s = suite(name,
                        wide ? "the maps of standard with a second robot: 0.2 m radius, 360 deg lidar of 8 m "
                               "(configs/wide-robot.yaml); no reference tour; three seeds"
                             : "every family with five layouts, each with one SLAM-style variant, and the real "
                               "maps up to 2000 m^2; three seeds",
                        "1-3");
    if (wide) {
      s.planners.push_back("uniform-gvd");
      s.config = "configs/wide-robot.yaml";
    }
    for (const std::string& f : families) {
      for (std::uint64_t k = 1; k <= kStandardVariants.size(); ++k)
        s.maps.push_back(generated(f, k, kStandardVariants[k - 1], r));
    }
    for (const char* file : kStandardFiles) s.maps.push_back(fromFile(root, file, true, r));
    return s;
  }
  if (name == "standard-full") {
    // The frozen standard suite's own entries, with uniform-gvd beside its planners.
    SuiteFile s = gvdtg::io::loadSuiteFile((fs::path(root) / "bench/suites/standard.yaml").string());
    s.name = name;
    s.description = "standard with uniform-gvd as well (standard-full-wide runs the second robot)";
    s.planners.push_back("uniform-gvd");
    return s;
  }
  if (name == "holdout") {
    SuiteFile s = suite("holdout",
                        "maps of the same families from generator seeds used for nothing else: accepts "
                        "exploration changes, never chooses a default",
                        "1-3");
    for (const std::string& f : families) {
      s.maps.push_back(generated(f, 1001, "clean"));
      s.maps.push_back(generated(f, 1002, "slam"));
      s.maps.push_back(generated(f, 1003, "speckle"));
    }
    return s;
  }
  if (name == "large") {
    SuiteFile s = suite("large", "building-sized floors: the KTH plans, O1 and willow_garage; one seed", "1");
    for (const fs::path& p : {"maps/O1.yaml", "maps/willow_garage.yaml"}) s.maps.push_back(fromFile(root, p, true));
    for (const auto& entry : fs::directory_iterator(root / "maps/kth")) {
      if (entry.path().extension() == ".yaml") {
        s.maps.push_back(fromFile(root, "maps/kth/" + entry.path().filename().string(), true));
      }
    }
    std::sort(s.maps.begin() + 2, s.maps.end(),
              [](const SuiteMapEntry& a, const SuiteMapEntry& b) { return a.name < b.name; });
    return s;
  }
  throw gvdtg::InvalidParamsError("unknown suite '" + name +
                                  "' (dev, smoke, standard, standard-full, standard-full-wide, holdout, large)");
}

}  // namespace

int main(int argc, char** argv) {
  std::string root = ".", out = "bench/suites", only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--root" || a == "--out" || a == "--only") && i + 1 < argc) {
      (a == "--root" ? root : a == "--out" ? out : only) = argv[++i];
    } else {
      std::fprintf(stderr, "usage: make_suites [--root REPO] [--out bench/suites] [--only NAME]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  try {
    fs::create_directories(out);
    for (const std::string name :
         {"smoke", "dev", "standard", "standard-full", "standard-full-wide", "holdout", "large"}) {
      if (!only.empty() && name != only) continue;
      std::fprintf(stderr, "suite %s:\n", name.c_str());
      const SuiteFile s = makeSuite(name, root);
      std::ofstream((fs::path(out) / (name + ".yaml")).string())
          << "# Written by tools/make_suites.cpp; docs/bench.md describes the format.\n"
          << gvdtg::io::suiteFileText(s);
    }
  } catch (const gvdtg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
