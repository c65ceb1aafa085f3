// SPDX-License-Identifier: BSD-3-Clause
// Dijkstra's open set over dense vertex numbers, shared by the graph's searches.
#pragma once

#include <cstddef>
#include <vector>

namespace gvdtg::topology::internal {

// A binary min-heap of dense vertex numbers ordered by (dist, number), with decrease-key (pos[v] =
// v's place, -1 when absent). Popping the least (distance, number) among the open vertices is what
// a heap of (distance, number) entries with stale entries skipped does, so the settling order, and
// with it every tie, is the same.
class OpenSet {
 public:
  OpenSet(std::vector<int>& heap, std::vector<int>& pos, const double* dist) : heap_(heap), pos_(pos), dist_(dist) {}
  bool empty() const { return heap_.empty(); }
  void pushOrDecrease(int v) {
    std::size_t i;
    if (pos_[static_cast<std::size_t>(v)] < 0) {
      i = heap_.size();
      heap_.push_back(v);
    } else {
      i = static_cast<std::size_t>(pos_[static_cast<std::size_t>(v)]);
    }
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!less(v, heap_[p])) break;
      place(heap_[p], i);
      i = p;
    }
    place(v, i);
  }
  int pop() {
    const int top = heap_.front();
    pos_[static_cast<std::size_t>(top)] = -1;
    const int last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n > 0) {
      std::size_t i = 0;
      while (true) {
        std::size_t c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && less(heap_[c + 1], heap_[c])) ++c;
        if (!less(heap_[c], last)) break;
        place(heap_[c], i);
        i = c;
      }
      place(last, i);
    }
    return top;
  }
  /// Empties the set (pos of what is left back to -1).
  void clear() {
    for (const int v : heap_) pos_[static_cast<std::size_t>(v)] = -1;
    heap_.clear();
  }

 private:
  bool less(int a, int b) const {
    const double da = dist_[a], db = dist_[b];
    return da < db || (da == db && a < b);
  }
  void place(int v, std::size_t i) {
    heap_[i] = v;
    pos_[static_cast<std::size_t>(v)] = static_cast<int>(i);
  }
  std::vector<int>& heap_;
  std::vector<int>& pos_;
  const double* dist_;
};

}  // namespace gvdtg::topology::internal
