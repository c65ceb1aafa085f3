// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/params_file.hpp"

#include <fstream>
#include <sstream>

#include "io/internal/param_binder.hpp"

namespace gvdtg::io {
namespace {

// One bind() per params struct: the field names of the params file, in one place.
template <typename V>
void bind(V& v, planner::ExplorerParams& p) {
  v.field("robot_radius_m", p.robot_radius_m, "robot disk radius [m]");
  v.field("denoise", p.denoise, "run the incremental denoiser (Alg. 1)");
  v.field("frontiers_on_raw", p.frontiers_on_raw, "frontier tests read the raw explored map, not the denoised one");
  v.field("reached_m", p.reached_m, "a frontier this close to the robot counts as visited [m]");
  v.field("grid_fallback", p.grid_fallback, "use grid frontiers when no GVD cell is a frontier");
  v.field("fallback_min_frontier_m", p.fallback_min_frontier_m, "smallest grid frontier group of the fallback [m]");
  v.field("uncovered_frontiers", p.uncovered_frontiers, "grid frontiers no GVD frontier covers are candidates too");
  v.field("uncovered_min_frontier_m", p.uncovered_min_frontier_m, "smallest such grid frontier group [m]");
}
template <typename V>
void bind(V& v, gvd::DenoiseParams& p) {
  v.field("window", p.window, "vote window side [cells], odd");
  v.field("vote_threshold", p.vote_threshold, "unknown -> free when the count is > this");
  v.choice("count", p.count, {{"free", gvd::VoteCount::Free}, {"known", gvd::VoteCount::Known}});
}
template <typename V>
void bind(V& v, gvd::SamplerParams& p) {
  v.field("dense_window_m", p.dense_window_m, "side of M_high around the robot [m]");
  v.field("step_high_cells", p.step_high_cells, "fine step inside M_high [cells]");
  v.field("step_low_cells", p.step_low_cells, "coarse step outside M_high [cells]");
  v.field("r_min_m", p.r_min_m, "minimum GVD radius [m]");
  v.field("r_max_m", p.r_max_m, "radius cap (lidar range) [m]");
  v.field("delta_cells", p.delta_cells, "equidistance tolerance [cells]");
  v.field("distinct_factor", p.distinct_factor, "obstacles distinct when apart > factor * d_min");
  v.field("hierarchy", p.hierarchy, "dense window on (off: fine step everywhere)");
  v.field("coverage", p.coverage, "coverage map M_c on");
  v.field("open_space_nodes", p.open_space_nodes, "nodes of radius r_max in open space");
  v.field("resample_dense_window", p.resample_dense_window, "revisit uncovered cells of M_high every cycle");
  v.field("threads", p.threads, "threads evaluating a pass's candidates (the nodes do not depend on it)");
}
template <typename V>
void bind(V& v, topology::ConnectivityParams& p) {
  v.field("cache_capacity", p.cache_capacity, "LRU connectivity cache entries");
  v.field("bucket_cells", p.bucket_cells, "invalidation bucket side [cells]");
}
template <typename V>
void bind(V& v, topology::MeanShiftParams& p) {
  v.field("quantile", p.quantile, "bandwidth quantile q of pairwise distances");
  v.field("exact_bandwidth_max_nodes", p.exact_bandwidth_max_nodes, "exact bandwidth up to this many nodes");
  v.field("bandwidth_sample_pairs", p.bandwidth_sample_pairs, "pairs sampled above that");
  v.field("bandwidth_max_m", p.bandwidth_max_m, "> 0: cap of the quantile bandwidth [m]; 0 = uncapped (paper)");
  v.field("bandwidth_tolerance", p.bandwidth_tolerance, "relative drift that triggers a full re-cluster");
  v.field("bandwidth_recheck_growth", p.bandwidth_recheck_growth, "node count growth that triggers a re-estimate");
  v.field("max_iterations", p.max_iterations, "mean-shift iterations per seed");
  v.field("convergence_epsilon_m", p.convergence_epsilon_m, "convergence step [m]");
  v.field("merge_fraction", p.merge_fraction, "merge centres closer than this * bandwidth");
  v.field("constrained", p.constrained, "connectivity constraint on (off: plain mean shift)");
  v.field("use_kdtree", p.use_kdtree, "KD-tree neighbour search (off: linear scan)");
}
template <typename V>
void bind(V& v, topology::TopoGraphParams& p) {
  v.field("join_search_radius_m", p.join_search_radius_m, "longest straight link joining components [m]");
  v.field("astar_fallback", p.astar_fallback, "bidirectional A* when no GVD link joins components");
}
template <typename V>
void bind(V& v, frontier::FrontierParams& p) {
  v.choice("test", p.test,
           {{"morphological", frontier::FrontierTest::Morphological}, {"naive", frontier::FrontierTest::Naive}});
  v.field("min_overlap_pixels", p.min_overlap_pixels, "unknown/free contact below this: not a frontier");
  v.field("max_obstacle_ratio", p.max_obstacle_ratio, "contact share next to obstacles above this: not a frontier");
  v.field("crop_margin_cells", p.crop_margin_cells, "crop = GVD disk + this margin [cells]");
}
template <typename V>
void bind(V& v, planner::ViewpointParams& p) {
  v.field("alpha", p.alpha, "weight of heading (direct) / node count (topological) terms");
  v.field("beta", p.beta, "weight of the heading term on D_e");
  v.choice("selection", p.selection,
           {{"cost", planner::Selection::CostFunction}, {"nearest", planner::Selection::Nearest}});
  v.field("tour", p.tour,
          "extension: first target minimises C + tour_weight * onward tour through the other candidates");
  v.field("tour_weight", p.tour_weight, "weight of the onward tour length");
  v.field("tour_max_candidates", p.tour_max_candidates, "only the cheapest this many candidates (by C) enter the tour");
  v.field("pocket_gain_m2", p.pocket_gain_m2,
          "> 0: stand points seeing less Unknown than this are pockets, deferred [m2]");
  v.field("pocket_range_m", p.pocket_range_m, "ray length of that visibility count [m]");
  v.field("pocket_grab_m", p.pocket_grab_m, "a pocket this close to the robot is not deferred [m]");
  v.field("switching", p.switching, "re-evaluate and switch targets every tick");
  v.field("switch_margin", p.switch_margin, "switch only when cheaper by this fraction");
  v.field("same_target_m", p.same_target_m, "a candidate this close continues the current target [m]");
  v.field("max_failures", p.max_failures, "failures before a target is blacklisted");
  v.field("blacklist_radius_m", p.blacklist_radius_m, "blacklist radius [m]");
  v.field("forgive_radius_m", p.forgive_radius_m, "map changes this close lift a blacklist entry [m]");
  v.field("forgive_min_cells", p.forgive_min_cells, "... when at least this many cells changed");
}
template <typename V>
void bind(V& v, baselines::NearestFrontierParams& p) {
  v.field("clearance_margin_m", p.clearance_margin_m, "extra inflation beyond the robot radius [m]");
  v.field("min_frontier_size_m", p.min_frontier_size_m, "smallest frontier group [m]");
  v.field("blacklist_radius_m", p.blacklist_radius_m, "blacklist radius around failed goals [m]");
  v.field("min_target_distance_m", p.min_target_distance_m,
          "frontier cells nearer the robot only when no other is left [m]");
}
template <typename V>
void bind(V& v, baselines::ExploreLiteParams& p) {
  v.field("potential_scale", p.potential_scale, "weight of the distance term");
  v.field("gain_scale", p.gain_scale, "weight of the frontier size term");
  v.field("min_frontier_size_m", p.min_frontier_size_m, "smallest frontier group [m]");
  v.field("progress_timeout_s", p.progress_timeout_s, "no progress for this long: blacklist [s]");
  v.field("blacklist_tolerance_cells", p.blacklist_tolerance_cells, "blacklist tolerance [cells]");
  v.field("explore_lite_units", p.explore_lite_units, "explore_lite's own cost units");
  v.field("clearance_margin_m", p.clearance_margin_m, "extra inflation beyond the robot radius [m]");
}

template <typename V>
void bind(V& v, sim::RobotParams& p) {
  v.field("radius_m", p.radius_m, "footprint disk radius [m], > 0");
  v.field("v_max_mps", p.v_max_mps, "forward speed limit [m/s], > 0");
  v.field("omega_max_radps", p.omega_max_radps, "turn rate limit [rad/s], > 0");
}
template <typename V>
void bind(V& v, sim::LidarParams& p) {
  v.field("fov_rad", p.fov_rad, "field of view [rad], in (0, 2pi]");
  v.field("angular_step_rad", p.angular_step_rad, "angle between beams [rad], in (0, fov]");
  v.field("range_min_m", p.range_min_m, "readings below this are dropped [m], >= 0");
  v.field("range_max_m", p.range_max_m, "maximum range [m], > range_min");
  v.field("rate_hz", p.rate_hz, "scan rate [Hz], > 0");
  v.field("noise_sigma_m", p.noise_sigma_m, "Gaussian range noise std-dev [m], >= 0");
}
template <typename V>
void bind(V& v, sim::MapperParams& p) {
  v.field("logodds_hit", p.logodds_hit, "added to the hit cell [log-odds], > 0");
  v.field("logodds_miss", p.logodds_miss, "added to each traversed cell [log-odds], < 0");
  v.field("logodds_min", p.logodds_min, "lower clamp [log-odds], < 0");
  v.field("logodds_max", p.logodds_max, "upper clamp [log-odds], > 0");
  v.field("occupied_threshold", p.occupied_threshold, "Occupied when log-odds > this");
  v.field("hit_extension_m", p.hit_extension_m, "hit cell taken this far beyond the range [m], < one cell");
}
template <typename V>
void bind(V& v, sim::FollowerParams& p) {
  v.field("lookahead_m", p.lookahead_m, "carrot distance along the path [m], > 0");
  v.field("corridor_tolerance_m", p.corridor_tolerance_m, "chord robot->carrot stays this close to the path [m]");
  v.field("rotate_enter_rad", p.rotate_enter_rad, "turn in place above this heading error [rad]");
  v.field("rotate_exit_rad", p.rotate_exit_rad, "... until it falls below this [rad]");
  v.field("rotate_gain", p.rotate_gain, "omega = gain * error while turning in place [1/s]");
  v.field("goal_tolerance_m", p.goal_tolerance_m, "goal reached within this distance [m]");
  v.field("slowdown_distance_m", p.slowdown_distance_m, "speed ramps down over this remaining length [m]");
  v.field("v_min_mps", p.v_min_mps, "floor of the ramped speed [m/s]");
  v.field("min_lookahead_m", p.min_lookahead_m, "shortest carrot when shortened for a large heading error [m]");
  v.field("arc_sagitta_m", p.arc_sagitta_m, "carrot shortened so the arc bulges at most this [m]");
  v.field("max_deviation_m", p.max_deviation_m, "hard bound on the distance from the path [m]");
  v.field("map_lookahead_m", p.map_lookahead_m, "carrot distance of map-aware corner cutting [m]; 0 = off");
  v.field("map_corridor_m", p.map_corridor_m, "... path vertices stay this close to the chord [m]");
  v.field("map_clearance_m", p.map_clearance_m, "... arc keeps this beyond the radius off Occupied [m]");
}
template <typename V>
void bind(V& v, sim::EpisodeParams& p) {
  // The seed is deliberately absent: it comes from the command line.
  v.field("dt_s", p.dt_s, "fixed simulation step [s], > 0");
  v.field("replan_period_s", p.replan_period_s, "planner called at least this often [s], >= dt");
  v.field("time_limit_s", p.time_limit_s, "exploration time limit [s] (a map's time_limit and --time-limit win)");
  v.field("coverage_target", p.coverage_target, "success when coverage >= this, in (0, 1]");
  v.field("no_progress_window_s", p.no_progress_window_s, "no progress over this long -> failure [s]");
  v.field("no_progress_distance_m", p.no_progress_distance_m, "... i.e. moved less than this [m]");
  v.field("coverage_sample_period_s", p.coverage_sample_period_s, "coverage curve period [s], >= dt");
  v.field("blocked_check_margin_m", p.blocked_check_margin_m, "path blocked check uses radius minus this [m]");
  v.field("return_home", p.return_home, "after exploring, drive back to the start");
  v.field("return_time_limit_s", p.return_time_limit_s, "time budget of the return [s]");
  v.field("return_clearance_m", p.return_clearance_m, "extra clearance of the return path [m]");
}

// The sub-sections of the section "sim".
template <typename MakeVisitor>
void forEachSimSection(sim::SimParams& p, MakeVisitor&& make) {
  make("robot", p.robot);
  make("lidar", p.lidar);
  make("mapper", p.mapper);
  make("follower", p.follower);
  make("episode", p.episode);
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
    bind(r, params);
    r.rejectUnknownKeys();
  });
  sections.insert("sim");
  if (const YAML::Node sim = root["sim"]) {
    if (!sim.IsMap()) throw InvalidParamsError(origin + ": sim must be a mapping of sub-sections");
    std::set<std::string> subs;
    forEachSimSection(out.sim, [&](const char* name, auto& params) {
      subs.insert(name);
      SectionReader r(sim[name], origin, std::string("sim.") + name);
      bind(r, params);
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
    out.sim.validate();
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError(origin + ": " + e.what());
  }
  return out;
}

ParamsFile loadParams(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("params file '" + path + "' cannot be opened (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseParams(ss.str(), path);
}

std::string dumpParams(const ParamsFile& params) {
  ParamsFile p = params;
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // enough that the shipped defaults read back (nearly) bit-exact
  out << YAML::BeginMap;
  forEachSection(p, [&](const char* name, auto& section) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    SectionWriter w(out);
    bind(w, section);
    out << YAML::EndMap;
  });
  out << YAML::Key << "sim" << YAML::Value << YAML::BeginMap;
  forEachSimSection(p.sim, [&](const char* name, auto& section) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    SectionWriter w(out);
    bind(w, section);
    out << YAML::EndMap;
  });
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string("# gvdtg params file: every key with its default. Absent keys keep the default.\n") + out.c_str() +
         "\n";
}

}  // namespace gvdtg::io
