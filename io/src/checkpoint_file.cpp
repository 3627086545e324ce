#include "cubepack/io/checkpoint_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "h5_io.hpp"

namespace cubepack {

namespace {

constexpr const char* kCheckpointFormat = "cubepack-checkpoint-1";

}  // namespace

namespace h5 {

void writeCheckpointGroup(const H5::Group& group, const Checkpoint& checkpoint) {
  writeAttribute(group, "job", checkpoint.job_json);
  writeAttribute(group, "runner_state", checkpoint.runner_state);

  const H5::Group protocol = group.createGroup("protocol");
  const ProtocolState& p = checkpoint.protocol;
  writeAttribute(protocol, "phase", static_cast<int>(p.phase));
  writeAttribute(protocol, "phase_name", std::string(phaseName(p.phase)));
  writeAttribute(protocol, "phase_start", p.phase_start, "s");
  writeAttribute(protocol, "vibration_start", p.vibration_start, "s");
  writeAttribute(protocol, "vibration_end", p.vibration_end, "s");
  writeAttribute(protocol, "settle_timed_out", static_cast<int>(p.settle_timed_out));
  writeAttribute(protocol, "steps_since_record", p.steps_since_record);
  writeAttribute(protocol, "batches_released", static_cast<long>(p.batches_released));
  writeAttribute(protocol, "batch_release_time", p.batch_release_time, "s");

  const H5::Group dynamics = group.createGroup("dynamics");
  const Simulation::DynamicState& d = checkpoint.dynamics;
  writeAttribute(dynamics, "time", d.time, "s");
  writeAttribute(dynamics, "step", d.step);
  writeAttribute(dynamics, "forces_current", static_cast<int>(d.forces_current));
  writeAttribute(dynamics, "neighbor_rebuilds", d.stats.neighbor_rebuilds);
  writeAttribute(dynamics, "pair_count", d.stats.pair_count);
  writeAttribute(dynamics, "max_overlap", d.stats.max_overlap, "m");
  writeVectors(dynamics, "x", d.x, "m");
  writeQuats(dynamics, "q", d.q);
  writeVectors(dynamics, "v", d.v, "m/s");
  writeVectors(dynamics, "L_body", d.L_body, "kg m^2/s");
  writeVectors(dynamics, "F", d.F, "N");
  writeVectors(dynamics, "T", d.T, "N m");
  writeVectors(dynamics, "F_contact", d.F_contact, "N");
  writeArray(dynamics, "pair_sphere_i", d.pair_sphere_i, "-");
  writeArray(dynamics, "pair_sphere_j", d.pair_sphere_j, "-");
  writeVectors(dynamics, "pair_history", d.pair_history, "m");
  writeArray(dynamics, "wall_sphere", d.wall_sphere, "-");
  writeArray(dynamics, "wall_index", d.wall_index, "-");
  writeVectors(dynamics, "wall_history", d.wall_history, "m");
  writeVectors(dynamics, "sphere_position_at_build", d.sphere_position_at_build, "m");
  writeVectors(dynamics, "wall_shift_at_build", d.wall_shift_at_build, "m");
  writeAttribute(dynamics, "skin_length", d.skin_length, "m");
  writeAttribute(dynamics, "lists_current", static_cast<long>(d.lists_current));

  writeSeries(group.createGroup("series"), checkpoint.series);
}

Checkpoint readCheckpointGroup(const H5::Group& group) {
  Checkpoint checkpoint;
  checkpoint.job_json = readStringAttribute(group, "job");
  checkpoint.runner_state = readStringAttribute(group, "runner_state");

  const H5::Group protocol = group.openGroup("protocol");
  ProtocolState& p = checkpoint.protocol;
  const long phase = readLongAttribute(protocol, "phase");
  if (phase < 0 || phase > static_cast<long>(Phase::Done))
    throw std::runtime_error("protocol phase " + std::to_string(phase) + " out of range");
  p.phase = static_cast<Phase>(phase);
  p.phase_start = readDoubleAttribute(protocol, "phase_start");
  p.vibration_start = readDoubleAttribute(protocol, "vibration_start");
  p.vibration_end = readDoubleAttribute(protocol, "vibration_end");
  p.settle_timed_out = readLongAttribute(protocol, "settle_timed_out") != 0;
  // Checkpoints written before a stop could fall between two records have none: they sit on a record.
  p.steps_since_record = protocol.attrExists("steps_since_record") ? readLongAttribute(protocol, "steps_since_record") : 0;
  // Checkpoints written before the pour in batches have none: their pour was one column batch, released at 0.
  p.batches_released =
      protocol.attrExists("batches_released") ? static_cast<int>(readLongAttribute(protocol, "batches_released")) : 1;
  p.batch_release_time = protocol.attrExists("batch_release_time") ? readDoubleAttribute(protocol, "batch_release_time") : 0;

  const H5::Group dynamics = group.openGroup("dynamics");
  Simulation::DynamicState& d = checkpoint.dynamics;
  d.time = readDoubleAttribute(dynamics, "time");
  d.step = readLongAttribute(dynamics, "step");
  d.forces_current = readLongAttribute(dynamics, "forces_current") != 0;
  d.stats.neighbor_rebuilds = readLongAttribute(dynamics, "neighbor_rebuilds");
  d.stats.pair_count = readLongAttribute(dynamics, "pair_count");
  d.stats.max_overlap = readDoubleAttribute(dynamics, "max_overlap");
  d.x = readVectors(dynamics, "x");
  d.q = readQuats(dynamics, "q");
  d.v = readVectors(dynamics, "v");
  d.L_body = readVectors(dynamics, "L_body");
  d.F = readVectors(dynamics, "F");
  d.T = readVectors(dynamics, "T");
  d.F_contact = readVectors(dynamics, "F_contact");
  d.pair_sphere_i = readArray<int>(dynamics, "pair_sphere_i");
  d.pair_sphere_j = readArray<int>(dynamics, "pair_sphere_j");
  d.pair_history = readVectors(dynamics, "pair_history");
  d.wall_sphere = readArray<int>(dynamics, "wall_sphere");
  d.wall_index = readArray<int>(dynamics, "wall_index");
  d.wall_history = readVectors(dynamics, "wall_history");
  d.sphere_position_at_build = readVectors(dynamics, "sphere_position_at_build");
  d.wall_shift_at_build = readVectors(dynamics, "wall_shift_at_build");
  d.skin_length = readDoubleAttribute(dynamics, "skin_length");
  d.lists_current = readLongAttribute(dynamics, "lists_current") != 0;

  const std::size_t bodies = d.x.size();
  for (std::size_t n : {d.q.size(), d.v.size(), d.L_body.size(), d.F.size(), d.T.size(), d.F_contact.size()}) {
    if (n != bodies) throw std::runtime_error("the per-body datasets of /dynamics differ in length");
  }
  if (d.pair_sphere_j.size() != d.pair_sphere_i.size() || d.pair_history.size() != d.pair_sphere_i.size())
    throw std::runtime_error("the pair-history datasets of /dynamics differ in length");
  if (d.wall_index.size() != d.wall_sphere.size() || d.wall_history.size() != d.wall_sphere.size())
    throw std::runtime_error("the wall-history datasets of /dynamics differ in length");

  checkpoint.series = readSeries(group.openGroup("series"));
  return checkpoint;
}

}  // namespace h5

void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  H5::Exception::dontPrint();
  try {
    // Built in memory, written aside, synced and renamed: a kill or a full disk mid-write leaves the previous one.
    h5::writeFileAtomically(path, [&](H5::H5File& file) {
      h5::writeAttribute(file, "format", std::string(kCheckpointFormat));
      h5::writeAttribute(file, "version", std::string(CUBEPACK_VERSION));
      h5::writeCheckpointGroup(file, checkpoint);
    });
  } catch (...) {
    h5::rethrow("cannot write checkpoint " + path.string());
  }
}

Checkpoint readCheckpoint(const std::filesystem::path& path) {
  H5::Exception::dontPrint();
  const std::string what = "cannot read checkpoint " + path.string();
  if (!std::filesystem::exists(path)) throw std::runtime_error(what + ": no such file");
  if (!H5::H5File::isHdf5(path.string())) throw std::runtime_error(what + ": not an HDF5 file (or corrupt)");
  try {
    const H5::H5File file(path.string(), H5F_ACC_RDONLY);
    if (!h5::hasAttribute(file, "format") || h5::readStringAttribute(file, "format") != kCheckpointFormat)
      throw std::runtime_error(std::string("not a checkpoint (no format attribute \"") + kCheckpointFormat + "\")");
    return h5::readCheckpointGroup(file);
  } catch (...) {
    h5::rethrow(what);
  }
}

}  // namespace cubepack
