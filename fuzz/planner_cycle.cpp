// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: bytes → small grid, pose, params → GvdtgPlanner::plan() cycles with
// invariant checks (see fuzz_entries.hpp).
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gvdtg::fuzz::fuzzPlannerCycle(data, size);
  return 0;
}
