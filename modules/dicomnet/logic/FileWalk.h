#pragma once
/// \file FileWalk.h
/// Private to viren_dicomnet_logic: the one folder walk of the database import (StudyDbImport.cpp)
/// and of C-STORE's file collection (DimseCommon.cpp).

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace viren::dicomnet {

/// The regular files under `dir`, recursively, in the order listed (folders that cannot be read
/// are skipped). Symbolic links are taken when they lead to a file and `followLinks`, else left
/// out. `ec` is set when the walk stopped early; the files found until then are returned.
inline std::vector<std::string> regularFilesUnder(const std::string& dir, bool followLinks,
                                                  std::error_code& ec) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code entry;
    if (!followLinks && it->is_symlink(entry)) continue;
    if (it->is_regular_file(entry)) files.push_back(it->path().string());
  }
  return files;
}

}  // namespace viren::dicomnet
