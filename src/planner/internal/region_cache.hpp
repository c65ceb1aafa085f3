// SPDX-License-Identifier: BSD-3-Clause
// Answers kept between planning cycles, each valid while the map inside its box stays the same.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <unordered_map>
#include <utility>

#include "gvdtg/common/types.hpp"

namespace gvdtg::planner::internal {

/// A map from Key (a cell index, a node id, a group stamp) to a kept Value, each entry with the
/// box of map cells its answer read and the last "cycle" (any counter the owner advances) that
/// used it. Entries leave only by the owner's calls:
///  - dropReaching(): a map change whose bounding box meets an entry's box drops it (a full
///    reset, or more than `capacity` entries, drops all: the memory stays bounded);
///  - evictUnusedBefore(c): entries last used before cycle c are dropped (their question is no
///    longer asked, e.g. the frontier left);
///  - dropIf(): any other invalidation the owner knows of (e.g. GVD nodes that came or went).
/// A dropped entry is recomputed the next time it is asked for, so the answers are those of
/// computing every time as long as the boxes hold every cell an answer reads.
template <typename Key, typename Value>
class RegionCache {
 public:
  struct Entry {
    Value value{};
    CellRect box;
    int used = 0;
  };

  explicit RegionCache(std::size_t capacity) : capacity_(capacity) {}

  /// The entry of `key`, marked used in `cycle`; nullptr when none is kept.
  Entry* find(const Key& key, int cycle) {
    const auto it = entries_.find(key);
    if (it == entries_.end()) return nullptr;
    it->second.used = cycle;
    return &it->second;
  }
  /// The entry of `key`, made (value-initialised, box empty) when none is kept, and whether it
  /// was made; marked used in `cycle`.
  std::pair<Entry*, bool> findOrAdd(const Key& key, int cycle) {
    const auto [it, fresh] = entries_.try_emplace(key);
    it->second.used = cycle;
    return {&it->second, fresh};
  }
  void erase(const Key& key) { entries_.erase(key); }

  /// A map change bounded by `boxes` (or a full reset): drops the entries whose box meets one.
  void dropReaching(bool full_reset, std::initializer_list<CellRect> boxes) {
    if (full_reset || entries_.size() > capacity_) {
      entries_.clear();
      return;
    }
    bool any = false;
    for (const CellRect& b : boxes) any = any || !b.empty();
    if (!any) return;
    std::erase_if(entries_, [&](const auto& kv) {
      for (const CellRect& b : boxes) {
        if (!kv.second.box.intersected(b).empty()) return true;
      }
      return false;
    });
  }
  /// Drops the entries last used before `cycle`.
  void evictUnusedBefore(int cycle) {
    std::erase_if(entries_, [&](const auto& kv) { return kv.second.used < cycle; });
  }
  /// Drops the entries for which pred(key, entry) holds.
  template <typename Pred>
  void dropIf(Pred pred) {
    std::erase_if(entries_, [&](const auto& kv) { return pred(kv.first, kv.second); });
  }
  void clear() { entries_.clear(); }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::unordered_map<Key, Entry> entries_;
};

}  // namespace gvdtg::planner::internal
