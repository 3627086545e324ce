#pragma once
// A packing as a VTK unstructured grid: the one data set the VTU files and the images are made from.
//
// A cube or cuboid is one VTK_HEXAHEDRON with its true corners (from position and orientation). Any other shape
// is one VTK_POLY_VERTEX cell whose points are its element-sphere centres, with their radii in the point array
// "radius" (0 at hexahedron corners), so ParaView can draw them as spheres with the Point Gaussian
// representation. Cell data per body, field data per instant: see the array names below.
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <vector>

#include "cubepack/render/packing_frame.hpp"
#include "cubepack/snapshot.hpp"

namespace cubepack::render {

namespace arrays {
constexpr const char* kBodyId = "body_id";                   ///< index of the body (-)
constexpr const char* kCoordination = "coordination_number"; ///< distinct bodies touched (-)
constexpr const char* kOrientationColor = "orientation_color"; ///< IPF-Z colour, RGB 0..255
constexpr const char* kAxisAngle = "axis_angle_to_z";        ///< angle of the body axis nearest world z (degrees)
constexpr const char* kSpeed = "speed";                      ///< |v| (m/s)
constexpr const char* kInRegion = "in_sampling_region";      ///< 1 when the centre lies in the sampling region
constexpr const char* kRadius = "radius";                    ///< element sphere radius (m), points
constexpr const char* kTime = "time";                        ///< field data (s)
constexpr const char* kPhase = "phase";                      ///< field data, text
constexpr const char* kDensity = "density";                  ///< field data (-); NaN when unknown
constexpr const char* kName = "name";                        ///< field data, the job's name
}  // namespace arrays

/// True when the template is drawn as a hexahedron (cube or cuboid).
[[nodiscard]] bool isBox(const ShapeTemplate& shape);

/// Where body b is drawn: its centre, wrapped into the cell [-w/2, w/2) x [-d/2, d/2) of a periodic container.
[[nodiscard]] Vec3 drawnCentre(const Snapshot& snapshot, int b);

/// The grid of the snapshot's bodies with all cell and field arrays; the body's centre is wrapped into a
/// periodic cell first, so a periodic packing is drawn inside its cell. With `keep`, only the bodies b with
/// keep[b] true get a cell (their measures, such as CN, still count every body).
[[nodiscard]] vtkSmartPointer<vtkUnstructuredGrid> packingGrid(const Snapshot& snapshot, const PackingFrame& frame,
                                                               const std::vector<bool>* keep = nullptr);

}  // namespace cubepack::render
