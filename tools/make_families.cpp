// SPDX-License-Identifier: BSD-3-Clause
// Writes generated benchmark worlds: every family x seed (x SLAM variant) as map_server YAML + PGM
// with its labels JSON, and optionally a preview montage.
//
//   make_families --out DIR [--families a,b,...] [--seeds 1-3|1,2,5] [--variants clean,slam,...|all]
//                 [--preview PNG]
//
// Each map is checked (experiments::checkMap) before it is written; a failure exits 1.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/map_families.hpp"

namespace {

namespace ex = gvdtg::experiments;

struct Options {
  std::string out, preview;
  std::vector<std::string> families = ex::familyNames();
  std::vector<std::uint64_t> seeds{1, 2, 3};
  std::vector<ex::SlamVariant> variants{ex::SlamVariant::Clean};
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty()) v.push_back(x);
  return v;
}

std::vector<std::uint64_t> parseSeeds(const std::string& s) {
  std::vector<std::uint64_t> v;
  for (const std::string& part : split(s)) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      v.push_back(std::stoull(part));
      continue;
    }
    const std::uint64_t a = std::stoull(part.substr(0, dash)), b = std::stoull(part.substr(dash + 1));
    if (b < a || b - a > 10000) throw gvdtg::InvalidParamsError("--seeds: bad range '" + part + "'");
    for (std::uint64_t k = a; k <= b; ++k) v.push_back(k);
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw gvdtg::InvalidParamsError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--out")
      o.out = value();
    else if (a == "--preview")
      o.preview = value();
    else if (a == "--families")
      o.families = split(value());
    else if (a == "--seeds")
      o.seeds = parseSeeds(value());
    else if (a == "--variants") {
      const std::string v = value();
      o.variants.clear();
      if (v == "all")
        o.variants = ex::allVariants();
      else
        for (const std::string& n : split(v)) o.variants.push_back(ex::parseVariant(n));
    } else if (a == "--help" || a == "-h") {
      std::cout << "usage: make_families --out DIR [--families a,b] [--seeds 1-3] [--variants clean,slam|all] "
                   "[--preview PNG]\n"
                   "families: ";
      for (const std::string& f : ex::familyNames()) std::cout << f << " ";
      std::cout << "\nvariants: clean speckle ragged pillars leaks narrow-doors slam\n";
      std::exit(0);
    } else {
      throw gvdtg::InvalidParamsError("unknown argument '" + a + "' (see --help)");
    }
  }
  if (o.out.empty()) throw gvdtg::InvalidParamsError("--out DIR is required (see --help)");
  return o;
}

// One map as a tile of the montage: free white, occupied dark, doors green, room centres blue,
// the start red; tile `px` pixels on its longer side.
cv::Mat tile(const ex::GeneratedMap& m, int px) {
  const auto& g = m.grid;
  cv::Mat img(g.height(), g.width(), CV_8UC3);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const std::uint8_t v = g(x, y) == gvdtg::CellState::Free ? 255 : 40;
      img.at<cv::Vec3b>(g.height() - 1 - y, x) = cv::Vec3b(v, v, v);
    }
  const auto pix = [&](gvdtg::Point2 p) {
    return cv::Point(static_cast<int>(p.x / g.resolution()), g.height() - 1 - static_cast<int>(p.y / g.resolution()));
  };
  for (const auto& d : m.doors) cv::line(img, pix(d.a), pix(d.b), cv::Scalar(0, 170, 0), 5);
  for (const auto& r : m.rooms) cv::circle(img, pix(r.centre), 6, cv::Scalar(220, 120, 0), cv::FILLED);
  cv::circle(img, pix(m.start.position()), 12, cv::Scalar(0, 0, 230), cv::FILLED);
  const double s = static_cast<double>(px) / std::max(g.width(), g.height());
  cv::Mat small;
  cv::resize(img, small, cv::Size(), s, s, cv::INTER_AREA);
  return small;
}

void writePreview(const std::vector<ex::GeneratedMap>& maps, int columns, const std::string& path) {
  const int px = 260, pad = 24;
  const int rows = (static_cast<int>(maps.size()) + columns - 1) / columns;
  cv::Mat img(rows * (px + pad) + pad, columns * (px + 8) + 8, CV_8UC3, cv::Scalar(235, 235, 235));
  for (std::size_t k = 0; k < maps.size(); ++k) {
    const int ox = 8 + static_cast<int>(k % static_cast<std::size_t>(columns)) * (px + 8);
    const int oy = pad + static_cast<int>(k / static_cast<std::size_t>(columns)) * (px + pad);
    const cv::Mat t = tile(maps[k], px);
    t.copyTo(img(cv::Rect(ox, oy, t.cols, t.rows)));
    std::ostringstream label;
    label << maps[k].name << " " << std::lround(maps[k].grid.width() * 0.05) << "x"
          << std::lround(maps[k].grid.height() * 0.05) << "m";
    cv::putText(img, label.str(), {ox, oy - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) throw gvdtg::IoError("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::filesystem::create_directories(o.out);
    std::vector<ex::GeneratedMap> written;
    for (const std::string& f : o.families)
      for (const std::uint64_t seed : o.seeds) {
        const ex::GeneratedMap clean = ex::generateMap(f, seed);
        for (const ex::SlamVariant v : o.variants) {
          const ex::GeneratedMap m = v == ex::SlamVariant::Clean ? clean : ex::applyVariant(clean, v, seed);
          ex::MapChecks checks;
          checks.reach_025 = v == ex::SlamVariant::Clean;
          checks.wall_thickness = v != ex::SlamVariant::Speckle && v != ex::SlamVariant::All;
          checks.min_door_width_m = v == ex::SlamVariant::Clean ? 0.6 : 0.55;
          const std::vector<std::string> bad = ex::checkMap(m, checks);
          for (const std::string& b : bad) std::cerr << "make_families: " << b << "\n";
          if (!bad.empty()) return 1;
          ex::saveGeneratedMap(m, o.out);
          std::cout << m.name << ": " << m.grid.width() << "x" << m.grid.height() << " cells, free "
                    << std::lround(m.free_area_m2) << " m^2, " << m.rooms.size() << " rooms, " << m.doors.size()
                    << " doors, limit " << m.time_limit_s << " s, hash " << ex::contentHash(m.grid) << "\n";
          written.push_back(m);
        }
      }
    if (!o.preview.empty()) {
      const int columns =
          o.variants.size() > 1 ? static_cast<int>(o.variants.size()) : static_cast<int>(o.seeds.size()) * 3;
      writePreview(written, columns, o.preview);
    }
    return 0;
  } catch (const gvdtg::InvalidParamsError& e) {
    std::cerr << "make_families: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_families: " << e.what() << "\n";
    return 1;
  }
}
