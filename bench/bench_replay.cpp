// SPDX-License-Identifier: BSD-3-Clause
// Replay benchmark of the planning cycle (docs/PERFORMANCE.md). Not a Google Benchmark: one run
// records a real `gvdtg` exploration (every plan() call: pose, the map change since the previous
// call as a sparse delta, the mapper's changed box, and every reportFailure()), then replays the
// same calls into a fresh planner (same params and seed, so it takes the same decisions; checked)
// and times each cycle per stage. On evenly spaced cycles it also times, on the same map and pose,
// (a) a fresh planner: every stage recomputed from scratch, and (b) explore-lite's full-map
// frontier BFS. Reports median / p95 / max, the ratios, the simulator speed of the recording run,
// and the heap held by the replayed planner at the end.
//
//   bench_replay --map maps/S4.yaml [--time-limit S] [--samples N] [--csv FILE] [--plot PNG] [--stage-plot PNG]
//   [--no-hint]
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gvdtg/baselines/explore_lite.hpp"
#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"
#include "gvdtg/sim/episode.hpp"

namespace {

// Bytes the allocator has handed out: small blocks (uordblks) and the large ones it maps on their
// own (hblkhd), such as grid-sized arrays, which uordblks alone leaves out.
std::size_t heapInUse() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

using namespace gvdtg;
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Cycle {
  Pose2 robot;
  double t_s = 0.0;
  std::optional<CellRect> changed;
  std::vector<std::pair<std::uint32_t, CellState>> delta;  // cells changed since the previous call
  std::vector<std::pair<Point2, std::string>> failures;    // reportFailure() calls before this one
  PlanStatus status = PlanStatus::Done;
  Point2 goal{};
};

// Wraps the live planner and records what it is given.
class Recorder final : public ExplorationPlanner {
 public:
  explicit Recorder(ExplorationPlanner& inner) : inner_(inner) {}
  Plan plan(const PlanRequest& req) override {
    const auto t0 = Clock::now();
    Cycle c;
    c.robot = req.robot;
    c.t_s = req.time_s;
    c.changed = req.changed;
    const MapDelta d =
        (req.changed && !prev_.empty()) ? diffWithin(prev_, req.map, *req.changed) : diff(prev_, req.map);
    if (prev_.empty()) prev_ = OccupancyGrid(req.map.width(), req.map.height(), req.map.resolution(), req.map.origin());
    for (const std::size_t i : d.changed) {
      c.delta.emplace_back(static_cast<std::uint32_t>(i), req.map[i]);
      prev_[i] = req.map[i];
    }
    c.failures = std::move(pending_);
    pending_.clear();
    overhead_ms_ += msSince(t0);
    const auto t1 = Clock::now();
    Plan p = inner_.plan(req);
    planner_ms_ += msSince(t1);
    c.status = p.status;
    c.goal = p.goal;
    cycles_.push_back(std::move(c));
    return p;
  }
  std::string_view name() const override { return inner_.name(); }
  void reportFailure(Point2 goal, const std::string& reason) override {
    pending_.emplace_back(goal, reason);
    inner_.reportFailure(goal, reason);
  }
  // A recording has no place for a reset; an episode never asks for one.
  void reset() override { throw std::logic_error("bench_replay: the recorded episode reset its planner"); }
  std::vector<Cycle>& cycles() { return cycles_; }
  double overheadMs() const { return overhead_ms_; }
  double plannerMs() const { return planner_ms_; }

 private:
  ExplorationPlanner& inner_;
  OccupancyGrid prev_;
  std::vector<Cycle> cycles_;
  std::vector<std::pair<Point2, std::string>> pending_;
  double overhead_ms_ = 0.0;
  double planner_ms_ = 0.0;
};

struct Stats {
  double median = 0, p95 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.p95 = v[std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n))), 1, n) - 1];
  s.max = v.back();
  return s;
}

struct Row {
  planner::CycleTimings inc;  // per stage, incremental
  double inc_ms = 0;          // wall time of plan(), incremental
  double explored_m2 = 0;     // explored free area
  std::size_t gvd_nodes = 0;
  std::size_t candidates = 0, proposals = 0;  // GVD sampler: lattice cells evaluated, proposals
  double full_ms = -1;                        // sampled cycles only
  planner::CycleTimings full;
  double bfs_ms = -1;
};

// The default params, or the planner sections of a params file (gvdtg print-params).
planner::GvdtgParams plannerParams(const std::string& config, double radius) {
  planner::GvdtgParams p = config.empty() ? planner::GvdtgParams{} : io::loadParams(config).gvdtg;
  p.explorer.robot_radius_m = radius;
  return p;
}

// The plots' shared pieces: the frame (900 x 520, plot area), running medians, x ticks, and the
// title with both axis labels.
struct PlotFrame {
  static constexpr int W = 900, H = 520, L = 70, R = 20, T = 40, B = 55;
  cv::Mat img{H, W, CV_8UC3, cv::Scalar(255, 255, 255)};
  cv::Rect area{L, T, W - L - R, H - T - B};
};

// The median of get(row) over the window of rows i - half .. i + half (clipped), for every i.
template <class Get>
std::vector<double> runningMedians(const std::vector<Row>& rows, std::size_t half, Get get) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<double> w;
    for (std::size_t j = i >= half ? i - half : 0; j < std::min(rows.size(), i + half + 1); ++j)
      w.push_back(get(rows[j]));
    out.push_back(stats(w).median);
  }
  return out;
}

// Explored-area ticks along the bottom edge; px(x) is the point of area x on that edge.
template <class Px>
void drawAreaTicks(cv::Mat& img, double xmax, Px px) {
  const double xstep = xmax > 4000 ? 1000 : xmax > 400 ? 100 : 50;
  for (double x = 0; x <= xmax; x += xstep) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x);
    cv::putText(img, buf, px(x) + cv::Point(-12, 18), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
}

void finishPlot(PlotFrame& f, const std::string& title, const std::string& ylabel, const std::string& path) {
  const cv::Scalar black(0, 0, 0);
  cv::rectangle(f.img, f.area, black, 1);
  cv::putText(f.img, title, {PlotFrame::L, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1, cv::LINE_AA);
  cv::putText(f.img, "explored free area (m^2)", {PlotFrame::L + f.area.width / 2 - 90, PlotFrame::H - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::Mat ylab(20, 240, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(ylab, ylabel, {2, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::rotate(ylab, ylab, cv::ROTATE_90_COUNTERCLOCKWISE);
  ylab.copyTo(f.img(cv::Rect(4, PlotFrame::T + f.area.height / 2 - 120, 20, 240)));
  cv::imwrite(path, f.img);
}

// Cycle time against explored area: every incremental cycle (grey), its running median over 51
// cycles (black), full recomputation (red) and explore-lite BFS (blue) on the sampled cycles. Log y.
void plot(const std::vector<Row>& rows, const std::string& title, const std::string& path) {
  PlotFrame f;
  cv::Mat& img = f.img;
  const cv::Rect& area = f.area;
  double xmax = 1.0, ymin = 0.1, ymax = 10.0;
  for (const Row& r : rows) {
    xmax = std::max(xmax, r.explored_m2);
    ymax = std::max({ymax, r.inc_ms, r.full_ms, r.bfs_ms});
  }
  ymax = std::pow(10.0, std::ceil(std::log10(ymax)));
  auto px = [&](double x, double y) {
    const double fy = (std::log10(std::max(y, ymin)) - std::log10(ymin)) / (std::log10(ymax) - std::log10(ymin));
    return cv::Point(area.x + static_cast<int>(x / xmax * area.width),
                     area.y + area.height - static_cast<int>(fy * area.height));
  };
  const cv::Scalar black(0, 0, 0), grey(170, 170, 170), red(40, 40, 220), blue(200, 90, 20);
  for (double y = ymin; y <= ymax * 1.001; y *= 10) {
    cv::line(img, px(0, y), px(xmax, y), cv::Scalar(225, 225, 225));
    char buf[32];
    std::snprintf(buf, sizeof buf, y < 1 ? "%.1f" : "%.0f", y);
    cv::putText(img, buf, px(0, y) + cv::Point(-48, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, black, 1, cv::LINE_AA);
  }
  drawAreaTicks(img, xmax, [&](double x) { return px(x, ymin); });
  for (const Row& r : rows) cv::circle(img, px(r.explored_m2, r.inc_ms), 1, grey, cv::FILLED);
  const std::vector<double> running = runningMedians(rows, 25, [](const Row& r) { return r.inc_ms; });
  std::vector<cv::Point> med;
  for (std::size_t i = 0; i < rows.size(); ++i) med.push_back(px(rows[i].explored_m2, running[i]));
  cv::polylines(img, med, false, black, 2, cv::LINE_AA);
  for (const Row& r : rows) {
    if (r.full_ms >= 0) cv::drawMarker(img, px(r.explored_m2, r.full_ms), red, cv::MARKER_SQUARE, 8, 2);
    if (r.bfs_ms >= 0) cv::drawMarker(img, px(r.explored_m2, r.bfs_ms), blue, cv::MARKER_TRIANGLE_UP, 9, 2);
  }
  // Legend.
  int ly = PlotFrame::T + 15;
  auto legend = [&](const char* text, const cv::Scalar& c, int kind) {
    const cv::Point p(area.x + 15, ly);
    if (kind == 0) cv::line(img, p + cv::Point(-8, 0), p + cv::Point(8, 0), c, 2);
    if (kind == 1) cv::circle(img, p, 2, c, cv::FILLED);
    if (kind == 2) cv::drawMarker(img, p, c, cv::MARKER_SQUARE, 8, 2);
    if (kind == 3) cv::drawMarker(img, p, c, cv::MARKER_TRIANGLE_UP, 9, 2);
    cv::putText(img, text, p + cv::Point(14, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, black, 1, cv::LINE_AA);
    ly += 18;
  };
  legend("incremental gvdtg cycle", grey, 1);
  legend("  running median (51 cycles)", black, 0);
  legend("full recomputation (fresh planner)", red, 2);
  legend("explore-lite full-map frontier BFS", blue, 3);
  finishPlot(f, title, "planning cycle (ms, log)", path);
}

// Per-stage running medians (101 cycles) against explored area, linear y: where a cycle's time
// goes as the map grows.
void plotStages(const std::vector<Row>& rows, const std::string& title, const std::string& path) {
  PlotFrame f;
  cv::Mat& img = f.img;
  const cv::Rect& area = f.area;
  struct Series {
    const char* name;
    cv::Scalar colour;
    double (*get)(const Row&);
    std::vector<double> med;
  };
  std::vector<Series> series{
      {"plan() wall", cv::Scalar(0, 0, 0), [](const Row& r) { return r.inc_ms; }, {}},
      {"gvd", cv::Scalar(40, 40, 220), [](const Row& r) { return r.inc.gvd_ms; }, {}},
      {"selection", cv::Scalar(200, 90, 20), [](const Row& r) { return r.inc.selection_ms; }, {}},
      {"clustering", cv::Scalar(40, 160, 40), [](const Row& r) { return r.inc.clustering_ms; }, {}},
      {"graph", cv::Scalar(160, 40, 160), [](const Row& r) { return r.inc.graph_ms; }, {}},
      {"frontier", cv::Scalar(0, 150, 220), [](const Row& r) { return r.inc.frontier_ms; }, {}},
  };
  double xmax = 1.0, ymax = 0.5;
  for (Series& s : series) {
    s.med = runningMedians(rows, 50, s.get);
    for (const double m : s.med) ymax = std::max(ymax, m);
  }
  for (const Row& r : rows) xmax = std::max(xmax, r.explored_m2);
  ymax = std::ceil(ymax * 1.25);
  auto px = [&](double x, double y) {
    return cv::Point(area.x + static_cast<int>(x / xmax * area.width),
                     area.y + area.height - static_cast<int>(y / ymax * area.height));
  };
  const cv::Scalar black(0, 0, 0);
  for (double y = 0; y <= ymax + 1e-9; y += ymax > 8 ? 2.0 : 1.0) {
    cv::line(img, px(0, y), px(xmax, y), cv::Scalar(225, 225, 225));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", y);
    cv::putText(img, buf, px(0, y) + cv::Point(-30, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, black, 1, cv::LINE_AA);
  }
  drawAreaTicks(img, xmax, [&](double x) { return px(x, 0.0); });
  int ly = PlotFrame::T + 15;
  for (const Series& s : series) {
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < rows.size(); ++i) line.push_back(px(rows[i].explored_m2, s.med[i]));
    cv::polylines(img, line, false, s.colour, 2, cv::LINE_AA);
    const cv::Point p(area.x + 15, ly);
    cv::line(img, p + cv::Point(-8, 0), p + cv::Point(8, 0), s.colour, 2);
    cv::putText(img, s.name, p + cv::Point(14, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, black, 1, cv::LINE_AA);
    ly += 18;
  }
  finishPlot(f, title, "running median, 101 cycles (ms)", path);
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_path, csv, plot_path, stage_plot_path, config;
  std::optional<double> time_limit;
  int samples = 30;
  bool hint = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--map")
      map_path = next();
    else if (a == "--time-limit")
      time_limit = std::stod(next());
    else if (a == "--samples")
      samples = std::stoi(next());
    else if (a == "--csv")
      csv = next();
    else if (a == "--plot")
      plot_path = next();
    else if (a == "--stage-plot")
      stage_plot_path = next();
    else if (a == "--no-hint")
      hint = false;
    else if (a == "--config")
      config = next();
    else {
      std::fprintf(stderr,
                   "usage: bench_replay --map YAML [--time-limit S] [--samples N] [--csv FILE] [--plot PNG] "
                   "[--stage-plot PNG] [--no-hint]"
                   " [--config PARAMS_YAML]\n");
      return 2;
    }
  }
  if (map_path.empty()) {
    std::fprintf(stderr, "bench_replay: --map is required\n");
    return 2;
  }
  const io::LoadedMap map = io::loadMap(map_path);
  sim::SimParams sp;
  sp.episode.seed = 1;
  sp.episode.time_limit_s = time_limit.value_or(map.meta.time_limit_s.value_or(500.0));
  const planner::GvdtgParams params = plannerParams(config, sp.robot.radius_m);

  // 1. The live run, recorded.
  std::vector<Cycle> cycles;
  double sim_s = 0, wall_s = 0, rec_overhead_ms = 0, live_planner_ms = 0, coverage = 0;
  {
    planner::GvdtgPlanner live(params, 1);
    Recorder rec(live);
    const auto t0 = Clock::now();
    const sim::EpisodeResult r = sim::runEpisode(map.grid, *map.meta.start, rec, sp, {map.name, "gvdtg"});
    wall_s = msSince(t0) / 1000.0;
    sim_s = r.metrics.exploration_time_s;
    coverage = r.metrics.coverage;
    rec_overhead_ms = rec.overheadMs();
    live_planner_ms = rec.plannerMs();
    cycles = std::move(rec.cycles());
    std::printf("recorded %s: %zu plan calls, %.0f s simulated, coverage %.1f%%, end %s\n", map.name.c_str(),
                cycles.size(), sim_s, 100 * coverage, sim::toString(r.metrics.end_reason));
  }
  const double sim_wall = wall_s - rec_overhead_ms / 1000.0;
  std::printf(
      "simulator: %.1f s wall (recorder overhead %.2f s excluded), %.1f simulated s per wall s; planner %.1f%% of it\n",
      sim_wall, rec_overhead_ms / 1000.0, sim_s / sim_wall, 100.0 * live_planner_ms / 1000.0 / sim_wall);

  // 2. Replay.
  const std::size_t n = cycles.size();
  const std::size_t every = std::max<std::size_t>(1, n / static_cast<std::size_t>(std::max(1, samples)));
  std::vector<Row> rows(n);
  OccupancyGrid m(map.grid.width(), map.grid.height(), map.grid.resolution(), map.grid.origin());
  const double cell_m2 = m.resolution() * m.resolution();
  std::size_t free_cells = 0, same = 0;
  const std::size_t heap0 = heapInUse();
  auto inc = std::make_unique<planner::GvdtgPlanner>(params, 1);
  for (std::size_t i = 0; i < n; ++i) {
    Cycle& c = cycles[i];
    for (const auto& [idx, s] : c.delta) {
      free_cells -= m[idx] == CellState::Free;
      free_cells += s == CellState::Free;
      m[idx] = s;
    }
    for (const auto& [goal, reason] : c.failures) inc->reportFailure(goal, reason);
    Row& row = rows[i];
    row.explored_m2 = static_cast<double>(free_cells) * cell_m2;
    const std::optional<CellRect> changed = hint ? c.changed : std::nullopt;
    auto t0 = Clock::now();
    // A driver that draws nothing: no map-sized debug layers (PlanRequest::debug_layers).
    const Plan p = inc->plan(PlanRequest{m, c.robot, c.t_s, changed, false});
    row.inc_ms = msSince(t0);
    row.inc = inc->lastTimings();
    row.gvd_nodes = p.debug.count("gvd_nodes");
    row.candidates = inc->sampler().lastStats().candidates;
    row.proposals = inc->sampler().lastStats().proposals;
    same += p.status == c.status && (p.status != PlanStatus::Goal || distance(p.goal, c.goal) < 1e-12);
    if (i % every == every / 2 || i + 1 == n) {
      {
        planner::GvdtgPlanner full(params, 1);
        t0 = Clock::now();
        (void)full.plan(PlanRequest{m, c.robot, c.t_s, std::nullopt, false});
        row.full_ms = msSince(t0);
        row.full = full.lastTimings();
      }
      // explore-lite's search allocates its full-map arrays per call, and their cost depends on
      // the allocator's state (fresh pages or reused heap): the faster of two calls, each on a
      // fresh instance, so the ratio is against the BFS's best case.
      for (int k = 0; k < 2; ++k) {
        baselines::ExploreLite bfs;
        t0 = Clock::now();
        (void)bfs.plan(PlanRequest{m, c.robot, c.t_s, std::nullopt, false});
        const double ms = msSince(t0);
        row.bfs_ms = k == 0 ? ms : std::min(row.bfs_ms, ms);
      }
    }
  }
  const std::size_t heap1 = heapInUse();
  std::printf("planner state at the end: %zu GVD nodes, %zu graph edges, %zu cached connectivity pairs\n",
              inc->sampler().size(), inc->graph().edgeCount(), inc->oracle().cacheSize());
  {
    const topology::ConnectivityStats& cs = inc->oracle().stats();
    std::printf("connectivity queries over the replay: %llu (hit rate %.3f, %llu stale, %llu evicted)\n",
                static_cast<unsigned long long>(cs.hits + cs.misses), cs.hitRate(),
                static_cast<unsigned long long>(cs.invalidations), static_cast<unsigned long long>(cs.lru_evictions));
  }
  {
    const topology::DistanceCache::SearchCounts& sc = inc->tourDistanceCache().searchCounts();
    std::printf(
        "tour distance searches over the replay: %zu run, %zu answered by a kept search (%.1f %%)\n", sc.searched,
        sc.reused,
        100.0 * static_cast<double>(sc.reused) / std::max<double>(1, static_cast<double>(sc.searched + sc.reused)));
  }
  const std::size_t explored_free = free_cells;
  const std::size_t known = m.size() - m.count(CellState::Unknown);
  inc.reset();

  std::printf("replay: %zu/%zu cycles took the recorded decision%s\n", same, n, hint ? "" : " (no changed-box hint)");
  auto col = [&](auto get) {
    std::vector<double> v;
    for (const Row& r : rows) v.push_back(get(r));
    return stats(v);
  };
  auto colSampled = [&](auto get) {
    std::vector<double> v;
    for (const Row& r : rows)
      if (r.full_ms >= 0) v.push_back(get(r));
    return stats(v);
  };
  struct StageCol {
    const char* name;
    double planner::CycleTimings::*f;
  };
  const StageCol stages[] = {{"diff", &planner::CycleTimings::diff_ms},
                             {"denoise", &planner::CycleTimings::denoise_ms},
                             {"gvd", &planner::CycleTimings::gvd_ms},
                             {"connectivity", &planner::CycleTimings::connectivity_ms},
                             {"clustering", &planner::CycleTimings::clustering_ms},
                             {"graph", &planner::CycleTimings::graph_ms},
                             {"frontier", &planner::CycleTimings::frontier_ms},
                             {"selection", &planner::CycleTimings::selection_ms},
                             {"total (stages)", &planner::CycleTimings::total_ms}};
  const auto sampled = std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.full_ms >= 0; });
  std::printf("\n%s, %zu cycles (%td sampled for full / BFS)\n\n", map.name.c_str(), n, sampled);
  std::printf("| stage | incremental median | p95 | max | full recompute median (sampled) |\n|---|---|---|---|---|\n");
  for (const StageCol& s : stages) {
    const Stats a = col([&](const Row& r) { return r.inc.*(s.f); });
    const Stats f = colSampled([&](const Row& r) { return r.full.*(s.f); });
    std::printf("| %s | %.3f | %.3f | %.3f | %.3f |\n", s.name, a.median, a.p95, a.max, f.median);
  }
  const Stats inc_all = col([](const Row& r) { return r.inc_ms; });
  std::printf("| plan() wall | %.3f | %.3f | %.3f | %.3f |\n\n", inc_all.median, inc_all.p95, inc_all.max,
              colSampled([](const Row& r) { return r.full_ms; }).median);
  const Stats inc_s = colSampled([](const Row& r) { return r.inc_ms; });
  const Stats full_s = colSampled([](const Row& r) { return r.full_ms; });
  const Stats bfs_s = colSampled([](const Row& r) { return r.bfs_ms; });
  const Stats r_full = colSampled([](const Row& r) { return r.full_ms / std::max(r.inc_ms, 1e-6); });
  const Stats r_bfs = colSampled([](const Row& r) { return r.bfs_ms / std::max(r.inc_ms, 1e-6); });
  std::printf("| sampled cycles | median ms | p95 | max |\n|---|---|---|---|\n");
  std::printf("| incremental gvdtg | %.3f | %.3f | %.3f |\n", inc_s.median, inc_s.p95, inc_s.max);
  std::printf("| full recomputation | %.3f | %.3f | %.3f |\n", full_s.median, full_s.p95, full_s.max);
  std::printf("| explore-lite BFS | %.3f | %.3f | %.3f |\n\n", bfs_s.median, bfs_s.p95, bfs_s.max);
  std::printf("ratio full / incremental: median %.1f (min over samples of the per-cycle ratio: see csv)\n",
              r_full.median);
  std::printf("ratio BFS / incremental:  median %.1f\n", r_bfs.median);
  const double held = static_cast<double>(heap1) - static_cast<double>(heap0);
  std::printf(
      "planner heap at the end: %.1f MB = %.1f B per explored free cell (%zu free, %zu known of %zu cells), %.1f B per "
      "map cell\n",
      held / 1e6, held / std::max<double>(1, static_cast<double>(explored_free)), explored_free, known, m.size(),
      held / static_cast<double>(m.size()));
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "cycle,t_s,explored_m2,gvd_nodes,diff_ms,denoise_ms,gvd_ms,connectivity_ms,clustering_ms,graph_ms,frontier_"
           "ms,"
           "selection_ms,plan_ms,full_ms,bfs_ms,candidates,proposals\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Row& r = rows[i];
      out << i << ',' << cycles[i].t_s << ',' << r.explored_m2 << ',' << r.gvd_nodes << ',' << r.inc.diff_ms << ','
          << r.inc.denoise_ms << ',' << r.inc.gvd_ms << ',' << r.inc.connectivity_ms << ',' << r.inc.clustering_ms
          << ',' << r.inc.graph_ms << ',' << r.inc.frontier_ms << ',' << r.inc.selection_ms << ',' << r.inc_ms << ','
          << r.full_ms << ',' << r.bfs_ms << ',' << r.candidates << ',' << r.proposals << '\n';
    }
  }
  if (!plot_path.empty()) {
    plot(rows, map.name + ": planning cycle against explored area (" + std::to_string(n) + " cycles)", plot_path);
  }
  if (!stage_plot_path.empty()) {
    plotStages(rows, map.name + ": where the cycle goes as the map grows (" + std::to_string(n) + " cycles)",
               stage_plot_path);
  }
  return 0;
}
