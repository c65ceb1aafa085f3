// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/replay.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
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

// Circle deltas by id: removed ids (absent now, or moved), then added entries (new or moved).
void circleDelta(std::map<int, DebugCircle>& prev, const std::vector<DebugCircle>& now_list,
                 ReplayLayerDelta<DebugCircle>& delta) {
  std::map<int, DebugCircle> now;
  for (const DebugCircle& c : now_list) now[c.id] = qcircle(c);
  for (const auto& [id, c] : prev) {
    const auto it = now.find(id);
    if (it == now.end() || !(it->second == c)) delta.removed.push_back(id);
  }
  for (const auto& [id, c] : now) {
    const auto it = prev.find(id);
    if (it == prev.end() || !(it->second == c)) delta.added.push_back(c);
  }
  prev = std::move(now);
}

// Polylines have no id of their own: each is identified by its rounded points, and keeps its id
// while those stay the same (a changed polyline is a new one).
void polylineDelta(std::map<std::vector<std::int64_t>, int>& prev, int& next_id,
                   const std::vector<std::vector<Point2>>& lines, ReplayLayerDelta<ReplayPolyline>& delta) {
  std::map<std::vector<std::int64_t>, int> now;
  for (const auto& line : lines) {
    std::vector<std::int64_t> key;
    key.reserve(2 * line.size());
    for (const Point2& p : line) {
      key.push_back(qi(p.x, kMetre));
      key.push_back(qi(p.y, kMetre));
    }
    if (now.count(key) != 0) continue;  // a duplicate polyline is one polyline
    const auto it = prev.find(key);
    if (it != prev.end()) {
      now.emplace(key, it->second);
    } else {
      const int id = next_id++;
      now.emplace(key, id);
      delta.added.push_back({id, qpoints(line)});
    }
  }
  for (const auto& [key, id] : prev) {
    if (now.count(key) == 0) delta.removed.push_back(id);
  }
  prev = std::move(now);
}

// The deltas of every named layer against `prev` (the previous cycle's layers by name), which
// becomes this cycle's. A layer the planner no longer has is diffed against no items and dropped.
template <typename Item, typename State, typename Entry, typename DeltaFn>
void layerDeltas(const std::vector<NamedLayer<Item>>& layers, std::map<std::string, State, std::less<>>& prev,
                 std::vector<ReplayLayerDelta<Entry>>& out, DeltaFn delta_of) {
  std::set<std::string_view> seen;
  auto diff = [&](State& state, const std::string& name, const std::vector<Item>& items) {
    ReplayLayerDelta<Entry> d{name, {}, {}};
    delta_of(state, items, d);
    if (!d.added.empty() || !d.removed.empty()) out.push_back(std::move(d));
  };
  for (const NamedLayer<Item>& l : layers) {
    if (!seen.insert(l.name).second) continue;  // a repeated name: DebugLayers finds the first
    diff(prev[l.name], l.name, l.items);
  }
  static const std::vector<Item> kNone;
  for (auto it = prev.begin(); it != prev.end();) {
    if (seen.count(it->first) != 0) {
      ++it;
      continue;
    }
    diff(it->second, it->first, kNone);
    it = prev.erase(it);
  }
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

Json entryJson(const DebugCircle& c) {
  return Json::array({c.id, c.x, c.y, c.r});
}
Json entryJson(const ReplayPolyline& l) {
  Json a = Json::array({l.id});
  for (const Point2& p : l.points) {
    a.push_back(p.x);
    a.push_back(p.y);
  }
  return a;
}

// {name: {"add": [entry, …], "del": [id, …]}, …} in the deltas' order.
template <typename T>
Json layersJson(const std::vector<ReplayLayerDelta<T>>& deltas) {
  Json layers = Json::object();
  for (const ReplayLayerDelta<T>& d : deltas) {
    Json add = Json::array();
    for (const T& e : d.added) add.push_back(entryJson(e));
    layers[d.name] = Json{{"add", std::move(add)}, {"del", d.removed}};
  }
  return layers;
}

Json headerJson(const ReplayInfo& i) {
  Json j{{"type", "header"},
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
  if (!i.boundary.empty()) {
    Json b = Json::array();
    for (const Point2& p : i.boundary) b.push_back({p.x, p.y});
    j["boundary"] = b;
  }
  return j;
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
  if (!c.circles.empty()) j["circles"] = layersJson(c.circles);
  if (!c.polylines.empty()) j["polylines"] = layersJson(c.polylines);
  j["frontiers"] = flat(c.frontiers);
  j["blacklisted"] = flat(c.blacklisted);
  if (c.status == PlanStatus::Goal) j["goal"] = {c.goal.x, c.goal.y};
  j["path"] = flat(c.path);
  if (c.chosen) j["chosen"] = candidateJson(*c.chosen);
  Json ru = Json::array();
  for (const DebugCandidate& t : c.runners_up) ru.push_back(candidateJson(t));
  j["runners_up"] = std::move(ru);
  if (!c.dropped.empty()) {
    Json dr = Json::array();
    for (const DebugCandidate& t : c.dropped) dr.push_back(candidateJson(t));
    j["dropped"] = std::move(dr);
  }
  if (!c.movers.empty()) {
    Json mv = Json::array();
    for (const sim::Disk& d : c.movers) mv.insert(mv.end(), {d.c.x, d.c.y, d.r});
    j["movers"] = std::move(mv);
  }
  if (!c.closed_doors.empty()) {
    Json cd = Json::array();
    for (const sim::DoorSpan& d : c.closed_doors) cd.insert(cd.end(), {d.a.x, d.a.y, d.b.x, d.b.y});
    j["closed_doors"] = std::move(cd);
  }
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
  // A circle entry [id, x, y, r], or [id, x, y] (radius 0) when !radius.
  DebugCircle circle(const Json& e, const std::string& what, bool radius) const {
    const std::size_t width = radius ? 4 : 3;
    if (!e.is_array() || e.size() != width)
      fail("'" + what + ".add' entries must be [id, x, y" + (radius ? ", r]" : "]"));
    DebugCircle c;
    c.id = static_cast<int>(integer(e[0], what.c_str()));
    c.x = number(e[1], what.c_str());
    c.y = number(e[2], what.c_str());
    if (radius) c.r = number(e[3], what.c_str());
    return c;
  }
  ReplayPolyline polyline(const Json& e, const std::string& what) const {
    if (!e.is_array() || e.size() % 2 != 1) fail("'" + what + ".add' entries must be [id, x0, y0, x1, y1, …]");
    ReplayPolyline l;
    l.id = static_cast<int>(integer(e[0], what.c_str()));
    for (std::size_t k = 1; k < e.size(); k += 2)
      l.points.push_back({number(e[k], what.c_str()), number(e[k + 1], what.c_str())});
    return l;
  }
  // One layer's {"add": [entry, …], "del": [id, …]}; `what` names it in errors.
  template <typename T, typename EntryFn>
  ReplayLayerDelta<T> delta(const Json& v, const std::string& name, const std::string& what, EntryFn entry) const {
    if (!v.is_object()) fail("'" + what + "' must be an object {\"add\": […], \"del\": […]}");
    ReplayLayerDelta<T> d{name, {}, {}};
    for (const Json& e : array(v, "add")) d.added.push_back(entry(e, what));
    for (const Json& id : array(v, "del")) d.removed.push_back(static_cast<int>(integer(id, what.c_str())));
    return d;
  }
  // The named layers under `key`: {name: delta, …}; absent when none changed.
  template <typename T, typename EntryFn>
  void layers(const Json& j, const char* key, std::vector<ReplayLayerDelta<T>>& out, EntryFn entry) const {
    const auto it = j.find(key);
    if (it == j.end()) return;
    if (!it->is_object()) fail(std::string("'") + key + "' must be an object {layer name: {\"add\", \"del\"}}");
    for (const auto& [name, v] : it->items()) out.push_back(delta<T>(v, name, std::string(key) + "." + name, entry));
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

ReplayInfo parseHeader(const LineReader& r, const Json& j, int& version_out) {
  if (r.str(j, "type") != "header") r.fail("the first line must be the header ({\"type\": \"header\", …})");
  if (r.str(j, "format") != "gvdtg-replay") r.fail("format is not 'gvdtg-replay'");
  const long long version = r.integer(r.at(j, "version"), "version");
  if (version != kReplayVersion && version != kReplayVersionCompat) {
    r.fail("version " + std::to_string(version) + " is not supported (this reader reads " +
           std::to_string(kReplayVersionCompat) + " and " + std::to_string(kReplayVersion) + ")");
  }
  version_out = static_cast<int>(version);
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
  if (j.contains("boundary")) {
    for (const Json& p : r.array(j, "boundary")) {
      if (!p.is_array() || p.size() != 2) r.fail("'boundary' must be a list of [x, y] pairs");
      i.boundary.push_back({r.number(p[0], "boundary"), r.number(p[1], "boundary")});
    }
  }
  return i;
}

// The layers of a cycle line: every named layer (current version), or the three fixed keys of
// kReplayVersionCompat, read as the layers the gvdtg planner names.
void parseLayers(const LineReader& r, const Json& j, int version, ReplayCycle& c) {
  const auto circle = [&r](bool radius) {
    return [&r, radius](const Json& e, const std::string& what) { return r.circle(e, what, radius); };
  };
  const auto polyline = [&r](const Json& e, const std::string& what) { return r.polyline(e, what); };
  if (version == kReplayVersion) {
    r.layers<DebugCircle>(j, "circles", c.circles, circle(true));
    r.layers<ReplayPolyline>(j, "polylines", c.polylines, polyline);
    return;
  }
  if (const auto it = j.find("gvd"); it != j.end())
    c.circles.push_back(r.delta<DebugCircle>(*it, "gvd_nodes", "gvd", circle(true)));
  if (const auto it = j.find("topo"); it != j.end())
    c.circles.push_back(r.delta<DebugCircle>(*it, "topo_nodes", "topo", circle(false)));
  if (const auto it = j.find("edges"); it != j.end())
    c.polylines.push_back(r.delta<ReplayPolyline>(*it, "edges", "edges", polyline));
}

ReplayCycle parseCycle(const LineReader& r, const Json& j, const ReplayInfo& info, int version) {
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
  parseLayers(r, j, version, c);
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
  if (j.contains("dropped")) {
    for (const Json& t : r.array(j, "dropped")) c.dropped.push_back(r.candidate(t));
  }
  if (j.contains("movers")) {
    const Json& a = r.array(j, "movers", 3);
    for (std::size_t k = 0; k < a.size(); k += 3)
      c.movers.push_back({{r.number(a[k], "movers"), r.number(a[k + 1], "movers")}, r.number(a[k + 2], "movers")});
  }
  if (j.contains("closed_doors")) {
    const Json& a = r.array(j, "closed_doors", 4);
    for (std::size_t k = 0; k < a.size(); k += 4) {
      c.closed_doors.push_back({{r.number(a[k], "closed_doors"), r.number(a[k + 1], "closed_doors")},
                                {r.number(a[k + 2], "closed_doors"), r.number(a[k + 3], "closed_doors")}});
    }
  }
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

  layerDeltas(d.circles, circles_, c.circles, circleDelta);
  layerDeltas(d.polylines, polylines_, c.polylines,
              [](PolylineIds& prev, const std::vector<std::vector<Point2>>& lines,
                 ReplayLayerDelta<ReplayPolyline>& delta) { polylineDelta(prev.ids, prev.next_id, lines, delta); });

  c.frontiers = qpoints(d.frontiers);
  c.blacklisted = qpoints(d.blacklisted);
  if (plan.status == PlanStatus::Goal) c.goal = qp(plan.goal);
  c.path = qpoints(plan.path);
  if (d.chosen) c.chosen = qcandidate(*d.chosen);
  for (const DebugCandidate& t : d.runners_up) c.runners_up.push_back(qcandidate(t));
  for (const DebugCandidate& t : d.dropped) c.dropped.push_back(qcandidate(t));
  for (const sim::Disk& m : in.movers) c.movers.push_back({qp(m.c), q(m.r, kMetre)});
  for (const sim::DoorSpan& s : in.closed_doors) c.closed_doors.push_back({qp(s.a), qp(s.b)});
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
  int version = kReplayVersion;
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
      replay.info = parseHeader(r, j, version);
      have_header = true;
      continue;
    }
    const std::string type = r.str(j, "type");
    if (type == "cycle") {
      replay.cycles.push_back(parseCycle(r, j, replay.info, version));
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
  for (const ReplayLayerDelta<DebugCircle>& d : c.circles) {
    Circles& layer = circles_[d.name];
    for (const int id : d.removed) layer.erase(id);
    for (const DebugCircle& n : d.added) layer[n.id] = n;
  }
  for (const ReplayLayerDelta<ReplayPolyline>& d : c.polylines) {
    Polylines& layer = polylines_[d.name];
    for (const int id : d.removed) layer.erase(id);
    for (const ReplayPolyline& l : d.added) layer[l.id] = l.points;
  }
}

const ReplayState::Circles& ReplayState::circleLayer(std::string_view name) const {
  static const Circles kNone;
  const auto it = circles_.find(name);
  return it == circles_.end() ? kNone : it->second;
}

const ReplayState::Polylines& ReplayState::polylineLayer(std::string_view name) const {
  static const Polylines kNone;
  const auto it = polylines_.find(name);
  return it == polylines_.end() ? kNone : it->second;
}

namespace {
template <typename T>
const ReplayLayerDelta<T>* findDelta(const std::vector<ReplayLayerDelta<T>>& deltas, std::string_view name) {
  for (const ReplayLayerDelta<T>& d : deltas) {
    if (d.name == name) return &d;
  }
  return nullptr;
}
}  // namespace

const ReplayLayerDelta<DebugCircle>* ReplayCycle::circleDelta(std::string_view name) const {
  return findDelta(circles, name);
}

const ReplayLayerDelta<ReplayPolyline>* ReplayCycle::polylineDelta(std::string_view name) const {
  return findDelta(polylines, name);
}

}  // namespace gvdtg::io
