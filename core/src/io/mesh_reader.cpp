// read_mesh: the format from the path, then the format's mesh reader.
#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/point_reader.hpp"
#include "io/readers.hpp"

namespace convect::core {

namespace io {

void append_fan(const std::vector<std::uint32_t>& corners, std::vector<Triangle>& triangles) {
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) triangles.push_back({corners[0], corners[i], corners[i + 1]});
}

}  // namespace io

Mesh read_mesh(const std::string& path) {
  switch (detect_point_format(path)) {
    case PointFormat::ply:
      return io::read_ply_mesh(io::InputFile(path));
    case PointFormat::off:
      return io::read_off_mesh(io::InputFile(path));
    case PointFormat::obj:
      return io::read_obj_mesh(io::InputFile(path));
    case PointFormat::xyz:
      break;
  }
  throw InputError(path, "", "not a mesh file (expected PLY, OFF or OBJ)");
}

}  // namespace convect::core
