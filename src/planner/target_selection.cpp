// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/target_selection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "planner/internal/honest_end.hpp"
#include "planner/internal/path_refinement.hpp"
#include "planner/internal/route_memo.hpp"
#include "planner/internal/tour_ordering.hpp"

namespace gvdtg::planner::internal {
namespace {

using topology::VertexRef;
using topology::VertexType;

// Where a graph route from the tree's source to a stand point leaves the graph: the frontier
// node's own vertex when the stand point is on it (`own`), else an attach option.
struct RouteEnd {
  VertexRef vertex;
  bool own = false;
  bool grid_leg = false;    // joined to the stand point by gridLeg(), not by a straight leg
  std::vector<Point2> leg;  // gridLeg()'s points between `vertex` and the stand point
};

struct Scored {
  TargetCost cost;
  std::vector<Point2> route;
  std::optional<VertexRef> anchor;  // last graph vertex of a graph route to the target
  std::optional<RouteEnd> end;      // a graph route's end; `route` is then built for the pick only
  bool pocket = false;              // deferred, see ViewpointParams::pocket_gain_m2
  bool grid = false;                // routed on the grid, not on the graph (routeOnTheGrid())
};

// Every frontier node, then every uncovered grid frontier: where the robot would stand and
// whether it is a pocket.
struct Candidate {
  Point2 stand;
  int node_id;
  Point2 where;  // reported when unreachable
  bool pocket;
  std::optional<Scored> scored;
  bool tried;     // costed, or without a stand point
  bool no_stand;  // no passable cell to stand on (never costed)
};

// The notes of DebugLayers::dropped and runners_up.
constexpr const char* kNoStand = "no stand point: no cell of the node's disk (to 1.5 m) is passable";
constexpr const char* kNoRoute = "no route: the stand point is in no graph component the robot reaches";
constexpr const char* kVisited = "visited: the robot stood here and it stayed a frontier";

// Candidates the graph does not reach that get a grid route instead: the nearest this many
// within this straight distance of the robot. A door the GVD has no node in yet leaves the room
// behind it unreachable on the graph although the robot disk passes; the bounds keep the A*
// searches few and short.
constexpr std::size_t kGridRoutes = 1;
constexpr double kGridRouteM = 6.0;
constexpr int kGridRouteRetryCycles = 10;  // a stand point without a grid route is searched again after this

// Stand points that no straight leg joins to the graph get a short grid leg instead: A* within
// kGridLegM of the stand point to the reachable GVD nodes nearest it, at most kGridLegTries per
// stand point and kGridLegSearches per cycle. Behind a narrow door every GVD node near the stand
// point is stranded (its cell lies within the robot disk of the Unknown it faces), so the room
// seen through the door had no graph route and was reachable only by the grid route from within
// kGridRouteM of the robot: once the robot drove on, the room was forgotten.
constexpr double kGridLegM = 3.0;
constexpr std::size_t kGridLegTries = 2;
constexpr int kGridLegSearches = 12;

DebugCandidate droppedCandidate(Point2 where, int id, const char* why) {
  DebugCandidate d;
  d.target = where;
  d.id = id;
  d.note = why;
  return d;
}

class Selection {
 public:
  Selection(PlannerCore& core, const Pose2& robot)
      : c_(core), robot_(robot), frontier_ids_(core.detector.frontiers()) {}

  Plan run() {
    const std::optional<CellIndex> src_cell = c_.escapeCell(robot_.position());
    if (!frontier_ids_.empty() && src_cell) {
      const OccupancyGrid& work = c_.workingMap();
      src_ = *src_cell == work.worldToCell(robot_.position()) ? robot_.position() : work.cellToWorld(*src_cell);
      tree_ = c_.graph.shortestPaths(src_, c_.oracle);
      routes_.emplace(c_.graph, tree_, robot_.position(), src_);
      std::vector<Candidate> candidates = gatherCandidates();
      costCandidates(candidates);
    } else if (!frontier_ids_.empty()) {
      for (const int id : frontier_ids_) {
        if (const GvdNode* n = c_.sampler.node(id)) {
          unreachable_.push_back(n->position);
          dropped_.push_back(
              droppedCandidate(n->position, id, "no route: the robot has no passable cell to start from"));
        }
      }
    }
    addTourTerms();
    rankPocketsLast();
    std::vector<TargetCost> costs;
    costs.reserve(scored_.size());
    for (const auto& s : scored_) costs.push_back(s.cost);
    const std::optional<std::size_t> pick = c_.selector.choose(costs);
    return pick ? goalPlan(*pick, costs) : noTargetPlan();
  }

 private:
  bool visited(Point2 target);
  std::vector<VertexRef> attachOptions(int node_id, Point2 stand);
  std::optional<VertexRef> tourAnchor(int node_id, Point2 stand, const std::vector<VertexRef>& options);
  std::optional<RouteEnd> routeEnd(int node_id, Point2 stand, const std::vector<VertexRef>& options);
  std::optional<RouteEnd> gridLeg(Point2 stand);
  std::optional<Scored> costed(Point2 stand, int node_id);
  std::optional<Scored> gridRouted(Point2 stand, int node_id);
  void routeOnTheGrid(std::vector<Candidate>& candidates);
  std::vector<Candidate> gatherCandidates();
  void costCandidates(std::vector<Candidate>& candidates);
  void addTourTerms();
  void rankPocketsLast();
  std::string tally() const;
  std::string runnerUpNote(const Scored& s, double more) const;
  Plan noTargetPlan();
  Plan goalPlan(std::size_t pick, const std::vector<TargetCost>& costs);

  // The points of a graph route to `stand`, in order: the robot when it plans from an escape
  // cell, the tree's route to the end vertex, then `stand` unless the route ends on it.
  template <typename F>
  void walkRoute(const RouteEnd& end, Point2 stand, F&& f) {
    if (src_ != robot_.position()) f(robot_.position());
    c_.graph.forEachPathPoint(tree_, end.vertex, f);
    for (const Point2& p : end.leg) f(p);
    if (!end.own) f(stand);
  }

  PlannerCore& c_;
  const Pose2 robot_;
  const std::vector<int>& frontier_ids_;
  std::vector<Scored> scored_;
  std::vector<Point2> unreachable_;
  std::vector<DebugCandidate> dropped_;  // DebugLayers::dropped
  int skipped_visited_ = 0;
  int skipped_pockets_ = 0;
  int grid_legs_left_ = kGridLegSearches;
  Point2 src_;  // where the routes start: the robot, or its escape cell
  topology::ShortestPathTree tree_;
  std::optional<RouteMemo> routes_;  // of `tree_`
};

bool Selection::visited(Point2 target) {
  // A target the robot stands at is visited (recorded once per point: a robot parked at a
  // frontier would add it every cycle); one near a visited point is not a target again.
  const double reached = c_.params.explorer.reached_m;
  std::vector<Point2>& v = c_.visited;
  if (distance(robot_.position(), target) < reached) {
    if (std::find(v.begin(), v.end(), target) == v.end()) v.push_back(target);
    return true;
  }
  return std::any_of(v.begin(), v.end(), [&](Point2 p) { return distance(p, target) < reached; });
}

std::vector<VertexRef> Selection::attachOptions(int node_id, Point2 stand) {
  // The frontier's own topological centre and the GVD nodes nearest the stand point.
  std::vector<VertexRef> options;
  const int label = c_.clusters.labelOf(node_id);
  if (label >= 0) options.push_back({VertexType::Topo, label});
  for (const int id : c_.nearestNodes(stand)) options.push_back({VertexType::Gvd, id});
  return options;
}

std::optional<VertexRef> Selection::tourAnchor(int node_id, Point2 stand, const std::vector<VertexRef>& options) {
  const topology::TopoGraph& g = c_.graph;
  const VertexRef own{VertexType::Gvd, node_id};
  if (g.hasVertex(own) && std::isfinite(tree_.distanceTo(own)) && distance(g.position(own), stand) < 1e-9) return own;
  // The reachable option nearest the stand point by a connected straight leg: unlike the
  // route's last vertex, it does not depend on where the robot is, so tour distances between
  // stops stay put from one tick to the next.
  std::optional<VertexRef> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const VertexRef& v : options) {
    if (!g.hasVertex(v) || !std::isfinite(tree_.distanceTo(v))) continue;
    const double d = distance(g.position(v), stand);
    if (d < best_d && c_.oracle.connected(g.position(v), stand)) {
      best = v;
      best_d = d;
    }
  }
  return best;
}

std::optional<RouteEnd> Selection::routeEnd(int node_id, Point2 stand, const std::vector<VertexRef>& options) {
  const topology::TopoGraph& g = c_.graph;
  const VertexRef own{VertexType::Gvd, node_id};
  if (g.hasVertex(own) && std::isfinite(tree_.distanceTo(own)) && distance(g.position(own), stand) < 1e-9) {
    return RouteEnd{own, true, false, {}};
  }
  // Attach the stand point to the reachable graph vertex that minimises route + final leg:
  // its own topological centre or one of the nearest GVD nodes, by a connected straight leg.
  std::optional<VertexRef> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const VertexRef& v : options) {
    if (!g.hasVertex(v)) continue;
    const double d = tree_.distanceTo(v);
    if (!std::isfinite(d)) continue;
    const double cost = d + distance(g.position(v), stand);
    if (cost < best_cost && c_.oracle.connected(g.position(v), stand)) {
      best = v;
      best_cost = cost;
    }
  }
  if (!best) return gridLeg(stand);
  return RouteEnd{*best, false, false, {}};
}

std::optional<RouteEnd> Selection::gridLeg(Point2 stand) {
  const OccupancyGrid& work = c_.workingMap();
  const CellIndex goal = work.worldToCell(stand);
  if (grid_legs_left_ <= 0 || !work.inBounds(goal)) return std::nullopt;
  const std::size_t key = work.index(goal);
  if (const auto failed = c_.grid_leg_failed.find(key); failed != c_.grid_leg_failed.end()) {
    if (c_.cycle - failed->second < kGridRouteRetryCycles) return std::nullopt;
    c_.grid_leg_failed.erase(failed);
  }
  // The reachable GVD nodes within the box, by route length plus straight distance.
  std::vector<topology::Neighbour> near;
  c_.clusters.index().radiusSearch(stand, kGridLegM, near);
  std::vector<std::pair<double, VertexRef>> order;
  for (const topology::Neighbour& q : near) {
    const VertexRef v{VertexType::Gvd, q.id};
    if (!c_.graph.hasVertex(v)) continue;
    const double d = tree_.distanceTo(v);
    if (std::isfinite(d)) order.emplace_back(d + std::sqrt(q.distance_sq), v);
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second.id < b.second.id);
  });
  if (order.size() > kGridLegTries) order.resize(kGridLegTries);
  const Passable passable = c_.oracle.passablePredicate();
  const int box = static_cast<int>(std::ceil(kGridLegM / work.resolution()));
  const Passable in_box = [&](int x, int y) {
    return std::abs(x - goal.x) <= box && std::abs(y - goal.y) <= box && passable(x, y);
  };
  for (const auto& [score, v] : order) {
    if (grid_legs_left_ <= 0) return std::nullopt;  // not tried to the end: no failure to keep
    --grid_legs_left_;
    const GridPath g = bidirectionalAStar(work, work.worldToCell(c_.graph.position(v)), goal, in_box);
    if (!g.found()) continue;
    RouteEnd end{v, false, true, toWorld(work, shortcutPath(g.cells, in_box))};
    // The leg's ends are the vertex and the stand point, which walkRoute() adds itself.
    if (!end.leg.empty()) end.leg.erase(end.leg.begin());
    if (!end.leg.empty()) end.leg.pop_back();
    return end;
  }
  c_.grid_leg_failed[key] = c_.cycle;
  return std::nullopt;
}

std::optional<Scored> Selection::costed(Point2 stand, int node_id) {
  // The paper's cost of going to `stand`: direct when the oracle connects it to the robot, else
  // by the topological graph (`node_id` = the frontier's GVD node, -1 for a grid frontier, whose
  // D_e is then the final leg). Nothing when the graph does not reach it.
  const bool tour = c_.params.viewpoint.tour;
  Scored sc;
  sc.cost.target = stand;
  sc.cost.node_id = node_id;
  if (c_.oracle.connected(src_, stand)) {
    sc.cost.direct = true;
    sc.cost.d_t = distance(robot_.position(), stand);
    sc.cost.theta_t = headingChange(robot_, stand);
    sc.route = {robot_.position(), stand};
    if (src_ != robot_.position()) sc.route.insert(sc.route.begin() + 1, src_);
    if (tour) sc.anchor = tourAnchor(node_id, stand, attachOptions(node_id, stand));
    return sc;
  }
  const std::vector<VertexRef> options = attachOptions(node_id, stand);
  sc.end = routeEnd(node_id, stand, options);
  if (!sc.end) return std::nullopt;
  if (tour) {
    sc.anchor = tourAnchor(node_id, stand, options);
    if (!sc.anchor && sc.end->grid_leg) sc.anchor = sc.end->vertex;
  }
  // The route's length, last leg and heading point, summed point by point as over the built
  // polyline (the same additions in the same order; walkRoute() with the memo's summary of the
  // route to the end vertex).
  const RouteMemo::State& to_end = routes_->to(sc.end->vertex);
  RouteSummary sum = to_end.sum;
  for (const Point2& p : sc.end->leg) sum(p);
  if (!sc.end->own) sum(stand);
  sc.cost.n = to_end.topo;
  sc.cost.t = sum.length_m;
  if (node_id < 0) {
    sc.cost.d_e = sum.points >= 2 ? distance(sum.before_last, stand) : 0.0;
  } else {
    Point2 centre;
    CellIndex centre_cell;
    const int label = c_.clusters.labelOf(node_id);
    sc.cost.d_e = label >= 0 && c_.clusters.centre(label, centre, centre_cell) ? distance(centre, stand) : 0.0;
  }
  sc.cost.theta_t = headingChange(robot_, sum.heading.value_or(sum.last));
  return sc;
}

std::optional<Scored> Selection::gridRouted(Point2 stand, int node_id) {
  const OccupancyGrid& work = c_.workingMap();
  const Passable passable = c_.oracle.passablePredicate();
  const CellIndex goal = work.worldToCell(stand);
  if (!work.inBounds(goal)) return std::nullopt;
  if (const auto failed = c_.grid_route_failed.find(work.index(goal)); failed != c_.grid_route_failed.end()) {
    if (c_.cycle - failed->second < kGridRouteRetryCycles) return std::nullopt;
    c_.grid_route_failed.erase(failed);
  }
  const GridPath g = bidirectionalAStar(work, work.worldToCell(src_), goal, passable);
  if (!g.found()) {
    c_.grid_route_failed[work.index(goal)] = c_.cycle;
    return std::nullopt;
  }
  Scored sc;
  sc.cost.target = stand;
  sc.cost.node_id = node_id;
  sc.grid = true;
  if (src_ != robot_.position()) sc.route.push_back(robot_.position());
  for (const Point2& p : toWorld(work, shortcutPath(g.cells, passable))) sc.route.push_back(p);
  sc.route.back() = stand;
  for (std::size_t i = 1; i < sc.route.size(); ++i) sc.cost.t += distance(sc.route[i - 1], sc.route[i]);
  // The heading towards the first route point at least 0.25 m away, as for graph routes.
  Point2 ahead = sc.route.back();
  for (const Point2& p : sc.route) {
    if (distance(p, robot_.position()) >= 0.25) {
      ahead = p;
      break;
    }
  }
  sc.cost.theta_t = headingChange(robot_, ahead);
  return sc;
}

void Selection::routeOnTheGrid(std::vector<Candidate>& candidates) {
  std::vector<Candidate*> unrouted;
  for (Candidate& c : candidates) {
    if (c.tried && !c.scored && !c.no_stand && distance(c.stand, robot_.position()) <= kGridRouteM)
      unrouted.push_back(&c);
  }
  std::sort(unrouted.begin(), unrouted.end(), [&](const Candidate* a, const Candidate* b) {
    return distance(a->stand, robot_.position()) < distance(b->stand, robot_.position());
  });
  if (unrouted.size() > kGridRoutes) unrouted.resize(kGridRoutes);
  for (Candidate* c : unrouted) {
    c->scored = gridRouted(c->stand, c->node_id);
    if (!c->scored) continue;
    evaluateCost(c->scored->cost, c_.params.viewpoint);
    c->scored->pocket = c->pocket;
  }
}

std::vector<Candidate> Selection::gatherCandidates() {
  std::vector<Candidate> out;
  const Point2 robot = robot_.position();
  for (const int id : frontier_ids_) {
    const GvdNode* n = c_.sampler.node(id);
    if (!n) continue;
    if (visited(n->position)) {
      ++skipped_visited_;
      dropped_.push_back(droppedCandidate(n->position, id, kVisited));
      continue;
    }
    // A frontier node's centre often lies within the robot's clearance of the unknown it
    // touches; the robot then aims at the nearest cell of the disk it can stand on.
    if (const std::optional<Point2> stand = c_.standPoint(*n, true)) {
      out.push_back({*stand, id, n->position, c_.isPocket(robot, *stand, n), std::nullopt, false, false});
    } else {
      out.push_back({n->position, id, n->position, false, std::nullopt, true, true});  // unreachable
    }
  }
  if (c_.params.explorer.uncovered_frontiers) {
    for (const Point2 stand : c_.uncoveredFrontierStands(frontier_ids_, true)) {
      if (visited(stand)) {
        ++skipped_visited_;
        dropped_.push_back(droppedCandidate(stand, -1, kVisited));
        continue;
      }
      out.push_back({stand, -1, stand, c_.isPocket(robot, stand, nullptr), std::nullopt, false, false});
    }
  }
  return out;
}

void Selection::costCandidates(std::vector<Candidate>& candidates) {
  auto cost = [&](Candidate& c) {
    if (c.tried) return;
    c.tried = true;
    c.scored = costed(c.stand, c.node_id);
    if (!c.scored) return;
    evaluateCost(c.scored->cost, c_.params.viewpoint);
    c.scored->pocket = c.pocket;
  };
  auto eligible = [&](const Candidate& c) { return c.scored && !c_.selector.isBlacklisted(c.stand); };
  // Deferred pockets need no route. They stay out of the tour and rank behind every other
  // candidate (rankPocketsLast()), and only the switching test reads a pocket's cost, when it
  // continues the current target. So the others and the pockets near the current target are
  // costed first. If no pocket among them is eligible and the choice and its kRunnersUp
  // runners-up can all be others, the pockets are costed only until one is eligible: the
  // deferral holds, and the choice, its runners-up and the tour are those of costing them all.
  const std::optional<Point2> current = c_.selector.current();
  bool continuing_pocket = false;
  std::size_t others = 0;
  for (Candidate& c : candidates) {
    const bool near_current = current && distance(c.stand, *current) < c_.params.viewpoint.same_target_m;
    if (c.pocket && !near_current) continue;
    cost(c);
    if (eligible(c) && c.pocket) continuing_pocket = true;
    if (eligible(c) && !c.pocket) ++others;
  }
  const bool skip = !continuing_pocket && others >= kRunnersUp + 1;
  bool deferral_shown = false;
  for (Candidate& c : candidates) {
    if (skip && deferral_shown) {
      if (!c.tried) ++skipped_pockets_;
      continue;
    }
    cost(c);
    deferral_shown = deferral_shown || (c.pocket && eligible(c));
  }
  routeOnTheGrid(candidates);
  for (Candidate& c : candidates) {
    if (!c.tried) continue;
    if (c.scored) {
      scored_.push_back(std::move(*c.scored));
    } else {
      unreachable_.push_back(c.where);
      dropped_.push_back(droppedCandidate(c.where, c.node_id, c.no_stand ? kNoStand : kNoRoute));
    }
  }
}

void Selection::addTourTerms() {
  const ViewpointParams& vp = c_.params.viewpoint;
  if (!vp.tour || scored_.size() < 2) return;
  std::vector<TourStop> stops;
  stops.reserve(scored_.size());
  for (const Scored& sc : scored_) stops.push_back({sc.cost.target, sc.anchor, sc.cost.total, sc.pocket});
  const std::vector<double> tour = onwardTours(stops, c_.graph, c_.tour_distances, c_.oracle, c_.selector, vp);
  for (std::size_t i = 0; i < scored_.size(); ++i) {
    scored_[i].cost.tour_m = tour[i];
    scored_[i].cost.total += vp.tour_weight * tour[i];
  }
}

void Selection::rankPocketsLast() {
  if (!(c_.params.viewpoint.pocket_gain_m2 > 0.0)) return;
  // Deferred pockets rank behind every other candidate: a penalty above every total.
  std::vector<TourStop> stops;
  double penalty = 0.0;
  for (const Scored& sc : scored_) {
    stops.push_back({sc.cost.target, sc.anchor, sc.cost.total, sc.pocket});
    penalty = std::max(penalty, sc.cost.total + 1.0);
  }
  if (!deferPockets(stops, c_.selector)) return;
  for (Scored& sc : scored_) {
    if (sc.pocket) sc.cost.total += penalty;
  }
}

std::string Selection::tally() const {
  return " [" + std::to_string(frontier_ids_.size()) + " GVD frontiers: " + std::to_string(scored_.size()) +
         " costed, " + std::to_string(unreachable_.size()) + " unreachable, " + std::to_string(skipped_visited_) +
         " visited" +
         (skipped_pockets_ > 0 ? ", " + std::to_string(skipped_pockets_) + " deferred pockets not costed]" : "]");
}

std::string Selection::runnerUpNote(const Scored& s, double more) const {
  if (c_.selector.isBlacklisted(s.cost.target)) return "blacklisted";
  if (more < 0.0) return s.pocket ? "pocket: ranked behind the openings" : "cheaper, but the current target is kept";
  char buf[48];
  std::snprintf(buf, sizeof buf, "cost +%.2f over the chosen", more);
  return buf;
}

Plan Selection::noTargetPlan() {
  c_.last_path.clear();
  for (const Scored& s : scored_) {
    if (c_.selector.isBlacklisted(s.cost.target))
      dropped_.push_back(droppedCandidate(s.cost.target, s.cost.node_id, "blacklisted"));
  }
  Plan plan;
  if (c_.params.explorer.grid_fallback) {
    plan = c_.fallback.plan(c_.workingMap(), robot_.position());
    plan.reason = "grid fallback: " + plan.reason + tally();
  } else if (frontier_ids_.empty()) {
    plan.status = PlanStatus::Done;
    plan.reason = "no frontier left";
  } else {
    plan.status = PlanStatus::Stuck;
    plan.reason = std::to_string(frontier_ids_.size()) + " frontier(s), none reachable";
  }
  if (plan.status == PlanStatus::Goal) c_.watched.clear();  // exploring again: no passage is given up
  if (plan.status != PlanStatus::Goal) {
    // Ending is honest only when the robot disk reaches no frontier on the raw map, blacklist or
    // denoiser aside.
    if (std::optional<Plan> again = recheckBeforeEnd(c_, robot_.position())) {
      plan = std::move(*again);
    } else if (std::optional<Plan> watch =
                   plan.status == PlanStatus::Stuck ? watchClosedPassage(c_, robot_.position()) : std::nullopt) {
      plan = std::move(*watch);
    } else {
      plan.frontiers_left = frontiersLeft(c_, robot_.position());
      for (const FrontierLeft& f : plan.frontiers_left) {
        DebugCandidate d;
        d.target = f.at;
        d.terms.push_back({"size", f.size_m, "m"});
        d.note = f.why;
        dropped_.push_back(std::move(d));
      }
    }
  }
  if (plan.status == PlanStatus::Stuck) {
    plan.unreachable_frontiers.insert(plan.unreachable_frontiers.end(), unreachable_.begin(), unreachable_.end());
  }
  plan.debug.dropped = std::move(dropped_);
  return plan;
}

Plan Selection::goalPlan(std::size_t pick, const std::vector<TargetCost>& costs) {
  Plan plan;
  Scored& chosen = scored_[pick];
  plan.status = PlanStatus::Goal;
  plan.goal = chosen.cost.target;
  // Continuing the same target: keep the path the robot is already following while it is still
  // collision-free, so that re-planning every tick does not make the heading flicker.
  const double radius = c_.params.explorer.robot_radius_m;
  std::optional<std::vector<Point2>> kept;
  if (!c_.last_path.empty() && distance(c_.last_path.back(), plan.goal) < c_.params.viewpoint.same_target_m) {
    kept = trimmedLastPath(c_.last_path, robot_.position(), plan.goal, c_.workingMap(), c_.oracle, radius);
  }
  if (!kept && chosen.end) walkRoute(*chosen.end, plan.goal, [&](Point2 p) { chosen.route.push_back(p); });
  plan.path = kept ? *kept : refinePath(chosen.route, c_.workingMap(), c_.oracle, radius, [this](Point2 p) {
    return c_.escapeCell(p);
  });
  c_.last_path = plan.path;
  plan.reason = std::string(chosen.cost.direct ? "direct frontier"
                            : chosen.grid      ? "frontier via a grid route (no graph route)"
                                               : "frontier via topological graph") +
                tally();
  plan.debug.chosen = debugCandidate(chosen.cost);
  std::vector<std::size_t> order(scored_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return costs[a].total < costs[b].total; });
  for (const std::size_t i : order) {
    if (i == pick || plan.debug.runners_up.size() >= kRunnersUp) continue;
    DebugCandidate d = debugCandidate(costs[i]);
    d.note = runnerUpNote(scored_[i], costs[i].total - chosen.cost.total);
    plan.debug.runners_up.push_back(std::move(d));
  }
  plan.debug.dropped = std::move(dropped_);
  return plan;
}

}  // namespace

Plan selectTarget(PlannerCore& core, const Pose2& robot) {
  return Selection(core, robot).run();
}

}  // namespace gvdtg::planner::internal
