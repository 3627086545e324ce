#pragma once
// Random non-overlapping insertion of bodies: uniform positions in a region and uniform orientations on SO(3).
#include <random>
#include <vector>

#include "cubepack/shape.hpp"
#include "cubepack/simulation.hpp"

namespace cubepack {

/// Where and how densely bodies are inserted.
struct InsertionRegion {
  Vec3 lo = Vec3::Zero();        ///< lower corner (m); bodies lie wholly inside
  Vec3 hi = Vec3::Zero();        ///< upper corner in x and y (m); z grows as needed
  double fill_fraction = 0.25;   ///< solid fraction aimed at in the region (-)
  double cylinder_radius = 0;    ///< > 0: only the cylinder of this radius about the z axis through the
                                 ///< centre of lo..hi (m)
  double slab_height = 0;        ///< > 0: the height of each slab the region is filled by (m); 0: the
                                 ///< body's bounding diameter
};

/// How many bodies of `shape` fill one slab of `region` to its fill fraction (at least one).
[[nodiscard]] int slabCapacity(const ShapeTemplate& shape, const InsertionRegion& region);

/// The lowest and highest z of a body as the insertion tests it: its box (cube, cuboid) or bounding sphere.
struct VerticalExtent {
  double low = 0, high = 0;  ///< (m)
};
[[nodiscard]] VerticalExtent verticalExtent(const ShapeTemplate& shape, const Vec3& position, const Quat& orientation);

/// A uniformly random rotation (Shoemake's method).
[[nodiscard]] Quat uniformRandomRotation(std::mt19937_64& rng);

/// `count` poses of template `shape` (id `shape_id`) that do not overlap each other, with uniformly random
/// orientations. The region is filled slab by slab from lo.z upwards, each slab to `fill_fraction`, so the
/// cost is linear in `count`; bodies are tested as their bounding boxes (cube, cuboid) or spheres (others).
/// The bodies of the first slab have their lowest points between lo.z and lo.z + the slab height.
[[nodiscard]] std::vector<BodyInit> randomInsertion(const ShapeTemplate& shape, int shape_id, int count,
                                                    const InsertionRegion& region, std::mt19937_64& rng);

}  // namespace cubepack
