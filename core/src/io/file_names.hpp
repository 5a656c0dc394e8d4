#pragma once
// File name helpers shared by format detection and write_mesh.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace convect::core::io {

/// The extension of `path` with its dot, in lower case (".ply"); empty when there is none.
inline std::string lowercase_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace convect::core::io
