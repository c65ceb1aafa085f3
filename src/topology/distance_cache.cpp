// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/distance_cache.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "gvdtg/common/error.hpp"
#include "topology/internal/kept_search.hpp"
#include "topology/internal/open_set.hpp"
#include "topology/internal/topo_graph_impl.hpp"

namespace gvdtg::topology {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Brings the kept searches up to the graph's journal: repaired by the changes since the last
// call, or all dropped when the graph is another, was rebuilt, or changed too much since.
void follow(DistanceCache::State& s, const internal::GraphStore& store) {
  const internal::ChangeJournal& j = store.journal();
  if (j.epoch != s.epoch || j.edge_end - s.seen_edges > internal::ChangeJournal::kMaxEdgeChanges) {
    s.kept.clear();
  } else if (!s.kept.empty()) {
    internal::PendingChanges changes;
    const std::uint64_t removed_first = j.removed_end - j.removed.size();
    for (std::size_t i = static_cast<std::size_t>(s.seen_removed - removed_first); i < j.removed.size(); ++i) {
      changes.removed.push_back(j.removed[i].second);
    }
    const std::uint64_t edges_first = j.edge_end - j.edges.size();
    changes.edges.assign(j.edges.begin() + static_cast<std::ptrdiff_t>(s.seen_edges - edges_first), j.edges.end());
    if (!changes.empty()) {
      std::erase_if(s.kept, [&](internal::KeptSearch& k) { return !internal::applyChanges(k, store, changes); });
    }
  }
  s.epoch = j.epoch;
  s.seen_edges = j.edge_end;
  s.seen_removed = j.removed_end;
}

// Fills `k` from the search just run (s.settled, s.dist, s.parent).
void keepSearch(DistanceCache::State& s, internal::KeptSearch& k, std::uint32_t source, bool exhausted,
                const GraphArrays& arr) {
  const std::vector<int>& settled = s.settled;
  k.source = source;
  k.used = s.calls;
  k.bound = exhausted ? kInf : s.dist[static_cast<std::size_t>(settled.back())];
  k.keys.clear();
  k.dist.clear();
  k.parent.assign(settled.size(), -1);
  k.first_child.assign(settled.size(), -1);
  k.next_sibling.assign(settled.size(), -1);
  k.prev_sibling.assign(settled.size(), -1);
  k.state.assign(settled.size(), internal::KeptSearch::kExact);
  // s.order[dense number] = index, set for a vertex before its children read it.
  for (std::size_t i = 0; i < settled.size(); ++i) {
    const auto vi = static_cast<std::size_t>(settled[i]);
    const int p = s.parent[vi];
    k.keys.push_back(arr.keys[vi]);
    k.dist.push_back(s.dist[vi]);
    k.setParent(static_cast<int>(i), p < 0 ? -1 : s.order[static_cast<std::size_t>(p)]);
    s.order[vi] = static_cast<int>(i);
  }
  k.index();
}

// A kept search answers when it settled every target that is a vertex (or, complete, knows the
// others are unreachable). Fills `out` when it does.
bool answer(const internal::KeptSearch& k, const GraphArrays& arr, const std::vector<VertexRef>& targets,
            double attach_length_m, std::vector<double>& out) {
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::uint32_t tk = TopoGraph::keyOf(targets[t]);
    if (arr.denseOf(tk) < 0) continue;
    const int i = k.find(tk);
    if (k.exact(i)) {
      out[t] = attach_length_m + k.dist[static_cast<std::size_t>(i)];
    } else if (k.lowerBound(i) != kInf) {
      std::fill(out.begin(), out.end(), kInf);
      return false;  // (a complete search knows that what it did not settle is unreachable)
    }
  }
  return true;
}

// Dijkstra from dense number `src` until every target is settled (or the graph is exhausted);
// fills `out` and leaves the search in s.settled / s.dist / s.parent. Returns whether the open
// set ran empty.
bool search(DistanceCache::State& s, const GraphArrays& arr, int src, const std::vector<VertexRef>& targets,
            double attach_length_m, std::vector<double>& out) {
  int left = 0;
  for (const VertexRef& t : targets) {
    const int ti = arr.denseOf(TopoGraph::keyOf(t));
    if (ti >= 0 && s.wanted[static_cast<std::size_t>(ti)]++ == 0) ++left;
  }
  internal::OpenSet open(s.heap, s.heap_pos, s.dist.data());
  s.dist[static_cast<std::size_t>(src)] = 0.0;
  s.touched.push_back(src);
  open.pushOrDecrease(src);
  s.settled.clear();
  while (!open.empty() && left > 0) {
    const int v = open.pop();
    const auto vi = static_cast<std::size_t>(v);
    s.done[vi] = 1;
    s.settled.push_back(v);
    if (s.wanted[vi] > 0) --left;
    const double d = s.dist[vi];
    for (int e = arr.start[vi]; e < arr.start[vi + 1]; ++e) {
      const auto w = static_cast<std::size_t>(arr.to[static_cast<std::size_t>(e)]);
      const double nd = d + arr.len[static_cast<std::size_t>(e)];
      if (nd < s.dist[w]) {
        if (s.dist[w] == kInf) s.touched.push_back(static_cast<int>(w));
        s.dist[w] = nd;
        s.parent[w] = v;
        open.pushOrDecrease(static_cast<int>(w));
      }
    }
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const int tk = arr.denseOf(TopoGraph::keyOf(targets[t]));
    if (tk >= 0 && s.done[static_cast<std::size_t>(tk)])
      out[t] = attach_length_m + s.dist[static_cast<std::size_t>(tk)];
  }
  const bool exhausted = open.empty();
  open.clear();
  return exhausted;
}

// Resets the buffers search() set for `targets`.
void resetSearch(DistanceCache::State& s, const GraphArrays& arr, const std::vector<VertexRef>& targets) {
  for (const VertexRef& t : targets) {
    const int ti = arr.denseOf(TopoGraph::keyOf(t));
    if (ti >= 0) s.wanted[static_cast<std::size_t>(ti)] = 0;
  }
  for (const int v : s.touched) {
    s.dist[static_cast<std::size_t>(v)] = kInf;
    s.done[static_cast<std::size_t>(v)] = 0;
    s.parent[static_cast<std::size_t>(v)] = -1;
  }
  s.touched.clear();
}

}  // namespace

DistanceCache::DistanceCache() : state_(std::make_unique<State>()) {}
DistanceCache::DistanceCache(const DistanceCache& other) : state_(std::make_unique<State>(*other.state_)) {}
DistanceCache& DistanceCache::operator=(const DistanceCache& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
DistanceCache::DistanceCache(DistanceCache&&) noexcept = default;
DistanceCache& DistanceCache::operator=(DistanceCache&&) noexcept = default;
DistanceCache::~DistanceCache() = default;

const DistanceCache::SearchCounts& DistanceCache::searchCounts() const {
  return state_->counts;
}

std::vector<std::vector<double>> DistanceCache::distancesFrom(const TopoGraph& graph,
                                                              const std::vector<Point2>& sources,
                                                              const std::vector<std::vector<VertexRef>>& targets,
                                                              ConnectivityOracle& oracle) {
  if (sources.size() != targets.size()) {
    throw InvalidParamsError("DistanceCache::distancesFrom(): " + std::to_string(sources.size()) + " sources but " +
                             std::to_string(targets.size()) + " target lists; expected one list per source");
  }
  std::vector<std::vector<double>> out(sources.size());
  for (std::size_t s = 0; s < sources.size(); ++s) out[s].assign(targets[s].size(), kInf);
  if (sources.empty()) return out;
  State& st = *state_;
  const internal::GraphStore& store = graph.impl_->store;
  follow(st, store);
  const std::uint64_t call = ++st.calls;
  // Dijkstra's settled distances are min over neighbours of fl(d(u) + length), whatever the
  // order the neighbours are relaxed in, so they equal shortestPaths()'s.
  const std::shared_ptr<const GraphArrays> arr = graph.arrays();
  const std::size_t n = arr->keys.size();
  st.dist.assign(n, kInf);
  st.done.assign(n, 0);
  st.wanted.assign(n, 0);
  st.parent.assign(n, -1);
  st.order.resize(n);
  st.touched.clear();
  st.heap.clear();
  st.heap_pos.assign(n, -1);
  for (std::size_t s = 0; s < sources.size(); ++s) {
    ShortestPathTree tree;
    if (!internal::attachSource(store, sources[s], oracle, tree)) continue;
    const std::uint32_t src_key = TopoGraph::keyOf(tree.attach);
    auto kept = std::find_if(st.kept.begin(), st.kept.end(),
                             [&](const internal::KeptSearch& k) { return k.source == src_key; });
    if (kept != st.kept.end() && answer(*kept, *arr, targets[s], tree.attach_length_m, out[s])) {
      kept->used = call;
      ++st.counts.reused;
      continue;
    }
    ++st.counts.searched;
    const bool exhausted = search(st, *arr, arr->denseOf(src_key), targets[s], tree.attach_length_m, out[s]);
    // Keep the search for the next calls.
    if (st.settled.empty()) {
      if (kept != st.kept.end()) st.kept.erase(kept);
    } else {
      if (kept == st.kept.end()) kept = st.kept.insert(st.kept.end(), internal::KeptSearch{});
      keepSearch(st, *kept, src_key, exhausted, *arr);
    }
    resetSearch(st, *arr, targets[s]);
  }
  // Searches no source asked for in the last few calls are dropped.
  constexpr std::uint64_t kKeepCalls = 3;
  std::erase_if(st.kept, [&](const internal::KeptSearch& k) { return k.used + kKeepCalls <= call; });
  return out;
}

}  // namespace gvdtg::topology
