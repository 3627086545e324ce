#include "h5_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include <stdexcept>
#include <type_traits>

namespace cubepack::h5 {

template <>
const H5::PredType& nativeType<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <>
const H5::PredType& nativeType<int>() { return H5::PredType::NATIVE_INT; }
template <>
const H5::PredType& nativeType<long>() { return H5::PredType::NATIVE_LONG; }
template <>
const H5::PredType& nativeType<std::uint8_t>() { return H5::PredType::NATIVE_UINT8; }

namespace {

H5::StrType stringType() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

H5::DataSpace simpleSpace(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return H5::DataSpace(H5S_SCALAR);
  return H5::DataSpace(static_cast<int>(dims.size()), dims.data());
}

std::string objectName(const H5::H5Object& location, const std::string& name) {
  std::string path = location.getObjName();
  if (path.empty() || path.back() != '/') path += '/';
  return path + name;
}

H5::Attribute openAttribute(const H5::H5Object& object, const std::string& name) {
  if (!object.attrExists(name)) throw std::runtime_error("missing attribute " + objectName(object, name));
  return object.openAttribute(name);
}

H5::DataSet openDataSet(const H5::Group& group, const std::string& name) {
  if (!group.nameExists(name)) throw std::runtime_error("missing dataset " + objectName(group, name));
  return group.openDataSet(name);
}

std::vector<hsize_t> extent(const H5::DataSpace& space) {
  if (space.getSimpleExtentType() == H5S_SCALAR) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(dims.data());
  return dims;
}

hsize_t elementCount(const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

template <class T>
H5T_class_t typeClass() {
  return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
}

}  // namespace

// --- attributes ---

void writeAttribute(const H5::H5Object& object, const std::string& name, double value) {
  object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_DOUBLE, &value);
}

void writeAttribute(const H5::H5Object& object, const std::string& name, long value) {
  object.createAttribute(name, H5::PredType::NATIVE_LONG, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_LONG, &value);
}

void writeAttribute(const H5::H5Object& object, const std::string& name, int value) {
  object.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT, &value);
}

void writeAttribute(const H5::H5Object& object, const std::string& name, const std::vector<double>& values) {
  // An attribute may not have a zero-size dataspace; a zero-length list is stored as a null dataspace.
  if (values.empty()) {
    object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_NULL));
    return;
  }
  const hsize_t n = values.size();
  object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &n))
      .write(H5::PredType::NATIVE_DOUBLE, values.data());
}

void writeAttribute(const H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::StrType type = stringType();
  object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value);
}

void writeAttribute(const H5::H5Object& object, const std::string& name, const std::vector<std::string>& values) {
  const H5::StrType type = stringType();
  if (values.empty()) {
    object.createAttribute(name, type, H5::DataSpace(H5S_NULL));
    return;
  }
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  const hsize_t n = values.size();
  object.createAttribute(name, type, H5::DataSpace(1, &n)).write(type, pointers.data());
}

void writeAttribute(const H5::H5Object& object, const std::string& name, double value, const char* units) {
  writeAttribute(object, name, value);
  writeAttribute(object, name + "_units", std::string(units));
}

void writeAttribute(const H5::H5Object& object, const std::string& name, const std::vector<double>& values,
                    const char* units) {
  writeAttribute(object, name, values);
  writeAttribute(object, name + "_units", std::string(units));
}

bool hasAttribute(const H5::H5Object& object, const std::string& name) { return object.attrExists(name); }

double readDoubleAttribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute attribute = openAttribute(object, name);
  if (attribute.getSpace().getSimpleExtentNpoints() != 1 || attribute.getTypeClass() != H5T_FLOAT)
    throw std::runtime_error("attribute " + objectName(object, name) + " is not a floating-point scalar");
  double value = 0;
  attribute.read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

long readLongAttribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute attribute = openAttribute(object, name);
  if (attribute.getSpace().getSimpleExtentNpoints() != 1 || attribute.getTypeClass() != H5T_INTEGER)
    throw std::runtime_error("attribute " + objectName(object, name) + " is not an integer scalar");
  long value = 0;
  attribute.read(H5::PredType::NATIVE_LONG, &value);
  return value;
}

std::vector<double> readDoublesAttribute(const H5::H5Object& object, const std::string& name, std::size_t count) {
  const H5::Attribute attribute = openAttribute(object, name);
  const H5::DataSpace space = attribute.getSpace();
  const std::size_t n =
      space.getSimpleExtentType() == H5S_NULL ? 0 : static_cast<std::size_t>(space.getSimpleExtentNpoints());
  if (n != count || attribute.getTypeClass() != H5T_FLOAT)
    throw std::runtime_error("attribute " + objectName(object, name) + " is not " + std::to_string(count) +
                             " floating-point numbers");
  std::vector<double> values(n);
  if (n > 0) attribute.read(H5::PredType::NATIVE_DOUBLE, values.data());
  return values;
}

std::string readStringAttribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute attribute = openAttribute(object, name);
  if (attribute.getTypeClass() != H5T_STRING)
    throw std::runtime_error("attribute " + objectName(object, name) + " is not a string");
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return value;
}

// --- datasets ---

template <class T>
void writeArray(const H5::Group& group, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
                const char* units) {
  const H5::DataSet dataset = group.createDataSet(name, nativeType<T>(), simpleSpace(dims));
  if (elementCount(dims) > 0) dataset.write(data, nativeType<T>());
  writeAttribute(dataset, "units", std::string(units));
}

template void writeArray<double>(const H5::Group&, const std::string&, const double*, const std::vector<hsize_t>&,
                                 const char*);
template void writeArray<int>(const H5::Group&, const std::string&, const int*, const std::vector<hsize_t>&,
                              const char*);
template void writeArray<long>(const H5::Group&, const std::string&, const long*, const std::vector<hsize_t>&,
                               const char*);
template void writeArray<std::uint8_t>(const H5::Group&, const std::string&, const std::uint8_t*,
                                       const std::vector<hsize_t>&, const char*);

void writeArray(const H5::Group& group, const std::string& name, const std::vector<bool>& data, const char* units) {
  const std::vector<std::uint8_t> bytes(data.begin(), data.end());
  writeArray(group, name, bytes, units);
}

void writeVectors(const H5::Group& group, const std::string& name, const std::vector<Vec3>& data, const char* units) {
  std::vector<double> flat;
  flat.reserve(3 * data.size());
  for (const Vec3& v : data) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  writeArray(group, name, flat.data(), {data.size(), 3}, units);
}

void writeQuats(const H5::Group& group, const std::string& name, const std::vector<Quat>& data) {
  std::vector<double> flat;
  flat.reserve(4 * data.size());
  for (const Quat& q : data) flat.insert(flat.end(), {q.w(), q.x(), q.y(), q.z()});
  writeArray(group, name, flat.data(), {data.size(), 4}, "-");
  writeAttribute(group.openDataSet(name), "components", std::string("w x y z"));
}

template <class T>
std::vector<T> readArray(const H5::Group& group, const std::string& name, int columns) {
  const H5::DataSet dataset = openDataSet(group, name);
  const std::vector<hsize_t> dims = extent(dataset.getSpace());
  const bool shape_ok = columns < 0    ? dims.empty()
                        : columns == 0 ? dims.size() == 1
                                       : dims.size() == 2 && dims[1] == static_cast<hsize_t>(columns);
  if (!shape_ok) {
    const std::string expected = columns < 0    ? "a scalar"
                                 : columns == 0 ? "one-dimensional"
                                                : "N x " + std::to_string(columns);
    throw std::runtime_error("dataset " + objectName(group, name) + " is not " + expected);
  }
  if (dataset.getTypeClass() != typeClass<T>())
    throw std::runtime_error("dataset " + objectName(group, name) + " has the wrong element type");
  std::vector<T> data(elementCount(dims));
  if (!data.empty()) dataset.read(data.data(), nativeType<T>());
  return data;
}

template std::vector<double> readArray<double>(const H5::Group&, const std::string&, int);
template std::vector<int> readArray<int>(const H5::Group&, const std::string&, int);
template std::vector<long> readArray<long>(const H5::Group&, const std::string&, int);
template std::vector<std::uint8_t> readArray<std::uint8_t>(const H5::Group&, const std::string&, int);

std::vector<bool> readBools(const H5::Group& group, const std::string& name) {
  const std::vector<std::uint8_t> bytes = readArray<std::uint8_t>(group, name);
  std::vector<bool> data(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) data[i] = bytes[i] != 0;
  return data;
}

std::vector<Vec3> readVectors(const H5::Group& group, const std::string& name) {
  const std::vector<double> flat = readArray<double>(group, name, 3);
  std::vector<Vec3> data(flat.size() / 3);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return data;
}

std::vector<Quat> readQuats(const H5::Group& group, const std::string& name) {
  const std::vector<double> flat = readArray<double>(group, name, 4);
  std::vector<Quat> data(flat.size() / 4);
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = Quat(flat[4 * i], flat[4 * i + 1], flat[4 * i + 2], flat[4 * i + 3]);  // Eigen's order: w x y z
  return data;
}

// --- the series ---

void writeSeries(const H5::Group& group, const std::vector<ProgressRecord>& series) {
  const std::size_t n = series.size();
  std::vector<long> step(n);
  std::vector<int> phase(n);
  std::vector<double> time(n), density(n), density_error(n), mean_cn(n), kinetic_energy(n), bed_height(n);
  std::vector<Vec3> displacement(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ProgressRecord& r = series[i];
    step[i] = r.step;
    time[i] = r.time;
    phase[i] = static_cast<int>(r.phase);
    density[i] = r.density;
    density_error[i] = r.density_error;
    mean_cn[i] = r.mean_cn;
    kinetic_energy[i] = r.kinetic_energy;
    bed_height[i] = r.bed_height;
    displacement[i] = r.container_displacement;
  }
  writeArray(group, "step", step, "-");
  writeArray(group, "time", time, "s");
  writeArray(group, "phase", phase, "-");
  std::vector<std::string> names;
  for (Phase p : {Phase::Pour, Phase::Vibrate, Phase::Relax, Phase::Done}) names.emplace_back(phaseName(p));
  writeAttribute(group.openDataSet("phase"), "phase_names", names);
  writeArray(group, "density", density, "-");
  writeArray(group, "density_error", density_error, "-");
  writeArray(group, "mean_cn", mean_cn, "-");
  writeArray(group, "kinetic_energy", kinetic_energy, "J");
  writeArray(group, "bed_height", bed_height, "m");
  writeVectors(group, "container_displacement", displacement, "m");
}

std::vector<ProgressRecord> readSeries(const H5::Group& group) {
  const std::vector<long> step = readArray<long>(group, "step");
  const std::vector<double> time = readArray<double>(group, "time");
  const std::vector<int> phase = readArray<int>(group, "phase");
  const std::vector<double> density = readArray<double>(group, "density");
  const std::vector<double> density_error = readArray<double>(group, "density_error");
  const std::vector<double> mean_cn = readArray<double>(group, "mean_cn");
  const std::vector<double> kinetic_energy = readArray<double>(group, "kinetic_energy");
  const std::vector<double> bed_height = readArray<double>(group, "bed_height");
  const std::vector<Vec3> displacement = readVectors(group, "container_displacement");
  const std::size_t n = step.size();
  for (std::size_t size : {time.size(), phase.size(), density.size(), density_error.size(), mean_cn.size(),
                           kinetic_energy.size(), bed_height.size(), displacement.size()}) {
    if (size != n) throw std::runtime_error("the series datasets in " + group.getObjName() + " differ in length");
  }
  std::vector<ProgressRecord> series(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (phase[i] < 0 || phase[i] > static_cast<int>(Phase::Done))
      throw std::runtime_error("phase " + std::to_string(phase[i]) + " out of range in " + group.getObjName());
    series[i] = {step[i],           time[i],           static_cast<Phase>(phase[i]), density[i], density_error[i],
                 mean_cn[i],        kinetic_energy[i], bed_height[i],                displacement[i]};
  }
  return series;
}

void writeFileAtomically(const std::filesystem::path& path, const std::function<void(H5::H5File&)>& fill) {
  std::vector<char> image;
  {
    H5::FileAccPropList access;
    // The core driver: the file lives in memory only (no backing store), grown 1 MiB at a time.
    if (H5Pset_fapl_core(access.getId(), 1 << 20, 0) < 0) throw std::runtime_error("cannot set up an HDF5 file in memory");
    // A name of its own: HDF5 refuses to create a file of the name of one still open, in memory too.
    static std::atomic<unsigned long> serial{0};
    const std::string name = path.string() + ".in-memory-" + std::to_string(++serial);
    H5::H5File file(name, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
    fill(file);
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size <= 0) throw std::runtime_error("cannot take the image of an HDF5 file in memory");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file.getId(), image.data(), image.size()) != size)
      throw std::runtime_error("cannot take the image of an HDF5 file in memory");
  }
  std::filesystem::path aside = path;
  aside += ".tmp";
  const int fd = ::open(aside.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + aside.string() + ": " + std::strerror(errno));
  std::size_t written = 0;
  int error = 0;
  while (written < image.size()) {
    const ssize_t n = ::write(fd, image.data() + written, image.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      break;
    }
    written += static_cast<std::size_t>(n);
  }
  if (!error && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && !error) error = errno;
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(aside, ignored);
    throw std::runtime_error("cannot write " + aside.string() + ": " + std::strerror(error));
  }
  std::filesystem::rename(aside, path);
}

void rethrow(const std::string& what) {
  try {
    throw;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(what + ": " + e.getDetailMsg());
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
}

}  // namespace cubepack::h5
