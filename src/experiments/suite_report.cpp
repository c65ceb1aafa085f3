// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/suite_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <sstream>

namespace gvdtg::experiments {
namespace {

// splitmix64: the bootstrap must resample the same way on every machine and standard library.
std::uint64_t nextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double quantileSorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

double runTime(const sim::Metrics& m, const SuiteMapInfo& map) {
  return m.success ? m.exploration_time_s : std::max(map.time_limit_s, m.exploration_time_s);
}

// The per-map rows: each planner's medians, the best baseline, and the ratios of counted maps.
std::vector<SuiteMapRow> mapRows(const std::vector<sim::Metrics>& runs, const std::vector<SuiteMapInfo>& maps,
                                 const std::vector<std::string>& planners, const std::vector<std::string>& baselines) {
  std::vector<SuiteMapRow> rows;
  for (const SuiteMapInfo& info : maps) {
    SuiteMapRow row;
    row.map = info;
    for (const std::string& p : planners) {
      std::vector<double> times, dists;
      MapPlannerCell cell;
      for (const sim::Metrics& m : runs) {
        if (m.map != info.name || m.planner != p) continue;
        ++cell.runs;
        cell.successes += m.success ? 1 : 0;
        times.push_back(runTime(m, info));
        dists.push_back(m.distance_m);
      }
      if (cell.runs == 0) continue;
      cell.median_time_s = medianOf(times);
      cell.median_distance_m = medianOf(dists);
      row.counted = row.counted || cell.successes > 0;
      row.planners[p] = cell;
    }
    row.best_baseline_s = 0.0;
    for (const std::string& b : baselines) {
      const auto it = row.planners.find(b);
      if (it == row.planners.end()) continue;
      if (row.best_baseline_s == 0.0 || it->second.median_time_s < row.best_baseline_s) {
        row.best_baseline_s = it->second.median_time_s;
      }
    }
    if (row.counted && row.best_baseline_s > 0.0) {
      for (auto& [p, cell] : row.planners) cell.ratio = cell.median_time_s / row.best_baseline_s;
    } else {
      row.counted = false;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// A planner's figures over the rows for which `take` holds.
template <typename Take>
PlannerFigures figures(const std::string& planner, const std::vector<SuiteMapRow>& rows,
                       const std::vector<sim::Metrics>& runs, Take take) {
  PlannerFigures f;
  f.planner = planner;
  std::vector<double> ratios, over_ref;
  std::set<std::string> names;
  int wins = 0;
  for (const SuiteMapRow& row : rows) {
    if (!take(row)) continue;
    const auto it = row.planners.find(planner);
    if (it == row.planners.end()) continue;
    names.insert(row.map.name);
    f.runs += it->second.runs;
    f.successes += it->second.successes;
    if (!row.counted) continue;
    ++f.maps;
    ratios.push_back(it->second.ratio);
    wins += it->second.ratio < kWinRatio ? 1 : 0;
    if (row.map.reference_length_m > 0.0) over_ref.push_back(it->second.median_distance_m / row.map.reference_length_m);
  }
  double speed = 0.0, turning = 0.0;
  int n = 0;
  for (const sim::Metrics& m : runs) {
    if (m.planner != planner || !names.count(m.map) || m.exploration_time_s <= 0.0) continue;
    speed += m.distance_m / m.exploration_time_s;
    turning += m.motion ? m.motion->turning_in_place_s / m.exploration_time_s : 0.0;
    ++n;
  }
  for (const sim::Metrics& m : runs) {
    if (m.planner != planner || !names.count(m.map)) continue;
    ++f.end_reasons[sim::toString(m.end_reason)];
    const bool premature = m.end_reason == sim::EndReason::Stuck || m.end_reason == sim::EndReason::NoFrontier;
    f.premature_ends += premature && !m.success ? 1 : 0;
    f.collision_runs += m.collisions > 0 ? 1 : 0;
  }
  if (n > 0) {
    f.mean_speed_mps = speed / n;
    f.turning_share = turning / n;
  }
  if (!ratios.empty()) {
    f.median_ratio = medianOf(ratios);
    f.geomean_ratio = geometricMeanOf(ratios);
    const Interval m = bootstrapInterval(ratios, medianOf, kBootstrapResamples, kBootstrapSeed);
    const Interval g = bootstrapInterval(ratios, geometricMeanOf, kBootstrapResamples, kBootstrapSeed);
    f.median_ratio_lo = m.lo;
    f.median_ratio_hi = m.hi;
    f.geomean_ratio_lo = g.lo;
    f.geomean_ratio_hi = g.hi;
    f.win_rate = static_cast<double>(wins) / static_cast<double>(ratios.size());
  }
  if (!over_ref.empty()) f.distance_over_reference = medianOf(over_ref);
  return f;
}

}  // namespace

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return quantileSorted(v, 0.5);
}

double geometricMeanOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  double log_sum = 0.0;
  for (double x : v) log_sum += std::log(std::max(x, 1e-12));
  return std::exp(log_sum / static_cast<double>(v.size()));
}

Interval bootstrapInterval(const std::vector<double>& values, double (*stat)(std::vector<double>), int resamples,
                           std::uint64_t seed) {
  if (values.empty() || resamples < 1) return {};
  std::uint64_t state = seed;
  std::vector<double> stats, sample(values.size());
  stats.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    for (double& x : sample) {
      const double u = static_cast<double>(nextRandom(state) >> 11) * 0x1.0p-53;
      x = values[std::min(values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(values.size())))];
    }
    stats.push_back(stat(sample));
  }
  std::sort(stats.begin(), stats.end());
  return {quantileSorted(stats, 0.025), quantileSorted(stats, 0.975)};
}

SuiteSummary summarizeSuite(const std::vector<sim::Metrics>& runs, const std::vector<SuiteMapInfo>& maps,
                            const std::vector<std::string>& planners, const std::vector<std::string>& baselines) {
  SuiteSummary s;
  s.planners = planners;
  for (const std::string& b : baselines) {
    if (std::find(planners.begin(), planners.end(), b) != planners.end()) s.baselines.push_back(b);
  }
  s.maps = mapRows(runs, maps, planners, s.baselines);
  std::set<std::string> families;
  for (const SuiteMapRow& row : s.maps) {
    if (!row.counted) s.unsolved.push_back(row.map.name);
    families.insert(row.map.family);
  }
  for (const std::string& p : planners) {
    s.overall.push_back(figures(p, s.maps, runs, [](const SuiteMapRow&) { return true; }));
    for (const std::string& fam : families) {
      s.by_family[fam].push_back(figures(p, s.maps, runs, [&](const SuiteMapRow& r) { return r.map.family == fam; }));
    }
  }
  return s;
}

namespace {

nlohmann::ordered_json figuresJson(const PlannerFigures& f) {
  return {{"planner", f.planner},
          {"maps", f.maps},
          {"runs", f.runs},
          {"successes", f.successes},
          {"median_ratio", f.median_ratio},
          {"median_ratio_ci95", {f.median_ratio_lo, f.median_ratio_hi}},
          {"geomean_ratio", f.geomean_ratio},
          {"geomean_ratio_ci95", {f.geomean_ratio_lo, f.geomean_ratio_hi}},
          {"win_rate", f.win_rate},
          {"distance_over_reference", f.distance_over_reference},
          {"mean_speed_mps", f.mean_speed_mps},
          {"turning_share", f.turning_share},
          {"premature_ends", f.premature_ends},
          {"collision_runs", f.collision_runs},
          {"end_reasons", f.end_reasons}};
}

std::string fmt(double v, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

void figuresTable(std::ostringstream& os, const std::vector<PlannerFigures>& rows) {
  os << "| planner | maps | successes | median time ratio [95 % CI] | geo-mean ratio [95 % CI] | win rate | "
        "distance / reference | mean speed (m/s) | turning in place |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const PlannerFigures& f : rows) {
    os << "| " << f.planner << " | " << f.maps << " | " << f.successes << "/" << f.runs << " | "
       << fmt(f.median_ratio, 3) << " [" << fmt(f.median_ratio_lo, 3) << ", " << fmt(f.median_ratio_hi, 3) << "] | "
       << fmt(f.geomean_ratio, 3) << " [" << fmt(f.geomean_ratio_lo, 3) << ", " << fmt(f.geomean_ratio_hi, 3) << "] | "
       << fmt(100.0 * f.win_rate, 0) << " % | "
       << (f.distance_over_reference > 0.0 ? fmt(f.distance_over_reference, 2) : std::string("-")) << " | "
       << fmt(f.mean_speed_mps, 3) << " | " << fmt(100.0 * f.turning_share, 1) << " % |\n";
  }
}

// How the runs ended, per planner: a premature end is `stuck` or `no_frontier` below the target.
void endsTable(std::ostringstream& os, const std::vector<PlannerFigures>& rows) {
  const sim::EndReason reasons[] = {sim::EndReason::CoverageReached, sim::EndReason::TimeLimit, sim::EndReason::Stuck,
                                    sim::EndReason::NoFrontier, sim::EndReason::Collision};
  os << "\n### How the runs ended\n\n| planner | premature ends | runs with a collision |";
  for (sim::EndReason r : reasons) os << " " << sim::toString(r) << " |";
  os << "\n|---|---|---|";
  for (std::size_t i = 0; i < std::size(reasons); ++i) os << "---|";
  os << "\n";
  for (const PlannerFigures& f : rows) {
    os << "| " << f.planner << " | " << f.premature_ends << " | " << f.collision_runs << " |";
    for (sim::EndReason r : reasons) {
      const auto it = f.end_reasons.find(sim::toString(r));
      os << " " << (it == f.end_reasons.end() ? 0 : it->second) << " |";
    }
    os << "\n";
  }
}

}  // namespace

std::string suiteJson(const SuiteSummary& s) {
  nlohmann::ordered_json j;
  j["planners"] = s.planners;
  j["baselines"] = s.baselines;
  j["definitions"] = {{"ratio", "median time / the lower median time of the baselines on the same map"},
                      {"failed_run_time", "the map's time limit"},
                      {"interval", "percentile bootstrap over maps, 10000 resamples, fixed seed"},
                      {"win", "ratio < 0.97"},
                      {"premature_end", "a run that ended stuck or no_frontier below the coverage target"}};
  nlohmann::ordered_json overall = nlohmann::ordered_json::array();
  for (const PlannerFigures& f : s.overall) overall.push_back(figuresJson(f));
  j["overall"] = std::move(overall);
  nlohmann::ordered_json fams = nlohmann::ordered_json::object();
  for (const auto& [fam, rows] : s.by_family) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const PlannerFigures& f : rows) a.push_back(figuresJson(f));
    fams[fam] = std::move(a);
  }
  j["families"] = std::move(fams);
  nlohmann::ordered_json maps = nlohmann::ordered_json::array();
  for (const SuiteMapRow& row : s.maps) {
    nlohmann::ordered_json m = {{"map", row.map.name},
                                {"family", row.map.family},
                                {"counted", row.counted},
                                {"time_limit_s", row.map.time_limit_s},
                                {"best_baseline_s", row.best_baseline_s}};
    nlohmann::ordered_json ps = nlohmann::ordered_json::object();
    for (const auto& [p, c] : row.planners) {
      ps[p] = {{"runs", c.runs},
               {"successes", c.successes},
               {"median_time_s", c.median_time_s},
               {"median_distance_m", c.median_distance_m},
               {"ratio", c.ratio}};
    }
    m["planners"] = std::move(ps);
    maps.push_back(std::move(m));
  }
  j["maps"] = std::move(maps);
  j["unsolved"] = s.unsolved;
  return j.dump(2) + "\n";
}

std::string suiteMarkdown(const SuiteSummary& s) {
  std::ostringstream os;
  os << "## Suite\n\nTime ratio = a planner's median time on a map / the lower median time of ";
  for (std::size_t i = 0; i < s.baselines.size(); ++i) os << (i ? " and " : "") << s.baselines[i];
  os << " on it; a failed run counts as the time limit; intervals: percentile bootstrap over maps.\n\n";
  figuresTable(os, s.overall);
  endsTable(os, s.overall);
  for (const auto& [fam, rows] : s.by_family) {
    os << "\n### " << fam << "\n\n";
    figuresTable(os, rows);
  }
  os << "\n### Per map (median time s / successes; ratio)\n\n| map | family |";
  for (const std::string& p : s.planners) os << " " << p << " |";
  os << "\n|---|---|";
  for (std::size_t i = 0; i < s.planners.size(); ++i) os << "---|";
  os << "\n";
  for (const SuiteMapRow& row : s.maps) {
    os << "| " << row.map.name << " | " << row.map.family << " |";
    for (const std::string& p : s.planners) {
      const auto it = row.planners.find(p);
      if (it == row.planners.end()) {
        os << " - |";
        continue;
      }
      os << " " << fmt(it->second.median_time_s, 0) << " / " << it->second.successes << "/" << it->second.runs;
      os << (row.counted ? "; " + fmt(it->second.ratio, 2) : std::string()) << " |";
    }
    os << "\n";
  }
  if (!s.unsolved.empty()) {
    os << "\nNo planner succeeded on (not counted):";
    for (const std::string& m : s.unsolved) os << " " << m;
    os << "\n";
  }
  return os.str();
}

}  // namespace gvdtg::experiments
