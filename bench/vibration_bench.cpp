// Times the vibration of a settled bed of cubes, the problem of bench/README.md: N cubes of edge L = 10 mm,
// each 27 spheres of diameter L/3, in a 10L x 10L box, the floor moving as z = A sin(2 pi 50 t) with
// Gamma = 2, dt = 1e-5 s. The bed is poured and settled once and cached in the work folder.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "cubepack/random_insertion.hpp"
#include "cubepack/simulation.hpp"

using namespace cubepack;

namespace {

constexpr double kEdge = 0.01;
constexpr double kHalfBox = 5 * kEdge;

SimulationSettings benchSettings(int threads) {
  Material m;
  m.density = 2500;
  m.youngs_modulus = 1e7;
  m.poisson_ratio = 0.3;
  m.sliding_friction = 0.3;
  m.rolling_friction = 0.002;
  m.restitution = 0.5;
  SimulationSettings s;
  s.time_step = 1e-5;
  s.threads = threads;
  s.material = m;
  s.wall_material = m;
  return s;
}

ShapeTemplate benchCube() {
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(kEdge);
  spec.spheres_per_edge = 3;
  spec.sphere_radius = kEdge / 6;
  return makeTemplate(spec, 2500, MassModel::Solid);  // the solid cube's mass and inertia, as given to the peers
}

void addBox(Simulation& sim, double amplitude) {
  SinusoidalMotion floor_motion;
  floor_motion.axis = Vec3::UnitZ();
  floor_motion.amplitude = amplitude;
  floor_motion.frequency = amplitude > 0 ? 50.0 : 0.0;
  sim.addWall(PlaneWall{Vec3::Zero(), Vec3::UnitZ(), floor_motion});
  sim.addWall(PlaneWall{Vec3(-kHalfBox, 0, 0), Vec3::UnitX(), {}});
  sim.addWall(PlaneWall{Vec3(kHalfBox, 0, 0), -Vec3::UnitX(), {}});
  sim.addWall(PlaneWall{Vec3(0, -kHalfBox, 0), Vec3::UnitY(), {}});
  sim.addWall(PlaneWall{Vec3(0, kHalfBox, 0), -Vec3::UnitY(), {}});
}

// Packing fraction from the mean centre height, as the peers report it: N L^3 / (A_box 2 <z>).
double meanHeightFraction(const Simulation& sim) {
  double z = 0;
  for (int b = 0; b < sim.bodyCount(); ++b) z += sim.position(b).z();
  z /= sim.bodyCount();
  return sim.bodyCount() * std::pow(kEdge, 3) / (4 * kHalfBox * kHalfBox * 2 * z);
}

struct BodyRecord {
  double x[3], q[4], v[3], w[3];
};

std::vector<BodyInit> settleBed(int n, int threads, const std::filesystem::path& cache) {
  if (std::filesystem::exists(cache)) {
    std::ifstream in(cache, std::ios::binary);
    std::vector<BodyInit> bodies(n);
    for (BodyInit& b : bodies) {
      BodyRecord r;
      in.read(reinterpret_cast<char*>(&r), sizeof r);
      b.position = Vec3(r.x[0], r.x[1], r.x[2]);
      b.orientation = Quat(r.q[0], r.q[1], r.q[2], r.q[3]);
      b.velocity = Vec3(r.v[0], r.v[1], r.v[2]);
      b.angular_velocity = Vec3(r.w[0], r.w[1], r.w[2]);
    }
    if (in) return bodies;
  }
  std::fprintf(stderr, "settling a bed of %d cubes (cached in %s)...\n", n, cache.c_str());
  const auto start = std::chrono::steady_clock::now();
  Simulation sim(benchSettings(threads));
  const ShapeTemplate cube = benchCube();
  const int id = sim.addShape(cube);
  std::mt19937_64 rng(12345);
  InsertionRegion region;
  region.lo = Vec3(-kHalfBox, -kHalfBox, 0);
  region.hi = Vec3(kHalfBox, kHalfBox, 0);
  region.fill_fraction = 0.3;
  for (BodyInit b : randomInsertion(cube, id, n, region, rng)) {
    b.velocity = Vec3(0, 0, -0.5);
    sim.addBody(b);
  }
  addBox(sim, 0);
  // Settled: kinetic energy per cube below 1e-6 m g L (a speed of about 0.4 mm/s), after 0.3 s at least.
  const double threshold = 1e-6 * cube.mass * 9.81 * kEdge;
  while (sim.time() < 0.3 || sim.kineticEnergy() / n > threshold) {
    sim.run(1000);
    if (sim.time() > 5) break;
  }
  std::fprintf(stderr, "settled in %.2f s simulated, %.0f s wall\n", sim.time(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::filesystem::create_directories(cache.parent_path());
  std::ofstream out(cache, std::ios::binary);
  std::vector<BodyInit> bodies(n);
  for (int b = 0; b < n; ++b) {
    bodies[b] = {id, sim.position(b), sim.orientation(b), sim.velocity(b), sim.angularVelocity(b)};
    const Quat& q = bodies[b].orientation;
    BodyRecord r{{bodies[b].position.x(), bodies[b].position.y(), bodies[b].position.z()},
                 {q.w(), q.x(), q.y(), q.z()},
                 {bodies[b].velocity.x(), bodies[b].velocity.y(), bodies[b].velocity.z()},
                 {bodies[b].angular_velocity.x(), bodies[b].angular_velocity.y(), bodies[b].angular_velocity.z()}};
    out.write(reinterpret_cast<const char*>(&r), sizeof r);
  }
  return bodies;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times the vibration of a settled bed of 27-sphere cubes (bench/README.md)."};
  int n = 500, threads = 1;
  long steps = 10000;
  std::string work = "/tmp/cubepack-bench";
  app.add_option("--n", n, "number of cubes")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "OpenMP threads of the timed run")->check(CLI::PositiveNumber);
  app.add_option("--steps", steps, "timed steps")->check(CLI::PositiveNumber);
  app.add_option("--work", work, "folder for the cached bed");
  CLI11_PARSE(app, argc, argv);

  const auto bed = settleBed(n, 2, std::filesystem::path(work) / ("cubepack_bed_" + std::to_string(n) + ".bin"));
  Simulation sim(benchSettings(threads));
  const ShapeTemplate cube = benchCube();
  sim.addShape(cube);
  for (const BodyInit& b : bed) sim.addBody(b);
  addBox(sim, 2 * 9.81 / std::pow(2 * kPi * 50, 2));
  sim.step();  // the first step builds the lists; not timed, as the peers' setup is not
  const double phi_start = meanHeightFraction(sim);
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double body_steps = double(n) * steps / wall;
  std::printf("RESULT code=cubepack n=%d threads=%d steps=%ld wall_s=%.3f body_steps_per_s=%.4g sphere_steps_per_s=%.4g "
              "phi_start=%.4f phi_end=%.4f rebuilds=%ld max_overlap_over_L=%.4f\n",
              n, threads, steps, wall, body_steps, 27 * body_steps, phi_start, meanHeightFraction(sim),
              sim.stats().neighbor_rebuilds, sim.stats().max_overlap / kEdge);
  return 0;
}
