#pragma once
// A packing as a VTK XML unstructured-grid file (.vtu) for ParaView: one hexahedron per cube with its true
// corners; cell data body_id, coordination_number, orientation_color (IPF-Z, RGB 0..255), axis_angle_to_z
// (degrees), speed (m/s), in_sampling_region (0/1); field data time (s), phase, density (-), name. Bodies of
// other shapes are a poly-vertex cell of their element-sphere centres with point data "radius" (m).
#include <filesystem>

#include "cubepack/render/packing_frame.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::render {

/// Write (or overwrite) the file, binary appended and zlib-compressed; written aside and renamed, so a
/// reader never sees half a file. Throws std::runtime_error naming the path.
void writePackingVtu(const std::filesystem::path& path, const Snapshot& snapshot, const PackingFrame& frame);

}  // namespace cubepack::render
