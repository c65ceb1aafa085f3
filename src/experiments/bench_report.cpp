// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/bench_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "gvdtg/common/error.hpp"

namespace gvdtg::experiments {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError("cannot read '" + path + "'");
  return ss.str();
}

template <typename T>
T field(const nlohmann::json& j, const char* key, const std::string& origin) {
  const auto it = j.find(key);
  if (it == j.end()) throw IoError(origin + ": missing key '" + key + "'");
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw IoError(origin + ": key '" + key + "' has the wrong type");
  }
}

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
};

MeanStd meanStd(const std::vector<double>& v) {
  MeanStd r;
  if (v.empty()) return r;
  double sum = 0.0;
  for (double x : v) sum += x;
  r.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - r.mean) * (x - r.mean);
    r.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return r;
}

// Median of a non-empty list (mean of the two middle values for an even count).
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(const std::optional<double>& v, int decimals) {
  if (!v) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

std::string fmtNumber(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A CSV field: quoted when it holds a comma, quote or line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace

double defaultTimeLimitS(const OccupancyGrid& ground_truth) {
  std::size_t free = 0;
  for (int y = 0; y < ground_truth.height(); ++y) {
    for (int x = 0; x < ground_truth.width(); ++x) free += ground_truth(x, y) == CellState::Free ? 1 : 0;
  }
  const double area = static_cast<double>(free) * ground_truth.resolution() * ground_truth.resolution();
  return std::max(kTimeLimitFloorS, kTimeLimitPerFreeM2 * area);
}

sim::EndReason parseEndReason(const std::string& text) {
  for (sim::EndReason r : {sim::EndReason::CoverageReached, sim::EndReason::NoFrontier, sim::EndReason::Stuck,
                           sim::EndReason::TimeLimit, sim::EndReason::Collision}) {
    if (text == sim::toString(r)) return r;
  }
  throw IoError("unknown end_reason '" + text + "'");
}

sim::Metrics parseMetricsJson(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(origin + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw IoError(origin + ": expected a JSON object");
  sim::Metrics m;
  m.map = field<std::string>(j, "map", origin);
  m.planner = field<std::string>(j, "planner", origin);
  m.seed = field<std::uint64_t>(j, "seed", origin);
  m.success = field<bool>(j, "success", origin);
  m.coverage = field<double>(j, "coverage", origin);
  m.exploration_time_s = field<double>(j, "exploration_time_s", origin);
  m.distance_m = field<double>(j, "distance_m", origin);
  m.average_speed_mps = field<double>(j, "average_speed_mps", origin);
  m.time_limit_s = field<double>(j, "time_limit_s", origin);
  m.collisions = field<int>(j, "collisions", origin);
  m.replans = field<int>(j, "replans", origin);
  if (j.contains("own_paths")) m.own_paths = field<int>(j, "own_paths", origin);
  const auto pm = field<nlohmann::json>(j, "planning_ms", origin);
  const std::string pm_origin = origin + " planning_ms";
  m.planning_ms = {field<double>(pm, "median", pm_origin), field<double>(pm, "p95", pm_origin),
                   field<double>(pm, "max", pm_origin)};
  const auto curve = field<std::vector<std::pair<double, double>>>(j, "coverage_curve", origin);
  m.coverage_curve = curve;
  try {
    m.end_reason = parseEndReason(field<std::string>(j, "end_reason", origin));
  } catch (const IoError& e) {
    throw IoError(origin + ": " + e.what());
  }
  if (j.contains("faults")) {
    m.faults = field<std::string>(j, "faults", origin);
    m.mover_contacts = field<int>(j, "mover_contacts", origin);
    m.door_closings = field<int>(j, "door_closings", origin);
    m.scans_lost = field<int>(j, "scans_lost", origin);
    m.spurious_returns = field<int>(j, "spurious_returns", origin);
    if (j.contains("pose_corrections")) {  // optional: result folders written without these keys stay readable
      m.pose_corrections = field<int>(j, "pose_corrections", origin);
      m.pose_jumps = field<int>(j, "pose_jumps", origin);
      m.max_pose_error_m = field<double>(j, "max_pose_error_m", origin);
    }
  }
  if (j.contains("unreachable_frontiers")) {
    for (const auto& [x, y] : field<std::vector<std::pair<double, double>>>(j, "unreachable_frontiers", origin)) {
      m.unreachable_frontiers.push_back({x, y});
    }
  }
  if (j.contains("motion")) {
    const auto mo = field<nlohmann::json>(j, "motion", origin);
    const std::string mo_origin = origin + " motion";
    m.motion =
        sim::MotionBreakdown{field<double>(mo, "turning_in_place_s", mo_origin),
                             field<double>(mo, "stopped_s", mo_origin), field<double>(mo, "moving_s", mo_origin),
                             field<double>(mo, "slow_s", mo_origin), field<double>(mo, "rotation_rad", mo_origin)};
  }
  if (j.contains("return_home")) {
    const auto rh = field<nlohmann::json>(j, "return_home", origin);
    const std::string rh_origin = origin + " return_home";
    m.return_home.attempted = true;
    m.return_home.reached = field<bool>(rh, "reached", rh_origin);
    m.return_home.time_s = field<double>(rh, "time_s", rh_origin);
    m.return_home.distance_m = field<double>(rh, "distance_m", rh_origin);
    m.return_home.failure = field<std::string>(rh, "failure", rh_origin);
  }
  return m;
}

sim::Metrics readMetricsJson(const std::string& path) {
  return parseMetricsJson(readText(path), "'" + path + "'");
}

std::vector<sim::TrajectorySample> parseTrajectoryCsv(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,x,y,yaw", 0) != 0) {
    throw IoError(origin + ": expected the header 't,x,y,yaw'");
  }
  std::vector<sim::TrajectorySample> out;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    sim::TrajectorySample s;
    char tail = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf%c", &s.t, &s.x, &s.y, &s.yaw, &tail) < 4 ||
        (tail != 0 && tail != '\r')) {
      throw IoError(origin + ": line " + std::to_string(line_no) + " is not four numbers t,x,y,yaw");
    }
    out.push_back(s);
  }
  return out;
}

std::vector<sim::TrajectorySample> readTrajectoryCsv(const std::string& path) {
  return parseTrajectoryCsv(readText(path), "'" + path + "'");
}

std::vector<TableRow> summarizeRuns(const std::vector<sim::Metrics>& runs, const ReferenceLengths& reference) {
  // Order: maps by first appearance, planners by first appearance within their map.
  std::vector<std::string> maps;
  std::map<std::string, std::vector<std::string>> planners;
  std::map<std::pair<std::string, std::string>, std::vector<const sim::Metrics*>> groups;
  for (const sim::Metrics& m : runs) {
    if (std::find(maps.begin(), maps.end(), m.map) == maps.end()) maps.push_back(m.map);
    auto& pl = planners[m.map];
    if (std::find(pl.begin(), pl.end(), m.planner) == pl.end()) pl.push_back(m.planner);
    groups[{m.map, m.planner}].push_back(&m);
  }
  std::vector<TableRow> rows;
  for (const std::string& map : maps) {
    for (const std::string& planner : planners[map]) {
      TableRow r;
      r.map = map;
      r.planner = planner;
      std::vector<double> times, dists, speeds, planning, turning, rotation_per_m;
      double coverage_sum = 0.0;
      double time_all_sum = 0.0;
      const auto ref = reference.find(map);
      for (const sim::Metrics* m : groups[{map, planner}]) {
        ++r.runs;
        r.time_limit_s = std::max(r.time_limit_s, m->time_limit_s);
        coverage_sum += m->coverage;
        time_all_sum += m->exploration_time_s;
        planning.push_back(m->planning_ms.median);
        if (m->motion) {
          turning.push_back(m->motion->turning_in_place_s);
          if (m->distance_m > 0.0) rotation_per_m.push_back(m->motion->rotation_rad / m->distance_m);
        }
        if (!m->success) continue;
        ++r.successes;
        times.push_back(m->exploration_time_s);
        dists.push_back(m->distance_m);
        speeds.push_back(m->average_speed_mps);
      }
      if (r.successes > 0) {
        const MeanStd t = meanStd(times), d = meanStd(dists), v = meanStd(speeds);
        r.time_mean_s = t.mean;
        r.time_std_s = t.std;
        r.distance_mean_m = d.mean;
        r.distance_std_m = d.std;
        r.speed_mean_mps = v.mean;
        if (ref != reference.end() && ref->second > 0.0) r.reference_ratio_mean = d.mean / ref->second;
      }
      r.coverage_mean = coverage_sum / static_cast<double>(r.runs);
      r.time_all_mean_s = time_all_sum / static_cast<double>(r.runs);
      if (!turning.empty()) r.turning_in_place_mean_s = meanStd(turning).mean;
      if (!rotation_per_m.empty()) r.rotation_per_m_mean = meanStd(rotation_per_m).mean;
      r.planning_ms_median = median(planning);
      rows.push_back(r);
    }
  }
  return rows;
}

std::string resultsCsv(const std::vector<sim::Metrics>& runs, const ReferenceLengths& reference) {
  std::string out =
      "map,planner,seed,success,coverage,time_s,distance_m,average_speed_mps,time_limit_s,collisions,"
      "planning_ms_median,planning_ms_p95,planning_ms_max,end_reason,reference_ratio,turning_in_place_s,rotation_rad,"
      "faults,mover_contacts\n";
  for (const sim::Metrics& m : runs) {
    const auto ref = reference.find(m.map);
    const std::string ratio =
        ref != reference.end() && ref->second > 0.0 ? fmtNumber(m.distance_m / ref->second, 3) : std::string();
    out += csvField(m.map) + ',' + csvField(m.planner) + ',' + std::to_string(m.seed) + ',' + (m.success ? "1" : "0") +
           ',' + fmtNumber(m.coverage, 4) + ',' + fmtNumber(m.exploration_time_s, 1) + ',' +
           fmtNumber(m.distance_m, 2) + ',' + fmtNumber(m.average_speed_mps, 3) + ',' + fmtNumber(m.time_limit_s, 1) +
           ',' + std::to_string(m.collisions) + ',' + fmtNumber(m.planning_ms.median, 2) + ',' +
           fmtNumber(m.planning_ms.p95, 2) + ',' + fmtNumber(m.planning_ms.max, 2) + ',' + sim::toString(m.end_reason) +
           ',' + ratio + ',' + (m.motion ? fmtNumber(m.motion->turning_in_place_s, 1) : std::string()) + ',' +
           (m.motion ? fmtNumber(m.motion->rotation_rad, 1) : std::string()) + ',' + csvField(m.faults) + ',' +
           (m.faults.empty() ? std::string() : std::to_string(m.mover_contacts)) + '\n';
  }
  return out;
}

std::string faultsSummary(const std::vector<sim::Metrics>& runs) {
  std::map<std::string, std::pair<int, double>> sets;  // fault set -> runs, exploration hours
  int contacts = 0;
  double hours = 0.0;
  for (const sim::Metrics& m : runs) {
    if (m.faults.empty()) continue;
    auto& s = sets[m.faults];
    ++s.first;
    s.second += m.exploration_time_s / 3600.0;
    contacts += m.mover_contacts;
    hours += m.exploration_time_s / 3600.0;
  }
  if (sets.empty()) return {};
  std::string out = "Faults (sim.faults, docs/simulator.md):";
  for (const auto& [set, n] : sets) out += " " + set + " in " + std::to_string(n.first) + " run(s);";
  out += " mover contacts: " + std::to_string(contacts) + " in " + fmtNumber(hours, 2) + " h of exploration";
  if (hours > 0.0) out += " (" + fmtNumber(contacts / hours, 1) + " per hour)";
  return out + ".\n\n";
}

bool isAblationPreset(const std::string& planner) {
  return planner.rfind("gvdtg-", 0) == 0;
}

std::string tableMarkdown(const std::vector<TableRow>& rows) {
  std::vector<const TableRow*> main_rows, ablation_rows;
  for (const TableRow& r : rows) (isAblationPreset(r.planner) ? ablation_rows : main_rows).push_back(&r);
  // The map's name on the first of its rows, blank on the others (the paper's layout).
  auto sceneCell = [&](std::size_t i) {
    return i == 0 || main_rows[i]->map != main_rows[i - 1]->map ? main_rows[i]->map : std::string();
  };
  std::string out;
  if (!main_rows.empty() || ablation_rows.empty()) {
    out +=
        "| Scene | Method | Exploration time avg (s) | std (s) | Movement distance avg (m) | std (m) | "
        "Average speed (m/s) | Time limit (s) | Success number | Distance / reference |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (std::size_t i = 0; i < main_rows.size(); ++i) {
      const TableRow* r = main_rows[i];
      out += "| " + sceneCell(i) + " | " + r->planner + " | " + fmt(r->time_mean_s, 1) + " | " + fmt(r->time_std_s, 1) +
             " | " + fmt(r->distance_mean_m, 2) + " | " + fmt(r->distance_std_m, 2) + " | " +
             fmt(r->speed_mean_mps, 2) + " | " + fmtNumber(r->time_limit_s, 0) + " | " + std::to_string(r->successes) +
             "/" + std::to_string(r->runs) + " | " + fmt(r->reference_ratio_mean, 2) + " |\n";
    }
  }
  const bool motion = std::any_of(main_rows.begin(), main_rows.end(),
                                  [](const TableRow* r) { return r->turning_in_place_mean_s.has_value(); });
  if (motion) {
    out +=
        "\n## Where the time went\n\n"
        "Over all runs, failures included (their time is the time they ended at). Turning in place: "
        "steps slower than 0.03 m/s that turn (metrics.json \"motion\").\n\n"
        "| Scene | Method | Time, all runs (s) | Final coverage | Turning in place (s) | Rotation per metre (rad/m) |\n"
        "|---|---|---:|---:|---:|---:|\n";
    for (std::size_t i = 0; i < main_rows.size(); ++i) {
      const TableRow* r = main_rows[i];
      out += "| " + sceneCell(i) + " | " + r->planner + " | " + fmtNumber(r->time_all_mean_s, 1) + " | " +
             fmtNumber(r->coverage_mean, 3) + " | " + fmt(r->turning_in_place_mean_s, 1) + " | " +
             fmt(r->rotation_per_m_mean, 2) + " |\n";
    }
  }
  if (ablation_rows.empty()) return out;

  if (!out.empty()) out += "\n";
  out +=
      "## Ablations of gvdtg\n\n"
      "Each preset switches one part of GVD-TG off (src/planner/factory.cpp). Time and distance over the "
      "successful runs; coverage and planning time over all runs.\n\n"
      "| Scene | Variant | Success number | Exploration time avg (s) | std (s) | Movement distance avg (m) | "
      "std (m) | Time vs gvdtg | Final coverage | Planning ms (median) | Time limit (s) |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::vector<std::string> maps;
  for (const TableRow* r : ablation_rows)
    if (std::find(maps.begin(), maps.end(), r->map) == maps.end()) maps.push_back(r->map);
  for (const std::string& map : maps) {
    const TableRow* full = nullptr;
    for (const TableRow* r : main_rows)
      if (r->map == map && r->planner == "gvdtg") full = r;
    std::vector<const TableRow*> group;
    if (full) group.push_back(full);
    for (const TableRow* r : ablation_rows)
      if (r->map == map) group.push_back(r);
    for (const TableRow* r : group) {
      std::optional<double> vs;
      if (r != full && full && full->time_mean_s && r->time_mean_s && *full->time_mean_s > 0.0) {
        vs = 100.0 * (*r->time_mean_s - *full->time_mean_s) / *full->time_mean_s;
      }
      std::string vs_text = r == full ? std::string("(reference)") : fmt(vs, 1);
      if (vs && *vs >= 0.0) vs_text = "+" + vs_text;
      if (vs) vs_text += " %";
      out += "| " + (r == group.front() ? map : std::string()) + " | " + r->planner + " | " +
             std::to_string(r->successes) + "/" + std::to_string(r->runs) + " | " + fmt(r->time_mean_s, 1) + " | " +
             fmt(r->time_std_s, 1) + " | " + fmt(r->distance_mean_m, 2) + " | " + fmt(r->distance_std_m, 2) + " | " +
             vs_text + " | " + fmtNumber(r->coverage_mean, 3) + " | " + fmtNumber(r->planning_ms_median, 1) + " | " +
             fmtNumber(r->time_limit_s, 0) + " |\n";
    }
  }
  return out;
}

}  // namespace gvdtg::experiments
