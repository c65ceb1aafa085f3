// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/free_space_probe.hpp"

#include <limits>

namespace gvdtg::topology {

FreeSpaceProbe::FreeSpaceProbe(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked, Marks& marks)
    : g_(grid), blocked_(blocked), marks_(marks) {
  // Ids run out after 2^32 searches: start over with cleared marks long before.
  if (marks_.next > std::numeric_limits<std::uint32_t>::max() / 2) {
    std::fill(marks_.mark.begin(), marks_.mark.end(), 0);
    marks_.next = 0;
  }
  first_ = marks_.next + 1;
  complete_.assign(1, 0);
}

bool FreeSpaceProbe::sameComponent(CellIndex a, CellIndex b) {
  if (!free(a.x, a.y) || !free(b.x, b.y)) return false;
  const std::size_t ia = g_.index(a), ib = g_.index(b);
  if (ia == ib) return true;
  std::vector<std::uint32_t>& mark = marks_.mark;
  if (mark.size() < g_.size()) mark.resize(g_.size(), 0);  // a larger grid; a smaller one uses a prefix
  const std::uint32_t ma = local(mark[ia]), mb = local(mark[ib]);
  if (ma != 0 && complete_[ma] != 0) return ma == mb;
  if (mb != 0 && complete_[mb] != 0) return false;  // b's component is labelled whole, a is not in it
  const std::uint32_t sa = ++marks_.next, sb = ++marks_.next;
  complete_.resize(local(marks_.next) + 1, 0);
  mark[ia] = sa;
  mark[ib] = sb;
  qa_.assign(1, static_cast<std::uint32_t>(ia));
  qb_.assign(1, static_cast<std::uint32_t>(ib));
  std::size_t ha = 0, hb = 0;
  while (true) {
    if (ha == qa_.size()) {
      complete_[local(sa)] = 1;
      return false;
    }
    if (expand(qa_[ha++], sa, sb, qa_)) return true;
    if (hb == qb_.size()) {
      complete_[local(sb)] = 1;
      return false;
    }
    if (expand(qb_[hb++], sb, sa, qb_)) return true;
  }
}

bool FreeSpaceProbe::expand(std::uint32_t i, std::uint32_t own, std::uint32_t other,
                            std::vector<std::uint32_t>& queue) {
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  ++visited_;
  const auto w = static_cast<std::size_t>(g_.width());
  const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (!free(nx, ny) || (k >= 4 && !(free(nx, y) && free(x, ny)))) continue;
    const std::size_t ni = g_.index(nx, ny);
    const std::uint32_t m = marks_.mark[ni];
    if (m == other) return true;
    if (m == own) continue;
    marks_.mark[ni] = own;  // unvisited, or left by an earlier search (of this probe or another)
    queue.push_back(static_cast<std::uint32_t>(ni));
  }
  return false;
}

}  // namespace gvdtg::topology
