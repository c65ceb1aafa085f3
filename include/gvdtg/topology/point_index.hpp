// SPDX-License-Identifier: BSD-3-Clause
// A 2D point set keyed by integer id with radius and k-nearest queries: a KD-tree (nanoflann,
// dynamic, so inserts/erases cost O(log N) amortised) or a linear scan (reference / benchmark).
#pragma once

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "gvdtg/common/types.hpp"

namespace gvdtg::topology {

/// A neighbour found by a query: the point's id and its squared distance to the query [m²].
struct Neighbour {
  int id = -1;
  double distance_sq = 0.0;
};

class PointIndex {
 public:
  enum class Kind { KdTree, Linear };
  explicit PointIndex(Kind kind = Kind::KdTree);
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  PointIndex& operator=(PointIndex&&) noexcept;
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  Kind kind() const { return kind_; }
  /// Adds a point. @throw InvalidParamsError if `id` is already present.
  void insert(int id, Point2 p);
  /// Removes a point; returns false when `id` is absent.
  bool erase(int id);
  bool contains(int id) const;
  std::size_t size() const;
  void clear();

  /// Every point with distance <= radius_m (order unspecified). `out` is cleared first.
  void radiusSearch(Point2 q, double radius_m, std::vector<Neighbour>& out) const;
  /// The k nearest points, ascending distance (fewer when the set is smaller).
  void kNearest(Point2 q, std::size_t k, std::vector<Neighbour>& out) const;

  struct Impl;  ///< implementation detail (src/topology/point_index.cpp)

 private:
  Kind kind_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gvdtg::topology
