// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/regions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gvdtg::topology {
namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int v) {
    while (parent_[v] != v) {
      parent_[v] = parent_[parent_[v]];
      v = parent_[v];
    }
    return v;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

double cross(Point2 o, Point2 a, Point2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain: the hull counter-clockwise from the lowest-leftmost point, closed.
std::vector<Point2> convexHull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  std::vector<Point2> hull(2 * p.size());
  std::size_t k = 0;
  for (const Point2& q : p) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= 0.0) --k;
    hull[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k);  // the last point is the first again
  return hull;
}

// Whether the floor is a constriction: Occupied cells within `radius_m` in two opposite
// directions (a door's two frames, a narrow corridor's walls). A point beside one wall, or
// in a corner, is none: walls at 90 degrees give no opposite pair within the radius unless the
// point is nearer than radius / sqrt(2) to both.
class ConstrictionProbe {
 public:
  ConstrictionProbe(const OccupancyGrid& map, double radius_m) : map_(map), radius_(radius_m) {}

  /// Some opposite pair of 12 (every 15 degrees) is blocked on both sides.
  bool constrictedAt(Point2 p) const {
    for (int k = 0; k < 12; ++k) {
      const double a = M_PI * k / 12.0;
      if (hit(p, a) && hit(p, a + M_PI)) return true;
    }
    return false;
  }
  /// The polyline passes a constriction: at some point of it (sampled every cell) an opposite
  /// pair within 45 degrees of square to its direction is blocked on both sides. Square-ish, as
  /// a route ahead of a door has the frames ahead of it, not beside it.
  bool passesBetween(const std::vector<Point2>& poly) const {
    const double res = map_.resolution();
    for (std::size_t i = 1; i < poly.size(); ++i) {
      const Point2 d = poly[i] - poly[i - 1];
      const double len = std::hypot(d.x, d.y);
      if (len < 1e-9) continue;
      const double square = std::atan2(d.y, d.x) + M_PI / 2.0;
      const int n = std::max(1, static_cast<int>(std::ceil(len / res)));
      for (int k = 0; k <= n; ++k) {
        const Point2 p = poly[i - 1] + (static_cast<double>(k) / n) * d;
        for (int j = -3; j <= 3; ++j) {
          const double a = square + j * M_PI / 12.0;
          if (hit(p, a) && hit(p, a + M_PI)) return true;
        }
      }
    }
    return false;
  }

 private:
  // An Occupied cell within radius_ of p in direction a, marched every half cell (the map edge
  // stops the march: the GVD's radii are not stopped by it either).
  bool hit(Point2 p, double a) const {
    const double res = map_.resolution();
    const double cx = std::cos(a), cy = std::sin(a);
    for (double t = res / 2.0; t <= radius_ + 1e-9; t += res / 2.0) {
      const CellIndex c = map_.worldToCell({p.x + t * cx, p.y + t * cy});
      if (!map_.inBounds(c)) return false;
      if (map_(c.x, c.y) == CellState::Occupied) return true;
    }
    return false;
  }
  const OccupancyGrid& map_;
  double radius_;
};

}  // namespace

void RegionMap::clear() {
  region_of_dense_.clear();
  arrays_.reset();
  regions_.clear();
}

namespace {

// What build() knows of each vertex, by the graph arrays' dense number.
struct Vertices {
  std::vector<char> gvd, door;
  std::vector<Point2> pos;
  std::vector<double> radius;  // a centre's clearance is not known: 0
};

Vertices classify(const TopoGraph& graph, const GraphArrays& g, const MeanShift& clusters,
                  const ConstrictionProbe& probe, double door_radius_m) {
  const std::size_t n = g.keys.size();
  Vertices out{std::vector<char>(n, 0), std::vector<char>(n, 0), std::vector<Point2>(n), std::vector<double>(n, 0.0)};
  for (std::size_t v = 0; v < n; ++v) {
    const VertexRef ref = TopoGraph::refOf(g.keys[v]);
    out.pos[v] = graph.position(ref);
    if (ref.type != VertexType::Gvd) continue;
    const GvdNode* node = clusters.node(ref.id);
    if (node == nullptr) continue;
    out.gvd[v] = 1;
    out.radius[v] = node->radius_m;
    out.door[v] = node->radius_m < door_radius_m && probe.constrictedAt(node->position) ? 1 : 0;
  }
  return out;
}

// Floor vertices (centres and GVD nodes that are no door) joined by an edge free of
// constrictions lie in one component; so do door nodes joined by an edge.
void joinComponents(const TopoGraph& graph, const GraphArrays& g, const Vertices& vx, const ConstrictionProbe& probe,
                    double door_radius_m, UnionFind& joined) {
  const int n = static_cast<int>(g.keys.size());
  for (int v = 0; v < n; ++v) {
    for (int e = g.start[v]; e < g.start[v + 1]; ++e) {
      const int u = g.to[e];
      if (u <= v || vx.door[u] != vx.door[v]) continue;
      // Each GVD disk is free of obstacles, so a point at route distance t from a lies at least
      // max(r_a - t, r_b - (len - t)) >= (r_a + r_b - len) / 2 from every obstacle: only edges
      // below door_radius_m by that bound are probed.
      if (!vx.door[v] && (vx.radius[u] + vx.radius[v] - g.len[e]) / 2.0 < door_radius_m &&
          probe.passesBetween(graph.edgePath(g.keys[v], g.keys[u]))) {
        continue;
      }
      joined.unite(u, v);
    }
  }
}

// Each vertex's region root: a door component with exactly one floor neighbour is a niche of
// it and takes its root; `passage` marks the door components between two or more.
std::vector<int> regionRoots(const GraphArrays& g, const Vertices& vx, UnionFind& joined, std::vector<char>& passage) {
  const int n = static_cast<int>(g.keys.size());
  // The floor components each door component touches (the smallest two tell "none", "one" and
  // "two or more").
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> first(n, kNone), second(n, kNone);
  for (int v = 0; v < n; ++v) {
    if (!vx.door[v]) continue;
    const int d = joined.find(v);
    for (int e = g.start[v]; e < g.start[v + 1]; ++e) {
      if (vx.door[g.to[e]]) continue;
      const int f = joined.find(g.to[e]);
      if (f == first[d] || f == second[d]) continue;
      second[d] = std::min(second[d], std::max(f, first[d]));
      first[d] = std::min(first[d], f);
    }
  }
  std::vector<int> root(n, -1);
  passage.assign(n, 0);
  for (int v = 0; v < n; ++v) {
    const int r = joined.find(v);
    const bool niche = vx.door[v] && first[r] != kNone && second[r] == kNone;
    root[v] = niche ? first[r] : r;
    if (vx.door[v] && !niche) passage[r] = second[r] != kNone ? 1 : 0;
  }
  return root;
}

}  // namespace

void RegionMap::build(const TopoGraph& graph, const MeanShift& clusters, const OccupancyGrid& map,
                      double door_radius_m) {
  clear();
  arrays_ = graph.arrays();
  if (!arrays_) return;
  const GraphArrays& g = *arrays_;
  const int n = static_cast<int>(g.keys.size());
  const ConstrictionProbe probe(map, door_radius_m);
  const Vertices vx = classify(graph, g, clusters, probe, door_radius_m);
  UnionFind joined(static_cast<std::size_t>(n));
  joinComponents(graph, g, vx, probe, door_radius_m, joined);
  std::vector<char> passage;
  const std::vector<int> root = regionRoots(g, vx, joined, passage);
  // Number the regions by their smallest GVD node id: dense numbers ascend with the vertex key,
  // and among GVD vertices with the node id.
  std::vector<int> id_of_root(n, -1);
  region_of_dense_.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    if (!vx.gvd[v]) continue;
    int& id = id_of_root[root[v]];
    if (id < 0) {
      id = static_cast<int>(regions_.size());
      regions_.push_back(Region{id, passage[root[v]] != 0, 0, {}, 0.0, 0.0, {}});
    }
    region_of_dense_[v] = id;
    Region& r = regions_[id];
    ++r.nodes;
    r.centroid.x += vx.pos[v].x;
    r.centroid.y += vx.pos[v].y;
    r.radius_max_m = std::max(r.radius_max_m, vx.radius[v]);
  }
  for (int v = 0; v < n; ++v) {
    if (!vx.gvd[v]) region_of_dense_[v] = id_of_root[root[v]];  // a centre: its floor region's, if any
  }
  for (Region& r : regions_) {
    r.centroid.x /= static_cast<double>(r.nodes);
    r.centroid.y /= static_cast<double>(r.nodes);
  }
  addUnknownArea(map, vx.gvd, vx.pos, vx.radius);
  addOutlines(vx.gvd, vx.pos, vx.radius);
}

void RegionMap::addOutlines(const std::vector<char>& gvd, const std::vector<Point2>& pos,
                            const std::vector<double>& radius) {
  std::vector<std::vector<Point2>> points(regions_.size());
  constexpr int kRim = 8;
  for (std::size_t v = 0; v < gvd.size(); ++v) {
    if (!gvd[v]) continue;
    std::vector<Point2>& p = points[static_cast<std::size_t>(region_of_dense_[v])];
    for (int k = 0; k < kRim; ++k) {
      const double a = 2.0 * M_PI * k / kRim;
      p.push_back({pos[v].x + radius[v] * std::cos(a), pos[v].y + radius[v] * std::sin(a)});
    }
  }
  for (std::size_t r = 0; r < regions_.size(); ++r) regions_[r].outline = convexHull(std::move(points[r]));
}

void RegionMap::addUnknownArea(const OccupancyGrid& map, const std::vector<char>& gvd, const std::vector<Point2>& pos,
                               const std::vector<double>& radius) {
  // Unknown does not stop a GVD radius, so a node's disk holds the Unknown its region still has
  // to see; a cell in several disks counts once, for the node of the smallest id.
  std::vector<char> counted(map.size(), 0);
  const double res = map.resolution();
  for (std::size_t v = 0; v < gvd.size(); ++v) {
    if (!gvd[v]) continue;
    Region& region = regions_[static_cast<std::size_t>(region_of_dense_[v])];
    const CellIndex c = map.worldToCell(pos[v]);
    const int reach = static_cast<int>(std::ceil(radius[v] / res));
    for (int y = std::max(0, c.y - reach); y <= std::min(map.height() - 1, c.y + reach); ++y) {
      for (int x = std::max(0, c.x - reach); x <= std::min(map.width() - 1, c.x + reach); ++x) {
        const std::size_t i = map.index(x, y);
        if (counted[i] || map(x, y) != CellState::Unknown) continue;
        if (distance(map.cellToWorld({x, y}), pos[v]) > radius[v]) continue;
        counted[i] = 1;
        region.unknown_m2 += res * res;
      }
    }
  }
}

int RegionMap::regionOf(int gvd_id) const {
  return gvd_id < 0 ? -1 : regionOfVertex({VertexType::Gvd, gvd_id});
}

int RegionMap::regionOfVertex(VertexRef v) const {
  if (!arrays_ || v.id < 0) return -1;
  const int d = arrays_->denseOf(TopoGraph::keyOf(v));
  return d < 0 ? -1 : region_of_dense_[d];
}

}  // namespace gvdtg::topology
