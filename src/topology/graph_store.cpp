// SPDX-License-Identifier: BSD-3-Clause
#include "topology/internal/graph_store.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>
#include <string>

namespace gvdtg::topology::internal {
namespace {

std::uint64_t nextEpoch() {
  static std::atomic<std::uint64_t> epochs{0};
  return ++epochs;
}

// Sets the length of the neighbour `key` in `nbrs`, adding it when absent.
void setNbr(std::vector<Nbr>& nbrs, std::uint32_t key, double len) {
  for (Nbr& n : nbrs) {
    if (n.key == key) {
      n.length_m = len;
      return;
    }
  }
  nbrs.push_back({key, len});
}

void eraseNbr(std::vector<Nbr>& nbrs, std::uint32_t key) {
  for (Nbr& n : nbrs) {
    if (n.key == key) {
      n = nbrs.back();
      nbrs.pop_back();
      return;
    }
  }
}

}  // namespace

double polylineLength(const std::vector<Point2>& p) {
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) len += distance(p[i - 1], p[i]);
  return len;
}

void ChangeJournal::restart() {
  epoch = nextEpoch();
  edge_end = 0;
  removed_end = 0;
  edges.clear();
  removed.clear();
}

void ChangeJournal::logEdge(const EdgeChange& c) {
  edges.push_back(c);
  ++edge_end;
  if (edges.size() > kMaxEdgeChanges) edges.pop_front();
  // A cache that saw fewer than edge_end - kMaxEdgeChanges edge changes forgets its searches; any
  // other asked after these removals.
  while (!removed.empty() && removed.front().first + kMaxEdgeChanges < edge_end) removed.pop_front();
}

void ChangeJournal::logRemoved(std::uint32_t key) {
  removed.emplace_back(edge_end, key);
  ++removed_end;
}

GraphStore::GraphStore() {
  journal_.restart();
}

void GraphStore::clear() {
  slots_.clear();
  live_bits_.clear();
  vertex_count_ = 0;
  edges_.clear();
  edge_boxes_.clear();
  vertex_index_.clear();
  join_log_.clear();
  journal_.restart();
}

const Slot& GraphStore::vertex(std::uint32_t k) const {
  if (!isVertex(k)) throw std::out_of_range("TopoGraph: no vertex with key " + std::to_string(k));
  return slots_[k];
}

void GraphStore::addVertex(std::uint32_t k, Point2 p, CellIndex c) {
  if (isVertex(k)) return;
  if (k >= slots_.size()) {
    slots_.resize(static_cast<std::size_t>(k) + 1);
    live_bits_.resize(slots_.size() / 64 + 1, 0);
  }
  live_bits_[k / 64] |= std::uint64_t{1} << (k % 64);
  Slot& s = slots_[k];
  s.position = p;
  s.cell = c;
  s.live = true;
  s.nbrs.clear();
  ++vertex_count_;
  if (join_log_.on) {
    join_log_.added.push_back(k);
    join_log_.full = join_log_.full || join_log_.added.size() > JoinLog::kMaxEntries;
  }
  vertex_index_.insert(static_cast<int>(k), p);
}

void GraphStore::removeVertex(std::uint32_t k) {
  if (!isVertex(k)) return;
  std::vector<Nbr> nbrs;
  nbrs.swap(slots_[k].nbrs);
  for (const Nbr& n : nbrs) removeEdge(k, n.key);
  nbrs.clear();
  slots_[k].nbrs.swap(nbrs);  // keep the capacity for the key's next vertex
  slots_[k].live = false;
  live_bits_[k / 64] &= ~(std::uint64_t{1} << (k % 64));
  --vertex_count_;
  journal_.logRemoved(k);
  vertex_index_.erase(static_cast<int>(k));
}

void GraphStore::addEdge(std::uint32_t a, std::uint32_t b, EdgeKind kind, std::vector<Point2> path,
                         const OccupancyGrid& grid) {
  if (a > b) {
    std::swap(a, b);
    std::reverse(path.begin(), path.end());
  }
  if (!isVertex(a) || !isVertex(b)) throw std::out_of_range("TopoGraph::addEdge(): an end is not a vertex");
  const double len = polylineLength(path);
  CellRect cells;
  for (const Point2& p : path) {
    const CellIndex c = grid.worldToCell(p);
    cells = cells.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
  }
  const std::uint64_t pk = pairKey(a, b);
  const auto [it, fresh] = edges_.try_emplace(pk);
  journal_.logEdge({a, b, fresh ? std::numeric_limits<double>::quiet_NaN() : it->second.length_m, len});
  const auto slot = fresh ? static_cast<std::uint32_t>(edge_boxes_.size()) : it->second.box_slot;
  if (fresh) {
    edge_boxes_.push_back({cells, pk});
  } else {
    edge_boxes_[slot].cells = cells;
  }
  it->second = EdgeData{kind, len, std::move(path), slot};
  setNbr(slots_[a].nbrs, b, len);
  setNbr(slots_[b].nbrs, a, len);
}

void GraphStore::removeEdge(std::uint32_t a, std::uint32_t b) {
  const auto it = edges_.find(pairKey(a, b));
  if (it == edges_.end()) return;
  journal_.logEdge({a, b, it->second.length_m, std::numeric_limits<double>::quiet_NaN()});
  if (join_log_.on) {
    join_log_.removed.emplace_back(a, b);
    join_log_.full = join_log_.full || join_log_.removed.size() > JoinLog::kMaxEntries;
  }
  const std::uint32_t slot = it->second.box_slot;
  edges_.erase(it);
  if (slot + 1 != edge_boxes_.size()) {
    edge_boxes_[slot] = edge_boxes_.back();
    edges_.at(edge_boxes_[slot].pair).box_slot = slot;
  }
  edge_boxes_.pop_back();
  eraseNbr(slots_[a].nbrs, b);
  eraseNbr(slots_[b].nbrs, a);
}

const EdgeData* GraphStore::findEdge(std::uint32_t a, std::uint32_t b) const {
  const auto it = edges_.find(pairKey(a, b));
  return it == edges_.end() ? nullptr : &it->second;
}

std::vector<std::uint64_t> GraphStore::sortedPairs() const {
  std::vector<std::uint64_t> keys;
  keys.reserve(edges_.size());
  for (const auto& [pk, e] : edges_) keys.push_back(pk);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<Point2> GraphStore::straightPath(std::uint32_t a, std::uint32_t b, const ConnectivityOracle& oracle) const {
  std::vector<Point2> p;
  const Slot& sa = vertex(a);
  const Slot& sb = vertex(b);
  pushDistinct(p, sa.position);
  pushDistinct(p, oracle.grid().cellToWorld(sa.cell));
  pushDistinct(p, oracle.grid().cellToWorld(sb.cell));
  pushDistinct(p, sb.position);
  return p;
}

}  // namespace gvdtg::topology::internal
