// SPDX-License-Identifier: BSD-3-Clause
// The gvdtg sub-commands. Each adds itself to the CLI11 app and, when selected on the command
// line, stores the function main() runs after parsing (inside its gvdtg::Error handler).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace gvdtg::cli {

/// Runs a selected command; returns the process exit code.
using Command = std::function<int()>;

/// `gvdtg explore`: one simulated exploration episode, outputs written into --out.
void addExploreCommand(CLI::App& app, Command& selected);

/// `gvdtg bench`: maps × planners × seeds into --out, then the reports; or --merge folders.
void addBenchCommand(CLI::App& app, Command& selected);

/// `gvdtg topo`: the GVD-TG stages on a static map, graph.json and topology.png written into --out.
void addTopoCommand(CLI::App& app, Command& selected);

/// `gvdtg oracle`: the known-map reference tour of one map, reference.json written into --out.
void addReferenceCommand(CLI::App& app, Command& selected);

/// `gvdtg print-params`: the params file with every default, on stdout.
void addPrintParamsCommand(CLI::App& app, Command& selected);

/// `gvdtg view`: serves a replay folder and the replay viewer on 127.0.0.1, prints the URL.
void addViewCommand(CLI::App& app, Command& selected);

}  // namespace gvdtg::cli
