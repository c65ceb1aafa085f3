// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/grid_algorithms.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <queue>

namespace gvdtg {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

double octile(int ax, int ay, int bx, int by) {
  const int dx = std::abs(ax - bx);
  const int dy = std::abs(ay - by);
  return (kSqrt2 - 1.0) * std::min(dx, dy) + std::max(dx, dy);
}

// A diagonal step is allowed only when both orthogonal neighbours are passable (no corner cutting).
bool stepAllowed(const OccupancyGrid& g, const Passable& passable, int x, int y, int k) {
  const int nx = x + kDx[k];
  const int ny = y + kDy[k];
  if (!g.inBounds(nx, ny) || !passable(nx, ny)) return false;
  if (k >= 4) return passable(x + kDx[k], y) && passable(x, y + kDy[k]);
  return true;
}

double stepCost(int k) {
  return k >= 4 ? kSqrt2 : 1.0;
}

struct QueueEntry {
  double f;
  double g;
  std::size_t idx;
  bool operator>(const QueueEntry& o) const { return f > o.f || (f == o.f && idx > o.idx); }
};
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

// Per-cell search state of A*, stored sparsely: an open-addressing table keyed by cell index, so
// a search costs in proportion to the cells it visits, not to the map (no O(map) allocation and
// fill per call: at 2000 x 2000 cells the dense arrays were 17 MB per side and call).
class SearchNodes {
 public:
  struct Node {
    std::size_t key = kEmpty;
    double g = std::numeric_limits<double>::infinity();
    std::int64_t parent = -1;
    bool closed = false;
  };
  SearchNodes() : slots_(1024) {}
  /// The node of cell `key`, created (g = inf, no parent, open) if absent.
  Node& at(std::size_t key) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    Node& n = slot(key);
    if (n.key == kEmpty) {
      n.key = key;
      ++used_;
    }
    return n;
  }
  double g(std::size_t key) const {
    const Node& n = const_cast<SearchNodes*>(this)->slot(key);
    return n.key == kEmpty ? std::numeric_limits<double>::infinity() : n.g;
  }
  bool closed(std::size_t key) const {
    const Node& n = const_cast<SearchNodes*>(this)->slot(key);
    return n.key != kEmpty && n.closed;
  }
  std::int64_t parent(std::size_t key) const {
    const Node& n = const_cast<SearchNodes*>(this)->slot(key);
    return n.key == kEmpty ? -1 : n.parent;
  }

 private:
  static constexpr std::size_t kEmpty = std::numeric_limits<std::size_t>::max();
  Node& slot(std::size_t key) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t h = (key * 0x9E3779B97F4A7C15ULL) >> 20;
    for (;; ++h) {
      Node& n = slots_[h & mask];
      if (n.key == key || n.key == kEmpty) return n;
    }
  }
  void grow() {
    std::vector<Node> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Node& n : old) {
      if (n.key != kEmpty) slot(n.key) = n;
    }
  }
  std::vector<Node> slots_;  // size: a power of two, at most half full
  std::size_t used_ = 0;
};

GridPath tracePath(const OccupancyGrid& g, const SearchNodes& nodes, std::size_t from_idx) {
  GridPath p;
  for (std::int64_t i = static_cast<std::int64_t>(from_idx); i >= 0; i = nodes.parent(static_cast<std::size_t>(i))) {
    p.cells.push_back(g.cellOf(static_cast<std::size_t>(i)));
  }
  std::reverse(p.cells.begin(), p.cells.end());
  return p;
}

}  // namespace

bool forEachSupercoverCell(CellIndex a, CellIndex b, const std::function<bool(int, int)>& visit) {
  return walkSupercover(a, b, visit);
}

std::vector<CellIndex> supercoverLine(CellIndex a, CellIndex b) {
  std::vector<CellIndex> out;
  forEachSupercoverCell(a, b, [&](int x, int y) {
    out.push_back({x, y});
    return true;
  });
  return out;
}

bool lineOfSight(const OccupancyGrid& grid, CellIndex a, CellIndex b) {
  return walkSupercover(a, b, [&](int x, int y) { return grid.isFree(x, y); });  // inlined walk, same cells
}

std::vector<CellIndex> diskOffsets(double radius_cells) {
  std::vector<CellIndex> out;
  const int r = static_cast<int>(std::ceil(radius_cells));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy <= radius_cells * radius_cells + 1e-9) out.push_back({dx, dy});
    }
  }
  return out;
}

std::vector<CellIndex> footprintOffsets(double radius_cells) {
  const double rc = radius_cells;
  const int r = static_cast<int>(std::ceil(rc + 0.5));
  std::vector<CellIndex> offsets;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const double ex = std::max(std::abs(dx) - 0.5, 0.0);
      const double ey = std::max(std::abs(dy) - 0.5, 0.0);
      if (ex * ex + ey * ey < rc * rc - 1e-9 || (dx == 0 && dy == 0)) offsets.push_back({dx, dy});
    }
  }
  return offsets;
}

std::vector<std::uint8_t> inflate(const OccupancyGrid& grid, double radius_m, bool unknown_blocks) {
  const int w = grid.width();
  const int h = grid.height();
  std::vector<std::uint8_t> blocked(grid.size(), 0);
  auto blocking = [&](int x, int y) {
    if (!grid.inBounds(x, y)) return true;
    const CellState s = grid(x, y);
    return s == CellState::Occupied || (unknown_blocks && s == CellState::Unknown);
  };
  // Offsets whose square lies within radius of the centre of the origin cell: a disk of
  // `radius_m` centred on a cell centre touches the blocking cell's square.
  const double rc = radius_m / grid.resolution();
  const std::vector<CellIndex> offsets = footprintOffsets(rc);
  // Only blocking cells with a non-blocking 4-neighbour can reach a free cell; interior ones are
  // covered by their boundary. Out-of-map blocking is stamped from the boundary ring.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!blocking(x, y)) continue;
      blocked[grid.index(x, y)] = 1;
      if (!blocking(x + 1, y) || !blocking(x - 1, y) || !blocking(x, y + 1) || !blocking(x, y - 1)) {
        for (const auto& o : offsets) {
          const int nx = x + o.x;
          const int ny = y + o.y;
          if (grid.inBounds(nx, ny)) blocked[grid.index(nx, ny)] = 1;
        }
      }
    }
  }
  // The map edge behaves as a wall.
  if (rc > 0.0) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int edge = std::min(std::min(x, w - 1 - x), std::min(y, h - 1 - y));
        if ((edge + 0.5) * (edge + 0.5) < rc * rc - 1e-9) blocked[grid.index(x, y)] = 1;
      }
    }
  }
  return blocked;
}

Passable passableFromMask(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked) {
  return [&grid, &blocked](int x, int y) { return grid.inBounds(x, y) && blocked[grid.index(x, y)] == 0; };
}

std::optional<CellIndex> nearestPassable(const OccupancyGrid& g, CellIndex c, const Passable& passable, int max_cells) {
  if (!g.inBounds(c)) return std::nullopt;
  if (passable(c.x, c.y)) return c;
  std::vector<int> depth(g.size(), -1);
  std::deque<CellIndex> queue{c};
  depth[g.index(c)] = 0;
  while (!queue.empty()) {
    const CellIndex q = queue.front();
    queue.pop_front();
    const int d = depth[g.index(q)];
    if (d >= max_cells) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{q.x + dx, q.y + dy};
        if (!g.inBounds(n) || depth[g.index(n)] >= 0) continue;
        depth[g.index(n)] = d + 1;
        if (passable(n.x, n.y)) return n;
        queue.push_back(n);
      }
    }
  }
  return std::nullopt;
}

GridPath aStar(const OccupancyGrid& grid, CellIndex start, CellIndex goal, const Passable& passable) {
  if (!grid.inBounds(start) || !grid.inBounds(goal) || !passable(start.x, start.y) || !passable(goal.x, goal.y)) {
    return {};
  }
  SearchNodes nodes;
  MinQueue open;
  const std::size_t s = grid.index(start);
  const std::size_t t = grid.index(goal);
  nodes.at(s).g = 0.0;
  open.push({octile(start.x, start.y, goal.x, goal.y), 0.0, s});
  while (!open.empty()) {
    const QueueEntry cur = open.top();
    open.pop();
    SearchNodes::Node& cn = nodes.at(cur.idx);
    if (cn.closed) continue;
    cn.closed = true;
    const double cur_g = cn.g;
    if (cur.idx == t) {
      GridPath p = tracePath(grid, nodes, t);
      p.length_cells = cur_g;
      return p;
    }
    const CellIndex c = grid.cellOf(cur.idx);
    for (int k = 0; k < 8; ++k) {
      if (!stepAllowed(grid, passable, c.x, c.y, k)) continue;
      const std::size_t ni = grid.index(c.x + kDx[k], c.y + kDy[k]);
      SearchNodes::Node& nn = nodes.at(ni);
      if (nn.closed) continue;
      const double ng = cur_g + stepCost(k);
      if (ng < nn.g) {
        nn.g = ng;
        nn.parent = static_cast<std::int64_t>(cur.idx);
        open.push({ng + octile(c.x + kDx[k], c.y + kDy[k], goal.x, goal.y), ng, ni});
      }
    }
  }
  return {};
}

GridPath bidirectionalAStar(const OccupancyGrid& grid, CellIndex start, CellIndex goal, const Passable& passable) {
  if (!grid.inBounds(start) || !grid.inBounds(goal) || !passable(start.x, start.y) || !passable(goal.x, goal.y)) {
    return {};
  }
  if (start == goal) return GridPath{{start}, 0.0};
  const double inf = std::numeric_limits<double>::infinity();
  struct Side {
    SearchNodes nodes;
    MinQueue open;
    CellIndex target;
  };
  Side sides[2];
  const CellIndex ends[2] = {start, goal};
  for (int s = 0; s < 2; ++s) {
    sides[s].target = ends[1 - s];
    const std::size_t i = grid.index(ends[s]);
    sides[s].nodes.at(i).g = 0.0;
    sides[s].open.push({octile(ends[s].x, ends[s].y, ends[1 - s].x, ends[1 - s].y), 0.0, i});
  }
  double best = inf;
  std::int64_t meet = -1;
  auto topF = [&](Side& sd) {
    while (!sd.open.empty() && sd.nodes.closed(sd.open.top().idx)) sd.open.pop();
    return sd.open.empty() ? inf : sd.open.top().f;
  };
  while (true) {
    const double f0 = topF(sides[0]);
    const double f1 = topF(sides[1]);
    // Each side's min f is a lower bound on any start-goal path through its open set.
    if (std::max(f0, f1) >= best || (f0 == inf && f1 == inf)) break;
    const int s = (sides[0].open.size() <= sides[1].open.size() && f0 != inf) || f1 == inf ? 0 : 1;
    Side& me = sides[s];
    Side& other = sides[1 - s];
    const QueueEntry cur = me.open.top();
    me.open.pop();
    SearchNodes::Node& cn = me.nodes.at(cur.idx);
    cn.closed = true;
    const double cur_g = cn.g;
    const CellIndex c = grid.cellOf(cur.idx);
    for (int k = 0; k < 8; ++k) {
      if (!stepAllowed(grid, passable, c.x, c.y, k)) continue;
      const int nx = c.x + kDx[k];
      const int ny = c.y + kDy[k];
      const std::size_t ni = grid.index(nx, ny);
      const double ng = cur_g + stepCost(k);
      SearchNodes::Node& nn = me.nodes.at(ni);
      if (ng < nn.g && !nn.closed) {
        nn.g = ng;
        nn.parent = static_cast<std::int64_t>(cur.idx);
        me.open.push({ng + octile(nx, ny, me.target.x, me.target.y), ng, ni});
      }
      const double og = other.nodes.g(ni);
      if (og < inf && nn.g + og < best) {
        best = nn.g + og;
        meet = static_cast<std::int64_t>(ni);
      }
    }
  }
  if (meet < 0) return {};
  GridPath fwd = tracePath(grid, sides[0].nodes, static_cast<std::size_t>(meet));
  GridPath bwd = tracePath(grid, sides[1].nodes, static_cast<std::size_t>(meet));
  // bwd runs goal → meet; append it reversed without repeating the meeting cell.
  for (auto it = bwd.cells.rbegin() + 1; it != bwd.cells.rend(); ++it) fwd.cells.push_back(*it);
  fwd.length_cells = best;
  return fwd;
}

std::vector<float> distanceField(const OccupancyGrid& grid, CellIndex source, const Passable& passable,
                                 double max_distance) {
  DistanceFieldWorkspace ws;
  distanceField(grid, source, passable, max_distance, ws);
  std::vector<float> dist(grid.size(), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < dist.size(); ++i) dist[i] = static_cast<float>(ws.at(i));
  return dist;
}

std::vector<float> distanceField(const OccupancyGrid& grid, CellIndex source,
                                 const std::vector<std::uint8_t>& passable) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<float> out(grid.size(), std::numeric_limits<float>::infinity());
  if (passable.size() != grid.size() || !grid.inBounds(source) || !passable[grid.index(source)]) return out;
  // The distances are kept in double, as in the predicate version, so that both give the same
  // floats; the buffer is reused per thread (a fresh one per call cost more in page faults than
  // the search).
  thread_local std::vector<double> g;
  g.assign(grid.size(), inf);
  const int w = grid.width(), h = grid.height();
  const auto ok = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && passable[grid.index(x, y)]; };
  // Dijkstra with one FIFO queue per step cost: the cells leave in order of distance, so each
  // queue receives its entries (distance popped + its step) in order, and the nearer of the two
  // heads is the heap's minimum; O(1) per cell instead of a heap's O(log n).
  struct Entry {
    double g;
    std::size_t idx;
  };
  thread_local std::vector<Entry> queue[2];
  std::size_t head[2] = {0, 0};
  queue[0].clear();
  queue[1].clear();
  const std::size_t s = grid.index(source);
  g[s] = 0.0;
  queue[0].push_back({0.0, s});
  for (;;) {
    const bool has0 = head[0] < queue[0].size(), has1 = head[1] < queue[1].size();
    if (!has0 && !has1) break;
    const int q = !has1 || (has0 && queue[0][head[0]].g <= queue[1][head[1]].g) ? 0 : 1;
    const Entry cur = queue[q][head[q]++];
    if (cur.g > g[cur.idx]) continue;
    out[cur.idx] = static_cast<float>(cur.g);
    const CellIndex c = grid.cellOf(cur.idx);
    bool straight[4];
    for (int k = 0; k < 4; ++k) straight[k] = ok(c.x + kDx[k], c.y + kDy[k]);
    for (int k = 0; k < 8; ++k) {
      // kDx/kDy: 0..3 the straight moves (+x, −x, +y, −y), 4..7 the diagonals, each allowed only
      // when both straight neighbours it passes are (no corner cutting).
      if (k < 4 ? !straight[k]
                : !(ok(c.x + kDx[k], c.y + kDy[k]) && straight[kDx[k] > 0 ? 0 : 1] && straight[kDy[k] > 0 ? 2 : 3])) {
        continue;
      }
      const std::size_t ni = grid.index(c.x + kDx[k], c.y + kDy[k]);
      const double ng = cur.g + stepCost(k);
      if (ng < g[ni]) {
        g[ni] = ng;
        queue[k < 4 ? 0 : 1].push_back({ng, ni});
      }
    }
  }
  return out;
}

void distanceField(const OccupancyGrid& grid, CellIndex source, const Passable& passable, double max_distance,
                   DistanceFieldWorkspace& ws) {
  std::vector<double>& g = ws.g_;
  const double inf = std::numeric_limits<double>::infinity();
  if (g.size() != grid.size()) {
    g.assign(grid.size(), inf);
    ws.reached_.clear();
  }
  for (const std::size_t i : ws.reached_) g[i] = inf;
  ws.reached_.clear();
  if (!grid.inBounds(source) || !passable(source.x, source.y)) return;
  // Every cell pushed is popped once with its final distance (Dijkstra): the pushed cells are
  // those the next call resets.
  MinQueue open;
  const std::size_t s = grid.index(source);
  g[s] = 0.0;
  ws.reached_.push_back(s);
  open.push({0.0, 0.0, s});
  while (!open.empty()) {
    const QueueEntry cur = open.top();
    open.pop();
    if (cur.g > g[cur.idx] || cur.g > max_distance) continue;
    const CellIndex c = grid.cellOf(cur.idx);
    for (int k = 0; k < 8; ++k) {
      if (!stepAllowed(grid, passable, c.x, c.y, k)) continue;
      const std::size_t ni = grid.index(c.x + kDx[k], c.y + kDy[k]);
      const double ng = cur.g + stepCost(k);
      if (ng < g[ni]) {
        if (g[ni] == inf) ws.reached_.push_back(ni);
        g[ni] = ng;
        open.push({ng, ng, ni});
      }
    }
  }
}

GridPath pathFromDistanceField(const OccupancyGrid& grid, const std::vector<float>& field, CellIndex goal,
                               const Passable& passable) {
  if (!grid.inBounds(goal) || !std::isfinite(field[grid.index(goal)])) return {};
  GridPath p;
  CellIndex cur = goal;
  p.cells.push_back(cur);
  p.length_cells = field[grid.index(goal)];
  while (field[grid.index(cur)] > 0.0f) {
    int best_k = -1;
    double best_v = field[grid.index(cur)];
    for (int k = 0; k < 8; ++k) {
      if (!stepAllowed(grid, passable, cur.x, cur.y, k)) continue;
      const double v = field[grid.index(cur.x + kDx[k], cur.y + kDy[k])] + stepCost(k);
      if (v <= best_v + 1e-4 && field[grid.index(cur.x + kDx[k], cur.y + kDy[k])] < field[grid.index(cur)]) {
        best_v = v;
        best_k = k;
      }
    }
    if (best_k < 0) return {};  // field not consistent with the predicate
    cur = {cur.x + kDx[best_k], cur.y + kDy[best_k]};
    p.cells.push_back(cur);
  }
  std::reverse(p.cells.begin(), p.cells.end());
  return p;
}

std::vector<int> labelComponents(const OccupancyGrid& grid, const Passable& passable) {
  std::vector<int> label(grid.size(), -1);
  std::vector<std::uint8_t> pass(grid.size(), 0);
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) pass[grid.index(x, y)] = passable(x, y) ? 1 : 0;
  }
  auto ok = [&](int x, int y) { return grid.inBounds(x, y) && pass[grid.index(x, y)]; };
  int next = 0;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < grid.size(); ++s) {
    if (!pass[s] || label[s] >= 0) continue;
    label[s] = next;
    stack.assign(1, s);
    while (!stack.empty()) {
      const CellIndex c = grid.cellOf(stack.back());
      stack.pop_back();
      for (int k = 0; k < 8; ++k) {
        const int nx = c.x + kDx[k];
        const int ny = c.y + kDy[k];
        if (!ok(nx, ny) || (k >= 4 && !(ok(nx, c.y) && ok(c.x, ny)))) continue;
        const std::size_t ni = grid.index(nx, ny);
        if (label[ni] >= 0) continue;
        label[ni] = next;
        stack.push_back(ni);
      }
    }
    ++next;
  }
  return label;
}

int LazyComponents::of(CellIndex c) {
  const int w = grid_.width(), h = grid_.height();
  if (!grid_.inBounds(c) || blocked_[grid_.index(c)] != 0) return -1;
  // Zero-initialised on first use: a large vector of zeros comes from fresh (untouched) pages,
  // so only the flooded cells cost.
  if (label_.empty()) label_.assign(grid_.size(), 0);
  const std::size_t s = grid_.index(c);
  if (label_[s] != 0) return static_cast<int>(label_[s] - 1);
  const std::uint32_t id = ++next_;
  auto ok = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && blocked_[grid_.index(x, y)] == 0; };
  label_[s] = id;
  stack_.assign(1, static_cast<std::uint32_t>(s));
  while (!stack_.empty()) {
    const std::size_t i = stack_.back();
    stack_.pop_back();
    const int x = static_cast<int>(i % static_cast<std::size_t>(w)),
              y = static_cast<int>(i / static_cast<std::size_t>(w));
    // labelComponents()'s moves: 4 straight, 4 diagonal when both straight neighbours are passable.
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!ok(nx, ny) || (k >= 4 && !(ok(nx, y) && ok(x, ny)))) continue;
      const std::size_t ni = grid_.index(nx, ny);
      if (label_[ni] != 0) continue;
      label_[ni] = id;
      stack_.push_back(static_cast<std::uint32_t>(ni));
    }
  }
  return static_cast<int>(id - 1);
}

std::vector<Point2> toWorld(const OccupancyGrid& grid, const std::vector<CellIndex>& cells) {
  std::vector<Point2> out;
  out.reserve(cells.size());
  for (const auto& c : cells) out.push_back(grid.cellToWorld(c));
  return out;
}

std::vector<CellIndex> shortcutPath(const std::vector<CellIndex>& cells, const Passable& passable) {
  if (cells.size() <= 2) return cells;
  std::vector<CellIndex> out{cells.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < cells.size()) {
    std::size_t next = anchor + 1;
    for (std::size_t j = cells.size() - 1; j > anchor + 1; --j) {
      if (forEachSupercoverCell(cells[anchor], cells[j], [&](int x, int y) { return passable(x, y); })) {
        next = j;
        break;
      }
    }
    out.push_back(cells[next]);
    anchor = next;
  }
  return out;
}

}  // namespace gvdtg
