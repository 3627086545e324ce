#pragma once
// Contact types between two cubes (docs/physics.md §6): face-face, edge-face, vertex-face, edge-edge, classified from
// the set of active element contacts between the pair and the contact normal in both body frames.
#include <array>
#include <vector>

#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

enum class ContactType { FaceFace, EdgeFace, VertexFace, EdgeEdge, Other };
inline constexpr int kContactTypeCount = 5;
[[nodiscard]] const char* contactTypeName(ContactType type);

/// The part of a cube's surface a contact normal (in the cube's frame, pointing out of it) lies on.
enum class CubeFeature { Face, Edge, Vertex };

struct ContactTypeSettings {
  double face_angle = 15;      ///< largest angle between the normal and a face normal for a face (deg)
  double edge_angle = 15;      ///< largest angle between the normal and the plane normal to an edge for an edge (deg)
  double patch_fraction = 0.5; ///< extent of the contact points, as a fraction of the element spacing, above which
                               ///< a face-face contact patch counts as spread along a direction (-)
};

struct PairContact {
  int body_a = 0;               ///< smaller body index
  int body_b = 0;               ///< larger body index
  ContactType type = ContactType::Other;
  CubeFeature feature_a = CubeFeature::Face;
  CubeFeature feature_b = CubeFeature::Face;
  int element_contacts = 0;     ///< element contacts between the two (-)
  int patch_dimension = 0;      ///< 0 point, 1 line, 2 area: spread of the contact points (-)
  Vec3 normal = Vec3::UnitZ();  ///< mean contact normal from a to b, world (-)
};

struct ContactTypes {
  std::vector<PairContact> pairs;                 ///< every touching pair of cubes (or cuboids), by (a, b)
  std::array<long, kContactTypeCount> counts{};   ///< pairs of each type, indexed by ContactType (-)
  long count(ContactType type) const { return counts[static_cast<int>(type)]; }
};

/// Feature of the cube surface the unit normal `normal` (cube frame) points out of.
[[nodiscard]] CubeFeature cubeFeature(const Vec3& normal, const ContactTypeSettings& settings = {});

[[nodiscard]] ContactTypes contactTypes(const Snapshot& snapshot, const ContactTypeSettings& settings = {});

}  // namespace cubepack::analysis
