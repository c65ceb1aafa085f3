// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/point_index.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // inside nanoflann 1.4 headers
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

#include "gvdtg/common/error.hpp"

namespace gvdtg::topology {
namespace {

// Dataset adaptor over the slot array (removed slots stay in place; the index skips them).
struct SlotCloud {
  std::vector<Point2> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return dim == 0 ? pts[i].x : pts[i].y; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, SlotCloud, double, std::size_t>,
                                               SlotCloud, 2, std::size_t>;

// Radius result set writing straight into Neighbour, the slot translated to its id on the way
// (the order of the results is nanoflann's visiting order).
struct CollectRadius {
  using DistanceType = double;
  using IndexType = std::size_t;
  double radius_sq;
  const int* slot_id;
  std::vector<Neighbour>* out;
  void init() {}
  std::size_t size() const { return out->size(); }
  bool full() const { return true; }
  bool addPoint(double d, std::size_t i) {
    if (d <= radius_sq) out->push_back({slot_id[i], d});
    return true;
  }
  // nanoflann keeps a leaf point only when its distance is < worstDist(); widen it a hair so that
  // points exactly at the radius are offered too, and filter with <= above.
  double worstDist() const { return radius_sq * (1.0 + 1e-12) + 1e-300; }
};

constexpr std::size_t kLeafSize = 10;

}  // namespace

struct PointIndex::Impl {
  virtual ~Impl() = default;
  std::unordered_map<int, std::size_t> slot_of;
  virtual void insert(int id, Point2 p) = 0;
  virtual void erase(int id) = 0;
  virtual void clear() = 0;
  virtual void radius(Point2 q, double r, std::vector<Neighbour>& out) const = 0;
  virtual void knn(Point2 q, std::size_t k, std::vector<Neighbour>& out) const = 0;
};

namespace {

struct LinearImpl final : PointIndex::Impl {
  std::vector<int> ids;
  std::vector<Point2> pts;
  void insert(int id, Point2 p) override {
    slot_of.emplace(id, ids.size());
    ids.push_back(id);
    pts.push_back(p);
  }
  void erase(int id) override {
    const std::size_t s = slot_of.at(id);
    const std::size_t last = ids.size() - 1;
    if (s != last) {
      ids[s] = ids[last];
      pts[s] = pts[last];
      slot_of[ids[s]] = s;
    }
    ids.pop_back();
    pts.pop_back();
    slot_of.erase(id);
  }
  void clear() override {
    ids.clear();
    pts.clear();
    slot_of.clear();
  }
  void radius(Point2 q, double r, std::vector<Neighbour>& out) const override {
    out.clear();
    const double r2 = r * r;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double dx = pts[i].x - q.x;
      const double dy = pts[i].y - q.y;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r2) out.push_back({ids[i], d2});
    }
  }
  void knn(Point2 q, std::size_t k, std::vector<Neighbour>& out) const override {
    out.clear();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double dx = pts[i].x - q.x;
      const double dy = pts[i].y - q.y;
      out.push_back({ids[i], dx * dx + dy * dy});
    }
    auto less = [](const Neighbour& a, const Neighbour& b) {
      return a.distance_sq < b.distance_sq || (a.distance_sq == b.distance_sq && a.id < b.id);
    };
    const std::size_t n = std::min(k, out.size());
    std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), out.end(), less);
    out.resize(n);
  }
};

struct KdImpl final : PointIndex::Impl {
  SlotCloud cloud;
  std::vector<int> slot_id;  // -1 = removed
  std::size_t dead = 0;
  std::unique_ptr<KdTree> tree;
  KdImpl() { rebuild(); }
  void rebuild() {
    // Compact live slots and build a fresh index (also used when too many slots are dead).
    SlotCloud live;
    std::vector<int> ids;
    for (std::size_t s = 0; s < slot_id.size(); ++s) {
      if (slot_id[s] < 0) continue;
      live.pts.push_back(cloud.pts[s]);
      ids.push_back(slot_id[s]);
    }
    tree.reset();
    cloud = std::move(live);
    slot_id = std::move(ids);
    dead = 0;
    slot_of.clear();
    for (std::size_t s = 0; s < slot_id.size(); ++s) slot_of.emplace(slot_id[s], s);
    // The constructor indexes every point already in the cloud.
    tree = std::make_unique<KdTree>(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  }
  void insert(int id, Point2 p) override {
    const std::size_t s = cloud.pts.size();
    cloud.pts.push_back(p);
    slot_id.push_back(id);
    slot_of.emplace(id, s);
    tree->addPoints(s, s);
  }
  void erase(int id) override {
    const std::size_t s = slot_of.at(id);
    tree->removePoint(s);
    slot_id[s] = -1;
    slot_of.erase(id);
    ++dead;
    if (dead > 1024 && dead > slot_of.size()) rebuild();
  }
  void clear() override {
    cloud.pts.clear();
    slot_id.clear();
    rebuild();
  }
  void radius(Point2 q, double r, std::vector<Neighbour>& out) const override {
    out.clear();
    CollectRadius rs{r * r, slot_id.data(), &out};
    const double query[2] = {q.x, q.y};
    tree->findNeighbors(rs, query, nanoflann::SearchParams(32, 0.0f, false));
  }
  void knn(Point2 q, std::size_t k, std::vector<Neighbour>& out) const override {
    out.clear();
    const std::size_t n = std::min(k, slot_of.size());
    if (n == 0) return;
    std::vector<std::size_t> idx(n);
    std::vector<double> d2(n);
    nanoflann::KNNResultSet<double, std::size_t> rs(n);
    rs.init(idx.data(), d2.data());
    const double query[2] = {q.x, q.y};
    tree->findNeighbors(rs, query, nanoflann::SearchParams());
    for (std::size_t i = 0; i < rs.size(); ++i) out.push_back({slot_id[idx[i]], d2[i]});
    std::stable_sort(out.begin(), out.end(), [](const Neighbour& a, const Neighbour& b) {
      return a.distance_sq < b.distance_sq || (a.distance_sq == b.distance_sq && a.id < b.id);
    });
  }
};

}  // namespace

PointIndex::PointIndex(Kind kind) : kind_(kind) {
  if (kind == Kind::KdTree) {
    impl_ = std::make_unique<KdImpl>();
  } else {
    impl_ = std::make_unique<LinearImpl>();
  }
}
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

void PointIndex::insert(int id, Point2 p) {
  if (impl_->slot_of.count(id)) {
    throw InvalidParamsError("PointIndex::insert(): id " + std::to_string(id) + " is already present");
  }
  impl_->insert(id, p);
}
bool PointIndex::erase(int id) {
  if (!impl_->slot_of.count(id)) return false;
  impl_->erase(id);
  return true;
}
bool PointIndex::contains(int id) const {
  return impl_->slot_of.count(id) > 0;
}
std::size_t PointIndex::size() const {
  return impl_->slot_of.size();
}
void PointIndex::clear() {
  impl_->clear();
}
void PointIndex::radiusSearch(Point2 q, double radius_m, std::vector<Neighbour>& out) const {
  impl_->radius(q, radius_m, out);
}
void PointIndex::kNearest(Point2 q, std::size_t k, std::vector<Neighbour>& out) const {
  impl_->knn(q, k, out);
}

}  // namespace gvdtg::topology
