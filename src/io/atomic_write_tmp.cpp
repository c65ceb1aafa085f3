// SPDX-License-Identifier: BSD-3-Clause
// TEMPORARY stand-in for io::writeFileAtomic until the lead's src/io/map_io.cpp lands on main;
// delete this file when merging map_io.cpp.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"

namespace gvdtg::io {

void writeFileAtomic(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw IoError("writeFileAtomic(): cannot create folder of '" + path + "': " + ec.message());
  const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("writeFileAtomic(): cannot open '" + tmp.string() + "' for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw IoError("writeFileAtomic(): write to '" + tmp.string() + "' failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw IoError("writeFileAtomic(): cannot rename to '" + path + "': " + ec.message());
  }
}

}  // namespace gvdtg::io
