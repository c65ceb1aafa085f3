// SPDX-License-Identifier: BSD-3-Clause
#include "topology/internal/kept_search.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace gvdtg::topology::internal {
namespace {

std::size_t slotOf(std::uint32_t key, std::size_t mask) {
  return (static_cast<std::size_t>(key) * 0x9E3779B1U) & mask;
}

using Seed = std::tuple<double, std::uint32_t, int>;  // (distance, key, parent index)

// Dijkstra over the current graph from the `seeds`, through the vertices it brings below their
// lowerBound(), which it settles at their new distance. Values do not depend on the order
// vertices are settled in (Dijkstra's sums are the least route sums), only the parents of ties do.
void repair(KeptSearch& k, const GraphStore& store, std::vector<Seed>& seeds) {
  std::make_heap(seeds.begin(), seeds.end(), std::greater<>());
  while (!seeds.empty()) {
    std::pop_heap(seeds.begin(), seeds.end(), std::greater<>());
    const auto [d, key, from] = seeds.back();
    seeds.pop_back();
    int i = k.find(key);
    if (d >= k.lowerBound(i)) continue;
    if (i < 0) i = k.add(key);
    const auto ii = static_cast<std::size_t>(i);
    k.dist[ii] = d;
    k.setParent(i, from);
    k.state[ii] = KeptSearch::kExact;
    for (const Nbr& w : store.slot(key).nbrs) {
      const double nd = d + w.length_m;
      if (nd < k.lowerBound(k.find(w.key))) {
        seeds.push_back(Seed{nd, w.key, i});
        std::push_heap(seeds.begin(), seeds.end(), std::greater<>());
      }
    }
  }
}

// The entries whose distance the changes leave unknown: removed vertices, and vertices whose
// tree edge to their parent changed. False when the source was removed.
bool changedRoots(const KeptSearch& k, const PendingChanges& changes, std::vector<int>& roots) {
  roots.clear();
  for (const std::uint32_t r : changes.removed) {
    if (r == k.source) return false;
    const int i = k.find(r);
    if (k.exact(i)) roots.push_back(i);
  }
  for (const EdgeChange& c : changes.edges) {
    if (c.before == c.after) continue;  // (false when either is NaN)
    for (const auto& [x, y] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
      const int iy = k.find(y);
      if (k.exact(iy) && k.parent[static_cast<std::size_t>(iy)] >= 0 &&
          k.parent[static_cast<std::size_t>(iy)] == k.find(x)) {
        roots.push_back(iy);
      }
    }
  }
  return true;
}

// Unsettles the subtrees below `roots` (breadth first) and adds to `seeds` the routes into them
// from the settled vertices left.
void unsettleSubtrees(KeptSearch& k, const GraphStore& store, const std::vector<int>& roots, std::vector<Seed>& seeds) {
  std::vector<int> queue;
  for (const int r : roots) {
    if (!k.exact(r)) continue;
    k.state[static_cast<std::size_t>(r)] = KeptSearch::kUnsettled;
    queue.push_back(r);
  }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    for (int c = k.first_child[static_cast<std::size_t>(queue[q])]; c >= 0;
         c = k.next_sibling[static_cast<std::size_t>(c)]) {
      if (!k.exact(c)) continue;
      k.state[static_cast<std::size_t>(c)] = KeptSearch::kUnsettled;
      queue.push_back(c);
    }
  }
  for (const int v : queue) {
    const std::uint32_t key = k.keys[static_cast<std::size_t>(v)];
    if (!store.isVertex(key)) continue;
    for (const Nbr& w : store.slot(key).nbrs) {
      const int iw = k.find(w.key);
      if (k.exact(iw)) seeds.emplace_back(k.dist[static_cast<std::size_t>(iw)] + w.length_m, key, iw);
    }
  }
}

}  // namespace

void KeptSearch::index() {
  std::size_t cap = 16;
  while (cap < 2 * keys.size()) cap *= 2;
  table.assign(cap, -1);
  const std::size_t mask = cap - 1;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::size_t h = slotOf(keys[i], mask);
    while (table[h] >= 0) h = (h + 1) & mask;
    table[h] = static_cast<int>(i);
  }
}

int KeptSearch::find(std::uint32_t key) const {
  const std::size_t mask = table.size() - 1;
  for (std::size_t h = slotOf(key, mask);; h = (h + 1) & mask) {
    const int i = table[h];
    if (i < 0 || keys[static_cast<std::size_t>(i)] == key) return i;
  }
}

int KeptSearch::add(std::uint32_t key) {
  const int i = static_cast<int>(keys.size());
  keys.push_back(key);
  dist.push_back(bound);
  parent.push_back(-1);
  first_child.push_back(-1);
  next_sibling.push_back(-1);
  prev_sibling.push_back(-1);
  state.push_back(kUnsettled);
  if (2 * keys.size() > table.size()) {
    index();
  } else {
    const std::size_t mask = table.size() - 1;
    std::size_t h = slotOf(key, mask);
    while (table[h] >= 0) h = (h + 1) & mask;
    table[h] = i;
  }
  return i;
}

void KeptSearch::setParent(int i, int p) {
  const auto ii = static_cast<std::size_t>(i);
  if (const int old = parent[ii]; old >= 0) {
    const int prev = prev_sibling[ii], next = next_sibling[ii];
    (prev >= 0 ? next_sibling[static_cast<std::size_t>(prev)] : first_child[static_cast<std::size_t>(old)]) = next;
    if (next >= 0) prev_sibling[static_cast<std::size_t>(next)] = prev;
  }
  parent[ii] = p;
  prev_sibling[ii] = -1;
  next_sibling[ii] = -1;
  if (p < 0) return;
  const auto pp = static_cast<std::size_t>(p);
  next_sibling[ii] = first_child[pp];
  if (first_child[pp] >= 0) prev_sibling[static_cast<std::size_t>(first_child[pp])] = i;
  first_child[pp] = i;
}

bool applyChanges(KeptSearch& k, const GraphStore& store, const PendingChanges& changes) {
  // A kept search's distances are Dijkstra's: each settled vertex's is its tree parent's plus the
  // edge between them, no edge offers a settled vertex less, and every unsettled vertex is at
  // least `bound` away. After a change:
  // 1. A removed vertex is unsettled, and so is every vertex whose tree route lost or changed an
  //    edge (the subtrees below such edges): their distances are no longer known.
  // 2. Every other settled vertex keeps an intact route, so its distance is at most the kept
  //    one, and lowerBound() is still a lower bound for every vertex unless a route uses a new or
  //    changed edge x-y with fl(lowerBound(x) + length) < lowerBound(y), or enters an unsettled
  //    vertex of step 1 from a settled one (removing edges only lengthens routes, and
  //    floating-point sums are monotone, so this holds for the rounded sums Dijkstra adds up).
  // 3. repair() from those edges settles every vertex some route brings below its bound.
  // The search then holds Dijkstra's distances of the changed graph again.
  std::vector<int> roots;
  if (!changedRoots(k, changes, roots)) return false;
  std::vector<Seed> seeds;
  if (!roots.empty()) unsettleSubtrees(k, store, roots, seeds);
  for (const EdgeChange& c : changes.edges) {
    if (std::isnan(c.after)) continue;
    for (const auto& [x, y] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
      const int ix = k.find(x);
      if (!k.exact(ix)) continue;
      const double d = k.dist[static_cast<std::size_t>(ix)] + c.after;
      if (d < k.lowerBound(k.find(y))) seeds.emplace_back(d, y, ix);
    }
  }
  repair(k, store, seeds);
  return true;
}

}  // namespace gvdtg::topology::internal
