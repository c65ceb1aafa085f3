// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/topo_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gvdtg/common/error.hpp"
#include "topology/internal/topo_graph_impl.hpp"

namespace gvdtg::topology {

const char* toString(EdgeKind k) {
  switch (k) {
    case EdgeKind::Center:
      return "center";
    case EdgeKind::Gvd:
      return "gvd";
    case EdgeKind::AStar:
      return "astar";
  }
  return "?";
}

void TopoGraphParams::validate() const {
  if (!(join_search_radius_m > 0.0) || !std::isfinite(join_search_radius_m)) {
    throw InvalidParamsError("TopoGraphParams: join_search_radius_m = " + std::to_string(join_search_radius_m) +
                             "; expected a finite value > 0");
  }
}

double ShortestPathTree::distanceTo(VertexRef v) const {
  const int i = graph ? graph->denseOf(TopoGraph::keyOf(v)) : -1;
  return i < 0 ? std::numeric_limits<double>::infinity() : attach_length_m + dist[static_cast<std::size_t>(i)];
}

TopoGraph::TopoGraph(TopoGraphParams params) : impl_(std::make_unique<Impl>()) {
  params.validate();
  impl_->params = params;
  impl_->arrays = internal::buildArrays(impl_->store);
}

TopoGraph::TopoGraph(TopoGraph&&) noexcept = default;
TopoGraph& TopoGraph::operator=(TopoGraph&&) noexcept = default;
TopoGraph::~TopoGraph() = default;

const GraphStats& TopoGraph::rebuild(const MeanShift& clusters, ConnectivityOracle& oracle) {
  impl_->store.clear();  // vertex keys start over: no cache's kept search applies
  impl_->maintainer.clear();
  impl_->joiner.clear();
  std::vector<GvdNode> all;
  all.reserve(clusters.nodes().size());
  for (const auto& [id, n] : clusters.nodes()) all.push_back(n);
  std::sort(all.begin(), all.end(), [](const GvdNode& a, const GvdNode& b) { return a.id < b.id; });
  MapDelta none;
  return update(clusters, all, {}, none, oracle);
}

const GraphStats& TopoGraph::update(const MeanShift& clusters, const std::vector<GvdNode>& added,
                                    const std::vector<int>& removed, const MapDelta& mask_delta,
                                    ConnectivityOracle& oracle) {
  Impl& m = *impl_;
  if (mask_delta.full_reset && m.store.vertexCount() > 0) return rebuild(clusters, oracle);
  m.stats = {};
  std::vector<int> relink = m.maintainer.followNodes(m.store, added, removed);
  if (!mask_delta.changed.empty()) {
    m.joiner.forgetFailures();
    m.stats.edges_rechecked = m.maintainer.followMask(m.store, clusters, mask_delta, oracle, relink);
  }
  std::sort(relink.begin(), relink.end());
  relink.erase(std::unique(relink.begin(), relink.end()), relink.end());
  for (const int id : relink) m.maintainer.linkGvd(m.store, id, clusters, oracle);
  m.maintainer.syncCentres(m.store, clusters, oracle);
  m.joiner.join(m.store, m.maintainer, clusters, oracle, m.params, m.stats);
  m.stats.vertices = m.store.vertexCount();
  m.stats.edges = m.store.edgeCount();
  m.stats.stranded = m.maintainer.strandedCount();
  m.arrays = internal::buildArrays(m.store);
  return m.stats;
}

std::vector<Edge> TopoGraph::edges() const {
  const std::vector<std::uint64_t> keys = impl_->store.sortedPairs();
  std::vector<Edge> out;
  out.reserve(keys.size());
  for (const std::uint64_t pk : keys) {
    const internal::EdgeData& e = impl_->store.edge(pk);
    out.push_back({refOf(static_cast<std::uint32_t>(pk >> 32)), refOf(static_cast<std::uint32_t>(pk)), e.kind,
                   e.length_m, e.path});
  }
  return out;
}

std::size_t TopoGraph::edgeCount() const {
  return impl_->store.edgeCount();
}
bool TopoGraph::hasVertex(VertexRef v) const {
  return impl_->store.isVertex(keyOf(v));
}
const GraphStats& TopoGraph::stats() const {
  return impl_->stats;
}
std::shared_ptr<const GraphArrays> TopoGraph::arrays() const {
  return impl_->arrays;
}
const std::vector<Point2>& TopoGraph::edgePath(std::uint32_t a, std::uint32_t b) const {
  return impl_->store.edge(internal::pairKey(a, b)).path;
}

Point2 TopoGraph::position(VertexRef v) const {
  if (!impl_->store.isVertex(keyOf(v))) {
    throw InvalidParamsError("TopoGraph::position(): no vertex " +
                             std::string(v.type == VertexType::Topo ? "topo " : "gvd ") + std::to_string(v.id));
  }
  return impl_->store.slot(keyOf(v)).position;
}

std::unordered_map<std::uint32_t, std::uint32_t> TopoGraph::components() const {
  std::unordered_map<std::uint32_t, std::uint32_t> label;
  const internal::GraphStore& store = impl_->store;
  store.forEachVertexKey([&](std::uint32_t s) {
    if (label.count(s)) return;
    std::vector<std::uint32_t> stack{s};
    label[s] = s;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const internal::Nbr& w : store.slot(v).nbrs) {
        if (label.emplace(w.key, s).second) stack.push_back(w.key);
      }
    }
  });
  return label;
}

}  // namespace gvdtg::topology
