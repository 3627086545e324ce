#include "cubepack/io/result_file.hpp"

#include <stdexcept>

#include "h5_io.hpp"

namespace cubepack {

namespace {

using namespace h5;

constexpr const char* kResultFormat = "cubepack-result-1";

const char* containerTypeName(ContainerSpec::Type type) {
  switch (type) {
    case ContainerSpec::Type::Box: return "box";
    case ContainerSpec::Type::Cylinder: return "cylinder";
    case ContainerSpec::Type::Periodic: return "periodic";
  }
  return "?";
}

ContainerSpec::Type containerType(const std::string& name) {
  if (name == "box") return ContainerSpec::Type::Box;
  if (name == "cylinder") return ContainerSpec::Type::Cylinder;
  if (name == "periodic") return ContainerSpec::Type::Periodic;
  throw std::runtime_error("unknown container type \"" + name + "\" in /container");
}

const char* shapeTypeName(ShapeSpec::Type type) {
  switch (type) {
    case ShapeSpec::Type::Sphere: return "sphere";
    case ShapeSpec::Type::Cube: return "cube";
    case ShapeSpec::Type::Cuboid: return "cuboid";
    case ShapeSpec::Type::Spheres: return "spheres";
  }
  return "?";
}

ShapeSpec::Type shapeType(const std::string& name) {
  if (name == "sphere") return ShapeSpec::Type::Sphere;
  if (name == "cube") return ShapeSpec::Type::Cube;
  if (name == "cuboid") return ShapeSpec::Type::Cuboid;
  if (name == "spheres") return ShapeSpec::Type::Spheres;
  throw std::runtime_error("unknown shape type \"" + name + "\"");
}

std::vector<double> components(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
std::vector<double> components(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Vec3 vec3(const std::vector<double>& c) { return {c[0], c[1], c[2]}; }

std::string shapeGroupName(std::size_t index) { return index == 0 ? "shape" : "shape_" + std::to_string(index); }

// --- the shape template ---

void writeShape(const H5::Group& g, const ShapeTemplate& t) {
  writeVectors(g, "centres", t.centres, "m");
  writeArray(g, "radii", t.radii, "m");
  writeArray(g, "surface", t.surface, "-");
  writeAttribute(g, "type", std::string(shapeTypeName(t.spec.type)));
  writeAttribute(g, "sides", components(t.spec.sides), "m");
  writeAttribute(g, "mass", t.mass, "kg");
  writeAttribute(g, "inertia", components(t.inertia), "kg m^2");
  writeAttribute(g, "shape_to_principal", components(t.shape_to_principal), "-");
  writeAttribute(g, "shape_centre", components(t.shape_centre), "m");
  writeAttribute(g, "volume", t.mass_properties.volume, "m^3");
  writeAttribute(g, "volume_error", t.mass_properties.volume_error, "m^3");
  writeAttribute(g, "bounding_radius", t.bounding_radius, "m");
  writeAttribute(g, "min_radius", t.min_radius, "m");
  // The rest of the spec and of the mass properties, so that the template is rebuilt as it was.
  writeAttribute(g, "radius", t.spec.radius, "m");
  writeAttribute(g, "spheres_per_edge", t.spec.spheres_per_edge);
  writeAttribute(g, "sphere_radius", t.spec.sphere_radius, "m");
  writeVectors(g, "spec_centres", t.spec.centres, "m");
  writeArray(g, "spec_radii", t.spec.radii, "m");
  writeAttribute(g, "volume_centre", components(t.mass_properties.centre), "m");
  const Mat3& I = t.mass_properties.inertia_per_density;
  writeAttribute(g, "inertia_per_density",
                 {I(0, 0), I(0, 1), I(0, 2), I(1, 0), I(1, 1), I(1, 2), I(2, 0), I(2, 1), I(2, 2)}, "m^5");
  writeAttribute(g, "inertia_error", t.mass_properties.inertia_error, "m^5");
}

ShapeTemplate readShape(const H5::Group& g) {
  ShapeTemplate t;
  t.centres = readVectors(g, "centres");
  t.radii = readArray<double>(g, "radii");
  t.surface = readBools(g, "surface");
  if (t.radii.size() != t.centres.size() || t.surface.size() != t.centres.size())
    throw std::runtime_error("centres, radii and surface of " + g.getObjName() + " differ in length");
  t.spec.type = shapeType(readStringAttribute(g, "type"));
  t.spec.sides = vec3(readDoublesAttribute(g, "sides", 3));
  t.mass = readDoubleAttribute(g, "mass");
  t.inertia = vec3(readDoublesAttribute(g, "inertia", 3));
  const std::vector<double> q = readDoublesAttribute(g, "shape_to_principal", 4);
  t.shape_to_principal = Quat(q[0], q[1], q[2], q[3]);
  t.shape_centre = vec3(readDoublesAttribute(g, "shape_centre", 3));
  t.mass_properties.volume = readDoubleAttribute(g, "volume");
  t.mass_properties.volume_error = readDoubleAttribute(g, "volume_error");
  t.bounding_radius = readDoubleAttribute(g, "bounding_radius");
  t.min_radius = readDoubleAttribute(g, "min_radius");
  t.spec.radius = readDoubleAttribute(g, "radius");
  t.spec.spheres_per_edge = static_cast<int>(readLongAttribute(g, "spheres_per_edge"));
  t.spec.sphere_radius = readDoubleAttribute(g, "sphere_radius");
  t.spec.centres = readVectors(g, "spec_centres");
  t.spec.radii = readArray<double>(g, "spec_radii");
  t.mass_properties.centre = vec3(readDoublesAttribute(g, "volume_centre", 3));
  const std::vector<double> I = readDoublesAttribute(g, "inertia_per_density", 9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.mass_properties.inertia_per_density(r, c) = I[3 * r + c];
  t.mass_properties.inertia_error = readDoubleAttribute(g, "inertia_error");
  return t;
}

// --- the state and its contacts ---

void writeState(const H5::Group& g, const Snapshot& s) {
  writeAttribute(g, "time", s.time, "s");
  writeVectors(g, "position", s.position, "m");
  writeQuats(g, "orientation", s.orientation);
  writeVectors(g, "velocity", s.velocity, "m/s");
  writeVectors(g, "angular_velocity", s.angular_velocity, "rad/s");
  writeArray(g, "shape", s.shape, "-");

  const H5::Group c = g.createGroup("contacts");
  const std::size_t n = s.contacts.size();
  std::vector<int> body_i(n), body_j(n), sphere_i(n), sphere_j(n);
  std::vector<Vec3> point(n), normal(n), force(n);
  std::vector<double> overlap(n);
  for (std::size_t k = 0; k < n; ++k) {
    const ContactRecord& r = s.contacts[k];
    body_i[k] = r.body_i;
    body_j[k] = r.body_j;
    sphere_i[k] = r.sphere_i;
    sphere_j[k] = r.sphere_j;
    point[k] = r.point;
    normal[k] = r.normal;
    force[k] = r.force;
    overlap[k] = r.overlap;
  }
  writeArray(c, "body_i", body_i, "-");
  writeArray(c, "body_j", body_j, "-");
  writeArray(c, "sphere_i", sphere_i, "-");
  writeArray(c, "sphere_j", sphere_j, "-");
  writeVectors(c, "point", point, "m");
  writeVectors(c, "normal", normal, "-");
  writeVectors(c, "force", force, "N");
  writeArray(c, "overlap", overlap, "m");
}

void readState(const H5::Group& g, Snapshot& s) {
  s.time = readDoubleAttribute(g, "time");
  s.position = readVectors(g, "position");
  s.orientation = readQuats(g, "orientation");
  s.velocity = readVectors(g, "velocity");
  s.angular_velocity = readVectors(g, "angular_velocity");
  s.shape = readArray<int>(g, "shape");
  const std::size_t n = s.position.size();
  for (std::size_t m : {s.orientation.size(), s.velocity.size(), s.angular_velocity.size(), s.shape.size()}) {
    if (m != n) throw std::runtime_error("the per-body datasets of /state differ in length");
  }

  const H5::Group c = g.openGroup("contacts");
  const std::vector<int> body_i = readArray<int>(c, "body_i");
  const std::vector<int> body_j = readArray<int>(c, "body_j");
  const std::vector<int> sphere_i = readArray<int>(c, "sphere_i");
  const std::vector<int> sphere_j = readArray<int>(c, "sphere_j");
  const std::vector<Vec3> point = readVectors(c, "point");
  const std::vector<Vec3> normal = readVectors(c, "normal");
  const std::vector<Vec3> force = readVectors(c, "force");
  const std::vector<double> overlap = readArray<double>(c, "overlap");
  const std::size_t k = body_i.size();
  for (std::size_t m : {body_j.size(), sphere_i.size(), sphere_j.size(), point.size(), normal.size(), force.size(),
                        overlap.size()}) {
    if (m != k) throw std::runtime_error("the datasets of /state/contacts differ in length");
  }
  s.contacts.resize(k);
  for (std::size_t i = 0; i < k; ++i)
    s.contacts[i] = {body_i[i], body_j[i], sphere_i[i], sphere_j[i], point[i], normal[i], force[i], overlap[i]};
}

void writeContainer(const H5::Group& g, const ContainerSpec& c, const Vec3& offset) {
  writeAttribute(g, "type", std::string(containerTypeName(c.type)));
  writeAttribute(g, "width", c.width, "m");
  writeAttribute(g, "depth", c.depth, "m");
  writeAttribute(g, "diameter", c.diameter, "m");
  writeAttribute(g, "floor_z", c.floor_z, "m");
  writeAttribute(g, "container_offset", components(offset), "m");
}

void readContainer(const H5::Group& g, ContainerSpec& c, Vec3& offset) {
  c.type = containerType(readStringAttribute(g, "type"));
  c.width = readDoubleAttribute(g, "width");
  c.depth = readDoubleAttribute(g, "depth");
  c.diameter = readDoubleAttribute(g, "diameter");
  c.floor_z = readDoubleAttribute(g, "floor_z");
  offset = vec3(readDoublesAttribute(g, "container_offset", 3));
}

// --- the analysis, one group per PackingAnalysis member ---

/// One profile of analysis::WallOrderProfile: a column per quantity, a row per layer.
void writeWallOrderLayers(const H5::Group& g, const std::vector<analysis::WallOrderLayer>& layers) {
  std::vector<double> distance, p4, aligned;
  std::vector<int> cubes;
  for (const auto& layer : layers) {
    distance.push_back(layer.distance);
    cubes.push_back(layer.cubes);
    p4.push_back(layer.p4);
    aligned.push_back(layer.aligned);
  }
  writeArray(g, "distance", distance, "m");
  writeArray(g, "cubes", cubes, "-");
  writeArray(g, "p4", p4, "-");
  writeArray(g, "aligned", aligned, "-");
}

void writeOrientation(const H5::Group& g, const analysis::OrientationOrder& o) {
  writeArray(g, "bodies", o.bodies, "-");
  writeArray(g, "tilt", o.tilt, "rad");
  writeScalar(g, "mean_tilt", o.mean_tilt, "rad");
  writeScalar(g, "p4", o.p4, "-");
  writeArray(g, "cubatic_director", o.cubatic_director.data(), {3}, "-");
  writeScalar(g, "s2", o.s2, "-");
  writeArray(g, "nematic_director", o.nematic_director.data(), {3}, "-");
}

void writeAnalysis(const H5::Group& g, const analysis::PackingAnalysis& a) {
  writeScalar(g, "length_scale", a.length_scale, "m");
  writeScalar(g, "whole_bed_density", a.whole_bed_density, "-");

  const H5::Group bed = g.createGroup("bed");
  writeScalar(bed, "height", a.bed.height, "m");
  writeScalar(bed, "max_height", a.bed.max_height, "m");
  writeScalar(bed, "columns", a.bed.columns, "-");
  writeScalar(bed, "empty_columns", a.bed.empty_columns, "-");
  writeScalar(bed, "column_width_x", a.bed.column_width_x, "m");
  writeScalar(bed, "column_width_y", a.bed.column_width_y, "m");

  const H5::Group region = g.createGroup("region");
  writeAttribute(region, "shape",
                 std::string(a.region.shape == analysis::SamplingRegion::Shape::Box ? "box" : "cylinder"));
  writeAttribute(region, "periodic", static_cast<int>(a.region.periodic));
  writeArray(region, "lo", a.region.lo.data(), {3}, "m");
  writeArray(region, "hi", a.region.hi.data(), {3}, "m");
  writeScalar(region, "centre_x", a.region.centre_x, "m");
  writeScalar(region, "centre_y", a.region.centre_y, "m");
  writeScalar(region, "radius", a.region.radius, "m");
  writeScalar(region, "volume", a.region.volume(), "m^3");

  const H5::Group density = g.createGroup("density");
  writeScalar(density, "solid", a.density.solid, "-");
  writeScalar(density, "solid_error", a.density.solid_error, "-");
  writeScalar(density, "hull", a.density.hull, "-");
  writeScalar(density, "hull_error", a.density.hull_error, "-");
  writeScalar(density, "sphere_union", a.density.sphere_union, "-");
  writeScalar(density, "sphere_union_error", a.density.sphere_union_error, "-");
  writeScalar(density, "samples", a.density.samples, "-");
  writeScalar(density, "region_volume", a.density.region_volume, "m^3");

  const H5::Group cn = g.createGroup("coordination");
  writeArray(cn, "per_body", a.coordination.per_body, "-");
  writeArray(cn, "wall_contacts", a.coordination.wall_contacts, "-");
  writeArray(cn, "histogram", a.coordination.histogram, "-");
  writeScalar(cn, "mean", a.coordination.mean, "-");
  writeScalar(cn, "mean_in_region", a.coordination.mean_in_region, "-");
  writeScalar(cn, "bodies_in_region", a.coordination.bodies_in_region, "-");
  writeScalar(cn, "bodies_touching_walls", a.coordination.bodies_touching_walls, "-");
  writeScalar(cn, "touching_pairs", a.coordination.touching_pairs, "-");

  const H5::Group rdf = g.createGroup("rdf");
  writeArray(rdf, "r", a.rdf.r, "m");
  writeArray(rdf, "g", a.rdf.g, "-");
  writeArray(rdf, "g_error", a.rdf.g_error, "-");
  writeArray(rdf, "counts", a.rdf.counts, "-");
  writeScalar(rdf, "bin_width", a.rdf.bin_width, "m");
  writeScalar(rdf, "region_bodies", a.rdf.region_bodies, "-");
  writeScalar(rdf, "reference_bodies", a.rdf.reference_bodies, "-");
  writeScalar(rdf, "number_density", a.rdf.number_density, "1/m^3");

  writeOrientation(g.createGroup("orientation"), a.orientation);
  writeOrientation(g.createGroup("orientation_all"), a.orientation_all);

  const H5::Group wall_order = g.createGroup("wall_order");
  writeScalar(wall_order, "layer_width", a.wall_order.layer_width, "m");
  writeScalar(wall_order, "alignment_angle", a.wall_order.alignment_angle, "rad");
  writeScalar(wall_order, "aligned_random", analysis::randomAlignedFraction(a.wall_order.alignment_angle), "-");
  writeWallOrderLayers(wall_order.createGroup("side"), a.wall_order.side);
  writeWallOrderLayers(wall_order.createGroup("floor"), a.wall_order.floor);

  const H5::Group types = g.createGroup("contact_types");
  const std::vector<long> counts(a.contact_types.counts.begin(), a.contact_types.counts.end());
  writeArray(types, "counts", counts, "-");
  std::vector<std::string> names;
  for (int k = 0; k < analysis::kContactTypeCount; ++k) {
    names.emplace_back(analysis::contactTypeName(static_cast<analysis::ContactType>(k)));
    std::string field = names.back();  // "face-face" -> face_face, as summary.json names it
    for (char& ch : field) ch = ch == '-' ? '_' : ch;
    writeScalar(types, field, counts[static_cast<std::size_t>(k)], "-");
  }
  writeAttribute(types.openDataSet("counts"), "type_names", names);
  const std::size_t n = a.contact_types.pairs.size();
  std::vector<int> body_a(n), body_b(n), type(n), feature_a(n), feature_b(n), element_contacts(n), patch(n);
  std::vector<Vec3> normal(n);
  for (std::size_t k = 0; k < n; ++k) {
    const analysis::PairContact& p = a.contact_types.pairs[k];
    body_a[k] = p.body_a;
    body_b[k] = p.body_b;
    type[k] = static_cast<int>(p.type);
    feature_a[k] = static_cast<int>(p.feature_a);
    feature_b[k] = static_cast<int>(p.feature_b);
    element_contacts[k] = p.element_contacts;
    patch[k] = p.patch_dimension;
    normal[k] = p.normal;
  }
  const H5::Group pairs = types.createGroup("pairs");
  writeArray(pairs, "body_a", body_a, "-");
  writeArray(pairs, "body_b", body_b, "-");
  writeArray(pairs, "type", type, "-");
  writeAttribute(pairs.openDataSet("type"), "type_names", names);
  writeArray(pairs, "feature_a", feature_a, "-");
  writeArray(pairs, "feature_b", feature_b, "-");
  const std::vector<std::string> features{"face", "edge", "vertex"};
  writeAttribute(pairs.openDataSet("feature_a"), "feature_names", features);
  writeAttribute(pairs.openDataSet("feature_b"), "feature_names", features);
  writeArray(pairs, "element_contacts", element_contacts, "-");
  writeArray(pairs, "patch_dimension", patch, "-");
  writeVectors(pairs, "normal", normal, "-");
}

}  // namespace

void writeResultFile(const std::filesystem::path& path, const ResultFile& result, const ResultAnalyses& analyses) {
  H5::Exception::dontPrint();
  try {
    // Built in memory, written aside and renamed: a full disk leaves no torn file and never reaches HDF5.
    writeFileAtomically(path, [&](H5::H5File& file) {
      const Snapshot& s = result.snapshot;
      writeAttribute(file, "format", std::string(kResultFormat));
      writeAttribute(file, "version", std::string(CUBEPACK_VERSION));
      writeAttribute(file, "job", result.job_json);
      writeAttribute(file, "shape_count", static_cast<int>(s.shapes.size()));
      writeState(file.createGroup("state"), s);
      writeContainer(file.createGroup("container"), s.container, s.container_offset);
      for (std::size_t k = 0; k < s.shapes.size(); ++k) writeShape(file.createGroup(shapeGroupName(k)), s.shapes[k]);
      writeSeries(file.createGroup("series"), result.series);
      const H5::Group group = file.createGroup("analysis");
      if (analyses.final_packing) writeAnalysis(group.createGroup("final"), *analyses.final_packing);
      if (analyses.loose_packing) writeAnalysis(group.createGroup("loose"), *analyses.loose_packing);
      if (result.checkpoint) writeCheckpointGroup(file.createGroup("checkpoint"), *result.checkpoint);
    });
  } catch (...) {
    rethrow("cannot write result file " + path.string());
  }
}

ResultFile readResultFile(const std::filesystem::path& path) {
  H5::Exception::dontPrint();
  const std::string what = "cannot read result file " + path.string();
  if (!std::filesystem::exists(path)) throw std::runtime_error(what + ": no such file");
  if (!H5::H5File::isHdf5(path.string())) throw std::runtime_error(what + ": not an HDF5 file (or corrupt)");
  try {
    const H5::H5File file(path.string(), H5F_ACC_RDONLY);
    if (!hasAttribute(file, "format") || readStringAttribute(file, "format") != kResultFormat)
      throw std::runtime_error(std::string("not a result file (no format attribute \"") + kResultFormat + "\")");
    ResultFile result;
    result.job_json = readStringAttribute(file, "job");
    result.version = readStringAttribute(file, "version");
    Snapshot& s = result.snapshot;
    readState(file.openGroup("state"), s);
    readContainer(file.openGroup("container"), s.container, s.container_offset);
    const long shapes = readLongAttribute(file, "shape_count");
    for (long k = 0; k < shapes; ++k) s.shapes.push_back(readShape(file.openGroup(shapeGroupName(k))));
    for (int id : s.shape) {
      if (id < 0 || id >= shapes) throw std::runtime_error("/state/shape refers to a template that is not stored");
    }
    result.series = readSeries(file.openGroup("series"));
    if (file.nameExists("checkpoint")) result.checkpoint = readCheckpointGroup(file.openGroup("checkpoint"));
    return result;
  } catch (...) {
    rethrow(what);
  }
}

}  // namespace cubepack
