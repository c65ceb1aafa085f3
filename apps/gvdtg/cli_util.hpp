// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the sub-commands: parsing of coordinate options and the output folder check.
#pragma once

#include <string>
#include <vector>

namespace gvdtg::cli {

/// Parses `text` as exactly `count` comma-separated finite numbers.
/// @throw InvalidParamsError naming `option` and the offending part; `what` describes the values.
std::vector<double> parseNumbers(const std::string& option, const std::string& text, int count, const char* what);

/// Makes sure `dir` exists (created if missing) and a file can be written into it; called after
/// every input is validated and before any work, so a bad --out fails early and writes nothing.
/// @throw IoError naming the folder.
void prepareOutDir(const std::string& dir);

}  // namespace gvdtg::cli
