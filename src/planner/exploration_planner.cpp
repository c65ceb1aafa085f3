// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Goal:
      return "goal";
    case PlanStatus::Done:
      return "done";
    case PlanStatus::Stuck:
      return "stuck";
  }
  return "?";
}

}  // namespace gvdtg
