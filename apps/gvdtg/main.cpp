// SPDX-License-Identifier: BSD-3-Clause
// Bootstrap entry point; replaced by the full CLI.
#include <cstdio>
int main() { std::puts("gvdtg: CLI under construction"); return 0; }
