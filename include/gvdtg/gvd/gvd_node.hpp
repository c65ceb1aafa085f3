// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "gvdtg/common/types.hpp"

namespace gvdtg {

/// A GVD cell: a disk on the medial axis of the free space (paper eq. GVD_r).
struct GvdNode {
  int id = -1;            ///< stable for the node's lifetime, never reused
  Point2 position;        ///< centre [m]
  CellIndex cell;         ///< grid cell of the centre
  double radius_m = 0.0;  ///< clearance r_g: distance to the nearest occupied cell [m]
  int born_cycle = 0;     ///< planning cycle in which the node was created
};

}  // namespace gvdtg
