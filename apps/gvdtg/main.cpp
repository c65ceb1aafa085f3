// SPDX-License-Identifier: BSD-3-Clause
// The gvdtg command-line tool. Exit codes: 0 done, 2 bad input (usage, files, parameters).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "gvdtg/common/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gvdtg: autonomous exploration with the GVD-TG method (2D simulator and tools)"};
  app.require_subcommand(1);
  gvdtg::cli::Command selected;
  gvdtg::cli::addExploreCommand(app, selected);
  gvdtg::cli::addBenchCommand(app, selected);
  gvdtg::cli::addTopoCommand(app, selected);
  gvdtg::cli::addReferenceCommand(app, selected);
  gvdtg::cli::addPrintParamsCommand(app, selected);
  gvdtg::cli::addViewCommand(app, selected);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the parse error
    return code == 0 ? 0 : 2;
  }
  try {
    return selected ? selected() : 2;
  } catch (const gvdtg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 1;
  }
}
