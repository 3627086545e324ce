#pragma once
// Private to cubepack_io: the few HDF5 operations result.h5 and checkpoint.h5 are written with, on top of the
// HDF5 C++ API. Every array is a dataset of native type (doubles as 64-bit IEEE, so round trips are exact)
// carrying a `units` attribute; empty arrays are zero-extent datasets that are created but never written or
// read (HDF5 rejects some calls on zero-size selections). Errors are std::runtime_error naming the object.
#include <H5Cpp.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cubepack/io/checkpoint_file.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack::h5 {

/// Native HDF5 type of a C++ element type.
template <class T>
const H5::PredType& nativeType();

/// Write an HDF5 file whose contents `fill` makes: built in memory, then written beside `path`, synced and
/// renamed onto it. A failed write (a full disk) is then an ordinary error of this function, the file
/// beside is removed, and `path` keeps what it held; HDF5 itself never meets the failing disk (after a
/// failed write to disk, closing an HDF5 file can crash the process).
void writeFileAtomically(const std::filesystem::path& path, const std::function<void(H5::H5File&)>& fill);

// --- attributes (scalars, short fixed arrays, strings) ---
void writeAttribute(const H5::H5Object& object, const std::string& name, double value);
void writeAttribute(const H5::H5Object& object, const std::string& name, long value);
void writeAttribute(const H5::H5Object& object, const std::string& name, int value);
void writeAttribute(const H5::H5Object& object, const std::string& name, const std::vector<double>& values);
void writeAttribute(const H5::H5Object& object, const std::string& name, const std::string& value);
void writeAttribute(const H5::H5Object& object, const std::string& name, const std::vector<std::string>& values);
/// A numeric attribute with its unit beside it, as `<name>_units`.
void writeAttribute(const H5::H5Object& object, const std::string& name, double value, const char* units);
void writeAttribute(const H5::H5Object& object, const std::string& name, const std::vector<double>& values,
                    const char* units);

double readDoubleAttribute(const H5::H5Object& object, const std::string& name);
long readLongAttribute(const H5::H5Object& object, const std::string& name);
std::vector<double> readDoublesAttribute(const H5::H5Object& object, const std::string& name, std::size_t count);
std::string readStringAttribute(const H5::H5Object& object, const std::string& name);
bool hasAttribute(const H5::H5Object& object, const std::string& name);

// --- datasets ---
/// A dataset of shape `dims` (row-major) from `data`, with a `units` attribute.
template <class T>
void writeArray(const H5::Group& group, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
                const char* units);
template <class T>
void writeArray(const H5::Group& group, const std::string& name, const std::vector<T>& data, const char* units) {
  writeArray(group, name, data.data(), {data.size()}, units);
}
void writeArray(const H5::Group& group, const std::string& name, const std::vector<bool>& data, const char* units);
/// A 0-d dataset.
template <class T>
void writeScalar(const H5::Group& group, const std::string& name, T value, const char* units) {
  writeArray(group, name, &value, {}, units);
}
/// An N x 3 dataset.
void writeVectors(const H5::Group& group, const std::string& name, const std::vector<Vec3>& data, const char* units);
/// An N x 4 dataset, w x y z.
void writeQuats(const H5::Group& group, const std::string& name, const std::vector<Quat>& data);

/// The dataset's elements in row-major order; its shape must have `columns` columns (0: rank 1, -1: rank 0).
template <class T>
std::vector<T> readArray(const H5::Group& group, const std::string& name, int columns = 0);
template <class T>
T readScalar(const H5::Group& group, const std::string& name) {
  return readArray<T>(group, name, -1).at(0);
}
std::vector<bool> readBools(const H5::Group& group, const std::string& name);
std::vector<Vec3> readVectors(const H5::Group& group, const std::string& name);
std::vector<Quat> readQuats(const H5::Group& group, const std::string& name);

// --- composite groups shared by result.h5 and checkpoint.h5 ---
/// One dataset per ProgressRecord field; `phase` as an int with a `phase_names` attribute.
void writeSeries(const H5::Group& group, const std::vector<ProgressRecord>& series);
std::vector<ProgressRecord> readSeries(const H5::Group& group);

/// A Checkpoint in a group (the root of checkpoint.h5, or /checkpoint of result.h5).
void writeCheckpointGroup(const H5::Group& group, const Checkpoint& checkpoint);
[[nodiscard]] Checkpoint readCheckpointGroup(const H5::Group& group);

/// The exception being handled (HDF5's own, or any std::exception), rethrown as std::runtime_error
/// "<what>: <its message>". Call only inside a catch block., rethrown as std::runtime_error naming `what`.
[[noreturn]] void rethrow(const std::string& what);

}  // namespace cubepack::h5
