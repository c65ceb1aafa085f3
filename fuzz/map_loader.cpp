// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: YAML text + image bytes → io::loadMap (see fuzz_entries.hpp).
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gvdtg::fuzz::fuzzMapLoader(data, size);
  return 0;
}
