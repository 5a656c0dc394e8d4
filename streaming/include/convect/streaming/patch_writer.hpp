#pragma once
// Patches into a mesh file as they arrive (paper 001 section 3.2): vertices are numbered in
// announcement order and forgotten when retired, so the writer holds only the open vertices.
#include <cstdint>
#include <string>
#include <unordered_map>

#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_stream_writer.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class PatchWriter {
 public:
  /// Throws core::OutputError when the temporary files beside `path` cannot be created.
  PatchWriter(const std::string& path, core::MeshFormat format) : writer_(path, format) {}

  /// Throws core::InvalidInput for a triangle on a vertex never announced or already retired, or
  /// a vertex announced twice (a patch stream that breaks its own rules, e.g. from a peer).
  void take(const Patch& p);
  /// Writes the final file.
  void finish() { writer_.finish(); }

  std::uint64_t patches() const { return patches_; }
  /// The most vertices announced and not yet retired at once.
  std::uint64_t max_open_vertices() const { return max_open_; }
  std::uint64_t triangles() const { return writer_.triangles(); }

 private:
  core::MeshStreamWriter writer_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::uint64_t patches_ = 0, max_open_ = 0;
};

}  // namespace convect::streaming
