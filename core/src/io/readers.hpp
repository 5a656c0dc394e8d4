#pragma once
// The per-format readers behind open_point_reader() and read_mesh().
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "convect/core/geometry_types.hpp"
#include "convect/core/point_reader.hpp"
#include "io/input_file.hpp"

namespace convect::core::io {

std::unique_ptr<PointReader> open_ply_points(InputFile file);
std::unique_ptr<PointReader> open_xyz_points(InputFile file);
std::unique_ptr<PointReader> open_off_points(InputFile file);
std::unique_ptr<PointReader> open_obj_points(InputFile file);

Mesh read_ply_mesh(InputFile file);
Mesh read_off_mesh(InputFile file);
Mesh read_obj_mesh(InputFile file);

/// Empties `batch` for PointReader::read(); throws std::invalid_argument when max_points is 0.
void start_batch(PointBatch& batch, std::size_t max_points);

/// Appends the fan (p0, pi, pi+1) of the polygon `corners` (at least three vertex indices).
void append_fan(const std::vector<std::uint32_t>& corners, std::vector<Triangle>& triangles);

}  // namespace convect::core::io
