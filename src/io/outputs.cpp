// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/outputs.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

#include "gvdtg/io/map_io.hpp"

namespace gvdtg::io {
namespace {

// Puts arrays that hold no array or object on one line ("[1.0, 0.5]"), as a person would write
// the coverage curve, keeping the rest of the indented layout.
std::string compactNumberArrays(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '[') {
      const std::size_t close = text.find_first_of("[]{}\"", i + 1);
      if (close != std::string::npos && text[close] == ']') {
        out.push_back('[');
        bool gap = false;
        for (std::size_t k = i + 1; k < close; ++k) {
          const char ch = text[k];
          if (ch == '\n' || ch == ' ') {
            gap = true;
            continue;
          }
          if (gap && out.back() == ',') out.push_back(' ');
          gap = false;
          out.push_back(ch);
        }
        out.push_back(']');
        i = close;
        continue;
      }
    }
    out.push_back(text[i]);
  }
  return out;
}

}  // namespace

std::string metricsJson(const sim::Metrics& m) {
  nlohmann::ordered_json j;
  j["map"] = m.map;
  j["planner"] = m.planner;
  j["seed"] = m.seed;
  j["success"] = m.success;
  j["coverage"] = m.coverage;
  j["exploration_time_s"] = m.exploration_time_s;
  j["distance_m"] = m.distance_m;
  j["average_speed_mps"] = m.average_speed_mps;
  j["time_limit_s"] = m.time_limit_s;
  j["collisions"] = m.collisions;
  j["replans"] = m.replans;
  if (m.own_paths > 0) j["own_paths"] = m.own_paths;
  j["planning_ms"] = {{"median", m.planning_ms.median}, {"p95", m.planning_ms.p95}, {"max", m.planning_ms.max}};
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (const auto& [t, c] : m.coverage_curve) curve.push_back({t, c});
  j["coverage_curve"] = std::move(curve);
  j["end_reason"] = sim::toString(m.end_reason);
  if (!m.end_detail.empty()) j["end_detail"] = m.end_detail;
  if (m.motion) {
    j["motion"] = {{"turning_in_place_s", m.motion->turning_in_place_s},
                   {"stopped_s", m.motion->stopped_s},
                   {"moving_s", m.motion->moving_s},
                   {"slow_s", m.motion->slow_s},
                   {"rotation_rad", m.motion->rotation_rad}};
  }
  if (!m.layer_counts.empty()) {
    // One row per simulated second at most: [t, gvd_nodes, topo_nodes, frontiers].
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    double next_t = 0.0;
    for (const auto& c : m.layer_counts) {
      if (c.t_s + 1e-9 < next_t) continue;
      rows.push_back({c.t_s, c.gvd_nodes, c.topo_nodes, c.frontiers});
      next_t = c.t_s + 1.0;
    }
    j["layer_counts"] = std::move(rows);
  }
  if (m.end_reason == sim::EndReason::Stuck) {
    nlohmann::ordered_json u = nlohmann::ordered_json::array();
    for (const Point2& p : m.unreachable_frontiers) u.push_back({p.x, p.y});
    j["unreachable_frontiers"] = std::move(u);
  }
  if (!m.frontiers_left.empty()) {
    nlohmann::ordered_json fl = nlohmann::ordered_json::array();
    for (const FrontierLeft& f : m.frontiers_left) {
      fl.push_back({{"x", f.at.x}, {"y", f.at.y}, {"size_m", f.size_m}, {"why", f.why}});
    }
    j["frontiers_left"] = std::move(fl);
  }
  if (!m.faults.empty()) {
    j["faults"] = m.faults;
    j["mover_contacts"] = m.mover_contacts;
    j["door_closings"] = m.door_closings;
    j["scans_lost"] = m.scans_lost;
    j["spurious_returns"] = m.spurious_returns;
    j["pose_corrections"] = m.pose_corrections;
    j["pose_jumps"] = m.pose_jumps;
    j["max_pose_error_m"] = m.max_pose_error_m;
  }
  if (m.return_home.attempted) {
    j["return_home"] = {{"reached", m.return_home.reached},
                        {"time_s", m.return_home.time_s},
                        {"distance_m", m.return_home.distance_m},
                        {"failure", m.return_home.failure}};
  }
  return compactNumberArrays(j.dump(2)) + std::string(1, '\n');
}

std::string trajectoryCsv(const std::vector<sim::TrajectorySample>& trajectory) {
  std::string out = "t,x,y,yaw\n";
  out.reserve(out.size() + trajectory.size() * 40);
  char line[128];
  for (const auto& s : trajectory) {
    const int n = std::snprintf(line, sizeof line, "%.3f,%.6f,%.6f,%.6f\n", s.t, s.x, s.y, s.yaw);
    out.append(line, static_cast<std::size_t>(n));
  }
  return out;
}

void writeMetricsJson(const std::string& path, const sim::Metrics& m) {
  writeFileAtomic(path, metricsJson(m));
}

void writeTrajectoryCsv(const std::string& path, const std::vector<sim::TrajectorySample>& trajectory) {
  writeFileAtomic(path, trajectoryCsv(trajectory));
}

}  // namespace gvdtg::io
