// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/replay.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"

namespace gvdtg::io {
namespace {

using Json = nlohmann::ordered_json;

// Precision of the written values as 1/step (docs/replay.md). The recorder rounds before storing,
// so that what is parsed back equals what was recorded: k / scale is the double nearest the
// decimal k·10⁻ⁿ, whose shortest text (what the writer prints) is that decimal.
constexpr double kMetre = 1e3;  // positions, radii [m]: 1 mm
constexpr double kAngle = 1e4;  // yaw, heading change [rad]
constexpr double kTime = 1e3;   // simulated time [s]
constexpr double kMs = 1e3;     // wall-clock times [ms]
constexpr double kRatio = 1e5;  // coverage
constexpr double kCost = 1e4;   // cost terms and total

double q(double v, double scale) {
  return std::isfinite(v) ? std::round(v * scale) / scale : 0.0;
}
std::int64_t qi(double v, double scale) {
  return std::isfinite(v) ? std::llround(v * scale) : 0;
}
Point2 qp(Point2 p) {
  return {q(p.x, kMetre), q(p.y, kMetre)};
}

std::vector<Point2> qpoints(const std::vector<Point2>& pts) {
  std::vector<Point2> out;
  out.reserve(pts.size());
  for (const Point2& p : pts) out.push_back(qp(p));
  return out;
}

DebugCircle qcircle(const DebugCircle& c) {
  return {q(c.x, kMetre), q(c.y, kMetre), q(c.r, kMetre), c.id};
}

DebugCandidate qcandidate(const DebugCandidate& c) {
  DebugCandidate o = c;
  o.target = qp(c.target);
  o.total = q(c.total, kCost);
  for (CostTerm& t : o.terms) t.value = q(t.value, t.unit == "rad" ? kAngle : kCost);
  return o;
}

// Layer deltas by id: removed ids (absent now, or moved), then added entries (new or moved).
void circleDelta(std::map<int, DebugCircle>& prev, const std::vector<DebugCircle>& now_list,
                 std::vector<DebugCircle>& added, std::vector<int>& removed) {
  std::map<int, DebugCircle> now;
  for (const DebugCircle& c : now_list) now[c.id] = qcircle(c);
  for (const auto& [id, c] : prev) {
    const auto it = now.find(id);
    if (it == now.end() || !(it->second == c)) removed.push_back(id);
  }
  for (const auto& [id, c] : now) {
    const auto it = prev.find(id);
    if (it == prev.end() || !(it->second == c)) added.push_back(c);
  }
  prev = std::move(now);
}

const char* stateName(PlanStatus s) {
  return toString(s);
}

// ---- writing ----

Json flat(const std::vector<Point2>& pts) {
  Json a = Json::array();
  for (const Point2& p : pts) {
    a.push_back(p.x);
    a.push_back(p.y);
  }
  return a;
}

Json candidateJson(const DebugCandidate& c) {
  Json terms = Json::object();
  Json units = Json::object();
  for (const CostTerm& t : c.terms) {
    terms[t.name] = t.value;
    if (!t.unit.empty()) units[t.name] = t.unit;
  }
  Json j{{"x", c.target.x}, {"y", c.target.y}, {"id", c.id}, {"total", c.total}, {"terms", std::move(terms)}};
  if (!units.empty()) j["units"] = std::move(units);
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

Json circlesJson(const std::vector<DebugCircle>& added, const std::vector<int>& removed, bool radius) {
  Json add = Json::array();
  for (const DebugCircle& c : added) {
    Json e = Json::array({c.id, c.x, c.y});
    if (radius) e.push_back(c.r);
    add.push_back(std::move(e));
  }
  return Json{{"add", std::move(add)}, {"del", removed}};
}

Json headerJson(const ReplayInfo& i) {
  return Json{{"type", "header"},
              {"format", "gvdtg-replay"},
              {"version", kReplayVersion},
              {"map", i.map},
              {"planner", i.planner},
              {"seed", i.seed},
              {"width", i.width},
              {"height", i.height},
              {"resolution", i.resolution},
              {"origin", {i.origin.x, i.origin.y}},
              {"start", {i.start.x, i.start.y, i.start.yaw}},
              {"time_limit_s", i.time_limit_s},
              {"coverage_target", i.coverage_target},
              {"cell_states", {"unknown", "free", "occupied"}}};
}

Json cycleJson(const ReplayCycle& c) {
  Json j{{"type", "cycle"},        {"i", c.index},        {"t", c.t_s}, {"pose", {c.pose.x, c.pose.y, c.pose.yaw}},
         {"coverage", c.coverage}, {"plan_ms", c.plan_ms}};
  Json stages = Json::object();
  for (const auto& [name, ms] : c.stage_ms) stages[name] = ms;
  j["stages"] = std::move(stages);
  j["status"] = stateName(c.status);
  j["reason"] = c.reason;
  Json runs = Json::array();
  std::size_t end = 0;
  for (const CellRun& r : c.map_runs) {
    runs.push_back(r.index - end);
    runs.push_back(r.length);
    runs.push_back(static_cast<int>(r.state));
    end = r.index + r.length;
  }
  j["map"] = std::move(runs);
  if (!c.gvd_added.empty() || !c.gvd_removed.empty()) j["gvd"] = circlesJson(c.gvd_added, c.gvd_removed, true);
  if (!c.topo_added.empty() || !c.topo_removed.empty()) j["topo"] = circlesJson(c.topo_added, c.topo_removed, false);
  if (!c.edges_added.empty() || !c.edges_removed.empty()) {
    Json add = Json::array();
    for (const ReplayEdge& e : c.edges_added) {
      Json a = Json::array({e.id});
      for (const Point2& p : e.polyline) {
        a.push_back(p.x);
        a.push_back(p.y);
      }
      add.push_back(std::move(a));
    }
    j["edges"] = Json{{"add", std::move(add)}, {"del", c.edges_removed}};
  }
  j["frontiers"] = flat(c.frontiers);
  j["blacklisted"] = flat(c.blacklisted);
  if (c.status == PlanStatus::Goal) j["goal"] = {c.goal.x, c.goal.y};
  j["path"] = flat(c.path);
  if (c.chosen) j["chosen"] = candidateJson(*c.chosen);
  Json ru = Json::array();
  for (const DebugCandidate& t : c.runners_up) ru.push_back(candidateJson(t));
  j["runners_up"] = std::move(ru);
  return j;
}

Json endJson(const ReplayEnd& e) {
  Json traj = Json::array();
  for (const auto& s : e.trajectory) {
    traj.push_back(s.t);
    traj.push_back(s.x);
    traj.push_back(s.y);
    traj.push_back(s.yaw);
  }
  Json curve = Json::array();
  for (const auto& [t, c] : e.coverage_curve) {
    curve.push_back(t);
    curve.push_back(c);
  }
  return Json{{"type", "end"},
              {"end_reason", e.end_reason},
              {"success", e.success},
              {"coverage", e.coverage},
              {"exploration_time_s", e.exploration_time_s},
              {"distance_m", e.distance_m},
              {"coverage_curve", std::move(curve)},
              {"trajectory", std::move(traj)}};
}

// ---- reading ----

class LineReader {
 public:
  LineReader(const std::string& source, int line) : source_(source), line_(line) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw IoError(source_ + " line " + std::to_string(line_) + ": " + what);
  }
  const Json& at(const Json& j, const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) fail(std::string("missing key '") + key + "'");
    return *it;
  }
  double num(const Json& j, const char* key) const { return number(at(j, key), key); }
  double number(const Json& v, const char* what) const {
    if (!v.is_number()) fail(std::string("'") + what + "' must be a number");
    return v.get<double>();
  }
  long long integer(const Json& v, const char* what) const {
    if (!v.is_number_integer()) fail(std::string("'") + what + "' must be an integer");
    return v.get<long long>();
  }
  std::string str(const Json& j, const char* key) const {
    const Json& v = at(j, key);
    if (!v.is_string()) fail(std::string("'") + key + "' must be a string");
    return v.get<std::string>();
  }
  bool boolean(const Json& j, const char* key) const {
    const Json& v = at(j, key);
    if (!v.is_boolean()) fail(std::string("'") + key + "' must be true or false");
    return v.get<bool>();
  }
  const Json& array(const Json& j, const char* key, std::size_t multiple = 1) const {
    const Json& v = at(j, key);
    if (!v.is_array()) fail(std::string("'") + key + "' must be an array");
    if (v.size() % multiple != 0) {
      fail(std::string("'") + key + "' must hold a multiple of " + std::to_string(multiple) + " values");
    }
    return v;
  }
  std::vector<Point2> points(const Json& j, const char* key) const {
    const Json& a = array(j, key, 2);
    std::vector<Point2> out;
    out.reserve(a.size() / 2);
    for (std::size_t i = 0; i < a.size(); i += 2) out.push_back({number(a[i], key), number(a[i + 1], key)});
    return out;
  }
  DebugCandidate candidate(const Json& j) const {
    if (!j.is_object()) fail("a candidate must be an object");
    DebugCandidate c;
    c.target = {num(j, "x"), num(j, "y")};
    c.id = static_cast<int>(integer(at(j, "id"), "id"));
    c.total = num(j, "total");
    const Json& terms = at(j, "terms");
    if (!terms.is_object()) fail("a candidate's 'terms' must be an object {name: value}");
    const auto units = j.find("units");
    if (units != j.end() && !units->is_object()) fail("a candidate's 'units' must be an object {name: unit}");
    for (const auto& [name, value] : terms.items()) {
      CostTerm t{name, number(value, "terms"), ""};
      if (units != j.end() && units->contains(name)) t.unit = str(*units, name.c_str());
      c.terms.push_back(std::move(t));
    }
    if (j.contains("note")) c.note = str(j, "note");
    return c;
  }
  void circles(const Json& j, const char* key, bool radius, std::vector<DebugCircle>& added,
               std::vector<int>& removed) const {
    const auto it = j.find(key);
    if (it == j.end()) return;
    const Json& add = array(*it, "add");
    const std::size_t width = radius ? 4 : 3;
    for (const Json& e : add) {
      if (!e.is_array() || e.size() != width)
        fail(std::string("'") + key + ".add' entries must be [id, x, y" + (radius ? ", r]" : "]"));
      DebugCircle c;
      c.id = static_cast<int>(integer(e[0], key));
      c.x = number(e[1], key);
      c.y = number(e[2], key);
      if (radius) c.r = number(e[3], key);
      added.push_back(c);
    }
    for (const Json& id : array(*it, "del")) removed.push_back(static_cast<int>(integer(id, key)));
  }

 private:
  const std::string& source_;
  int line_;
};

PlanStatus parseStatus(const LineReader& r, const std::string& s) {
  for (const PlanStatus st : {PlanStatus::Goal, PlanStatus::Done, PlanStatus::Stuck}) {
    if (s == toString(st)) return st;
  }
  r.fail("unknown status '" + s + "'");
}

ReplayInfo parseHeader(const LineReader& r, const Json& j) {
  if (r.str(j, "type") != "header") r.fail("the first line must be the header ({\"type\": \"header\", …})");
  if (r.str(j, "format") != "gvdtg-replay") r.fail("format is not 'gvdtg-replay'");
  const long long version = r.integer(r.at(j, "version"), "version");
  if (version != kReplayVersion) {
    r.fail("version " + std::to_string(version) + " is not supported (this reader reads " +
           std::to_string(kReplayVersion) + ")");
  }
  ReplayInfo i;
  i.map = r.str(j, "map");
  i.planner = r.str(j, "planner");
  const Json& seed = r.at(j, "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    r.fail("'seed' must be a non-negative integer");
  i.seed = seed.get<std::uint64_t>();
  i.width = static_cast<int>(r.integer(r.at(j, "width"), "width"));
  i.height = static_cast<int>(r.integer(r.at(j, "height"), "height"));
  if (i.width <= 0 || i.height <= 0) r.fail("width and height must be > 0");
  i.resolution = r.num(j, "resolution");
  if (!(i.resolution > 0.0)) r.fail("resolution must be > 0");
  const Json& o = r.array(j, "origin");
  if (o.size() != 2) r.fail("'origin' must be [x, y]");
  i.origin = {r.number(o[0], "origin"), r.number(o[1], "origin")};
  const Json& s = r.array(j, "start");
  if (s.size() != 3) r.fail("'start' must be [x, y, yaw]");
  i.start = {r.number(s[0], "start"), r.number(s[1], "start"), r.number(s[2], "start")};
  i.time_limit_s = r.num(j, "time_limit_s");
  i.coverage_target = r.num(j, "coverage_target");
  return i;
}

ReplayCycle parseCycle(const LineReader& r, const Json& j, const ReplayInfo& info) {
  ReplayCycle c;
  c.index = static_cast<int>(r.integer(r.at(j, "i"), "i"));
  c.t_s = r.num(j, "t");
  const Json& pose = r.array(j, "pose");
  if (pose.size() != 3) r.fail("'pose' must be [x, y, yaw]");
  c.pose = {r.number(pose[0], "pose"), r.number(pose[1], "pose"), r.number(pose[2], "pose")};
  c.coverage = r.num(j, "coverage");
  c.plan_ms = r.num(j, "plan_ms");
  const Json& stages = r.at(j, "stages");
  if (!stages.is_object()) r.fail("'stages' must be an object");
  for (const auto& [name, ms] : stages.items()) c.stage_ms.emplace_back(name, r.number(ms, "stages"));
  c.status = parseStatus(r, r.str(j, "status"));
  c.reason = r.str(j, "reason");
  const Json& runs = r.array(j, "map", 3);
  const std::size_t cells = static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height);
  std::size_t end = 0;
  for (std::size_t k = 0; k < runs.size(); k += 3) {
    const long long gap = r.integer(runs[k], "map");
    const long long len = r.integer(runs[k + 1], "map");
    const long long st = r.integer(runs[k + 2], "map");
    if (gap < 0 || len <= 0) r.fail("'map' runs need gap >= 0 and length > 0");
    if (st < 0 || st > 2) r.fail("'map' cell state " + std::to_string(st) + " is not 0, 1 or 2");
    const std::size_t index = end + static_cast<std::size_t>(gap);
    if (index + static_cast<std::size_t>(len) > cells)
      r.fail("'map' run leaves the grid of " + std::to_string(cells) + " cells");
    c.map_runs.push_back({index, static_cast<std::size_t>(len), static_cast<CellState>(st)});
    end = index + static_cast<std::size_t>(len);
  }
  r.circles(j, "gvd", true, c.gvd_added, c.gvd_removed);
  r.circles(j, "topo", false, c.topo_added, c.topo_removed);
  if (const auto it = j.find("edges"); it != j.end()) {
    for (const Json& e : r.array(*it, "add")) {
      if (!e.is_array() || e.size() % 2 != 1) r.fail("'edges.add' entries must be [id, x0, y0, x1, y1, …]");
      ReplayEdge edge;
      edge.id = static_cast<int>(r.integer(e[0], "edges"));
      for (std::size_t k = 1; k < e.size(); k += 2)
        edge.polyline.push_back({r.number(e[k], "edges"), r.number(e[k + 1], "edges")});
      c.edges_added.push_back(std::move(edge));
    }
    for (const Json& id : r.array(*it, "del")) c.edges_removed.push_back(static_cast<int>(r.integer(id, "edges")));
  }
  c.frontiers = r.points(j, "frontiers");
  c.blacklisted = r.points(j, "blacklisted");
  if (c.status == PlanStatus::Goal) {
    const Json& g = r.array(j, "goal");
    if (g.size() != 2) r.fail("'goal' must be [x, y]");
    c.goal = {r.number(g[0], "goal"), r.number(g[1], "goal")};
  }
  c.path = r.points(j, "path");
  if (const auto it = j.find("chosen"); it != j.end()) c.chosen = r.candidate(*it);
  for (const Json& t : r.array(j, "runners_up")) c.runners_up.push_back(r.candidate(t));
  return c;
}

ReplayEnd parseEnd(const LineReader& r, const Json& j) {
  ReplayEnd e;
  e.end_reason = r.str(j, "end_reason");
  e.success = r.boolean(j, "success");
  e.coverage = r.num(j, "coverage");
  e.exploration_time_s = r.num(j, "exploration_time_s");
  e.distance_m = r.num(j, "distance_m");
  const Json& curve = r.array(j, "coverage_curve", 2);
  for (std::size_t k = 0; k < curve.size(); k += 2) {
    e.coverage_curve.emplace_back(r.number(curve[k], "coverage_curve"), r.number(curve[k + 1], "coverage_curve"));
  }
  const Json& traj = r.array(j, "trajectory", 4);
  for (std::size_t k = 0; k < traj.size(); k += 4) {
    e.trajectory.push_back({r.number(traj[k], "trajectory"), r.number(traj[k + 1], "trajectory"),
                            r.number(traj[k + 2], "trajectory"), r.number(traj[k + 3], "trajectory")});
  }
  return e;
}

// Edges: identified by their rounded polyline, which keeps its id while it stays the same.
void edgeDelta(std::map<std::vector<std::int64_t>, int>& prev, int& next_id,
               const std::vector<std::vector<Point2>>& lines, ReplayCycle& c) {
  std::map<std::vector<std::int64_t>, int> edges;
  for (const auto& line : lines) {
    std::vector<std::int64_t> key;
    key.reserve(2 * line.size());
    for (const Point2& p : line) {
      key.push_back(qi(p.x, kMetre));
      key.push_back(qi(p.y, kMetre));
    }
    if (edges.count(key) != 0) continue;  // a duplicate polyline is one edge
    const auto it = prev.find(key);
    if (it != prev.end()) {
      edges.emplace(key, it->second);
    } else {
      const int id = next_id++;
      edges.emplace(key, id);
      c.edges_added.push_back({id, qpoints(line)});
    }
  }
  for (const auto& [key, id] : prev) {
    if (edges.count(key) == 0) c.edges_removed.push_back(id);
  }
  prev = std::move(edges);
}

}  // namespace

ReplayRecorder::ReplayRecorder(ReplayInfo info) {
  if (info.width <= 0 || info.height <= 0 || !(info.resolution > 0.0)) {
    throw InvalidParamsError("ReplayRecorder: the header needs width, height > 0 and resolution > 0");
  }
  replay_.info = std::move(info);
  map_.assign(static_cast<std::size_t>(replay_.info.width) * static_cast<std::size_t>(replay_.info.height),
              CellState::Unknown);
}

void ReplayRecorder::addCycle(const sim::PlanCycle& in) {
  if (in.map.width() != replay_.info.width || in.map.height() != replay_.info.height) {
    throw InvalidParamsError("ReplayRecorder::addCycle(): map of " + std::to_string(in.map.width()) + " x " +
                             std::to_string(in.map.height()) + " cells, the replay's is " +
                             std::to_string(replay_.info.width) + " x " + std::to_string(replay_.info.height));
  }
  ReplayCycle c;
  c.index = static_cast<int>(replay_.cycles.size());
  c.t_s = q(in.t_s, kTime);
  c.pose = {q(in.pose.x, kMetre), q(in.pose.y, kMetre), q(in.pose.yaw, kAngle)};
  c.coverage = q(in.coverage, kRatio);
  c.plan_ms = q(in.plan_ms, kMs);
  const Plan& plan = in.plan;
  const DebugLayers& d = plan.debug;
  for (const auto& [name, ms] : d.stage_ms) c.stage_ms.emplace_back(name, q(ms, kMs));
  c.status = plan.status;
  c.reason = plan.reason;

  // Changed cells as runs of consecutive indices that became the same state.
  const std::vector<CellState>& now = in.map.data();
  for (std::size_t i = 0; i < now.size(); ++i) {
    if (now[i] == map_[i]) continue;
    if (!c.map_runs.empty()) {
      CellRun& last = c.map_runs.back();
      if (last.index + last.length == i && last.state == now[i]) {
        ++last.length;
        continue;
      }
    }
    c.map_runs.push_back({i, 1, now[i]});
  }
  map_ = now;

  static const std::vector<DebugCircle> kNone;
  const std::vector<DebugCircle>* gvd = d.circleLayer("gvd_nodes");
  circleDelta(gvd_, gvd ? *gvd : kNone, c.gvd_added, c.gvd_removed);
  const std::vector<DebugCircle>* topo_layer = d.circleLayer("topo_nodes");
  std::vector<DebugCircle> topo = topo_layer ? *topo_layer : kNone;
  for (DebugCircle& t : topo) t.r = 0.0;  // the replay keeps no radius for topological nodes
  circleDelta(topo_, topo, c.topo_added, c.topo_removed);

  static const std::vector<std::vector<Point2>> kNoLines;
  const std::vector<std::vector<Point2>>* lines = d.polylineLayer("edges");
  edgeDelta(edges_, next_edge_id_, lines ? *lines : kNoLines, c);

  c.frontiers = qpoints(d.frontiers);
  c.blacklisted = qpoints(d.blacklisted);
  if (plan.status == PlanStatus::Goal) c.goal = qp(plan.goal);
  c.path = qpoints(plan.path);
  if (d.chosen) c.chosen = qcandidate(*d.chosen);
  for (const DebugCandidate& t : d.runners_up) c.runners_up.push_back(qcandidate(t));
  replay_.cycles.push_back(std::move(c));
}

void ReplayRecorder::finish(const sim::Metrics& m) {
  ReplayEnd& e = replay_.end;
  e.end_reason = sim::toString(m.end_reason);
  e.success = m.success;
  e.coverage = q(m.coverage, kRatio);
  e.exploration_time_s = q(m.exploration_time_s, kTime);
  e.distance_m = q(m.distance_m, kMetre);
  e.trajectory.clear();
  for (const auto& s : m.trajectory) {
    e.trajectory.push_back({q(s.t, kTime), q(s.x, kMetre), q(s.y, kMetre), q(s.yaw, kAngle)});
  }
  e.coverage_curve.clear();
  for (const auto& [t, c] : m.coverage_curve) e.coverage_curve.emplace_back(q(t, kTime), q(c, kRatio));
}

std::string replayText(const Replay& replay) {
  std::string out = headerJson(replay.info).dump();
  out.push_back('\n');
  for (const ReplayCycle& c : replay.cycles) {
    out += cycleJson(c).dump();
    out.push_back('\n');
  }
  out += endJson(replay.end).dump();
  out.push_back('\n');
  return out;
}

Replay parseReplay(std::string_view text, const std::string& source) {
  Replay replay;
  int line_no = 0;
  bool have_header = false, have_end = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const LineReader r(source, line_no);
    Json j;
    try {
      j = Json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      r.fail(std::string("not JSON: ") + e.what());
    }
    if (!j.is_object()) r.fail("each line must be a JSON object");
    if (have_end) r.fail("a line after the end line");
    if (!have_header) {
      replay.info = parseHeader(r, j);
      have_header = true;
      continue;
    }
    const std::string type = r.str(j, "type");
    if (type == "cycle") {
      replay.cycles.push_back(parseCycle(r, j, replay.info));
    } else if (type == "end") {
      replay.end = parseEnd(r, j);
      have_end = true;
    } else {
      r.fail("unknown line type '" + type + "'");
    }
  }
  if (!have_header) throw IoError(source + ": empty, no header line");
  if (!have_end) throw IoError(source + ": no end line (truncated replay?)");
  return replay;
}

void writeReplay(const std::string& path, const Replay& replay) {
  writeFileAtomic(path, replayText(replay));
}

Replay readReplay(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open replay '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError("cannot read replay '" + path + "'");
  return parseReplay(ss.str(), "replay '" + path + "'");
}

ReplayState::ReplayState(const ReplayInfo& info) : map_(info.width, info.height, info.resolution, info.origin) {}

void ReplayState::apply(const ReplayCycle& c) {
  std::vector<CellState>& cells = map_.data();
  for (const CellRun& r : c.map_runs) {
    if (r.index + r.length > cells.size())
      throw IoError("replay cycle " + std::to_string(c.index) + ": a map run leaves the grid");
    std::fill_n(cells.begin() + static_cast<std::ptrdiff_t>(r.index), r.length, r.state);
  }
  for (const int id : c.gvd_removed) gvd_.erase(id);
  for (const DebugCircle& n : c.gvd_added) gvd_[n.id] = n;
  for (const int id : c.topo_removed) topo_.erase(id);
  for (const DebugCircle& n : c.topo_added) topo_[n.id] = n;
  for (const int id : c.edges_removed) edges_.erase(id);
  for (const ReplayEdge& e : c.edges_added) edges_[e.id] = e.polyline;
}

}  // namespace gvdtg::io
