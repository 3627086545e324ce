// Times the vibration of a settled bed of cubes, the problem of bench/README.md: N cubes of edge L = 10 mm,
// each 27 spheres of diameter L/3 (or, with --spheres-per-edge 4, the default job's 64-sphere cube and
// material), in a 10L x 10L box, the floor moving as z = A sin(2 pi 50 t) with Gamma = 2, dt = 1e-5 s. The bed
// is poured and settled once and cached in the work folder; --tile KX KY makes a bed KX x KY times as wide of
// copies of the settled bed of N / (KX KY) cubes, in a box KX x KY times as wide (N = 20 000: 5 x 2 tiles of
// the N = 2000 bed).
#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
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

// The cube of the bed: 27 spheres (the peers' problem) or the default job's 64.
int g_spheres_per_edge = 3;

SimulationSettings benchSettings(int threads) {
  Material m;
  m.density = 2500;
  m.youngs_modulus = 1e7;
  if (g_spheres_per_edge == 3) {
    m.poisson_ratio = 0.3;
    m.sliding_friction = 0.3;
    m.rolling_friction = 0.002;
    m.restitution = 0.5;
  } else {
    m.sliding_friction = 1.0;  // examples/default.json; the rest is the default material
  }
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
  spec.spheres_per_edge = g_spheres_per_edge;
  spec.sphere_radius = kEdge / 6;
  // The 27-sphere cube has the solid cube's mass and inertia, as given to the peers; the default job's cube
  // those of its sphere union.
  return makeTemplate(spec, 2500, g_spheres_per_edge == 3 ? MassModel::Solid : MassModel::Union);
}

void addBox(Simulation& sim, double amplitude, double half_x = kHalfBox, double half_y = kHalfBox) {
  SinusoidalMotion floor_motion;
  floor_motion.axis = Vec3::UnitZ();
  floor_motion.amplitude = amplitude;
  floor_motion.frequency = amplitude > 0 ? 50.0 : 0.0;
  sim.addWall(PlaneWall{Vec3::Zero(), Vec3::UnitZ(), floor_motion});
  sim.addWall(PlaneWall{Vec3(-half_x, 0, 0), Vec3::UnitX(), {}});
  sim.addWall(PlaneWall{Vec3(half_x, 0, 0), -Vec3::UnitX(), {}});
  sim.addWall(PlaneWall{Vec3(0, -half_y, 0), Vec3::UnitY(), {}});
  sim.addWall(PlaneWall{Vec3(0, half_y, 0), -Vec3::UnitY(), {}});
}

// Packing fraction from the mean centre height, as the peers report it: N L^3 / (A_box 2 <z>).
double meanHeightFraction(const Simulation& sim, double box_area) {
  double z = 0;
  for (int b = 0; b < sim.bodyCount(); ++b) z += sim.position(b).z();
  z /= sim.bodyCount();
  return sim.bodyCount() * std::pow(kEdge, 3) / (box_area * 2 * z);
}

// Resident memory of the process (bytes), from /proc/self/statm.
double residentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return double(resident) * 4096.0;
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
  app.add_option("--spheres-per-edge", g_spheres_per_edge, "3: the peers' 27-sphere cube; 4: the default job's 64-sphere cube and material")
      ->check(CLI::IsMember({3, 4}));
  std::array<int, 2> tiles{1, 1};
  app.add_option("--tile", tiles, "KX KY: the bed is KX x KY copies side by side of the settled bed of N/(KX KY) cubes");
  CLI11_PARSE(app, argc, argv);
  const int copies = tiles[0] * tiles[1];
  if (tiles[0] < 1 || tiles[1] < 1 || n % copies != 0) {
    std::fprintf(stderr, "--tile: N must be a multiple of KX KY\n");
    return 2;
  }

  const int tile_n = n / copies;
  const std::string bed_name = (g_spheres_per_edge == 3 ? "cubepack_bed_" : "cubepack_bed64_") + std::to_string(tile_n) + ".bin";
  const auto tile_bed = settleBed(tile_n, 2, std::filesystem::path(work) / bed_name);
  const double rss_before = residentBytes();
  Simulation sim(benchSettings(threads));
  const ShapeTemplate cube = benchCube();
  sim.addShape(cube);
  const double half_x = kHalfBox * tiles[0], half_y = kHalfBox * tiles[1];
  for (int tx = 0; tx < tiles[0]; ++tx)
    for (int ty = 0; ty < tiles[1]; ++ty)
      for (BodyInit b : tile_bed) {
        b.position += Vec3(-half_x + (2 * tx + 1) * kHalfBox, -half_y + (2 * ty + 1) * kHalfBox, 0);
        sim.addBody(b);
      }
  addBox(sim, 2 * 9.81 / std::pow(2 * kPi * 50, 2), half_x, half_y);
  // Copies side by side touch where the tiles' walls were; a few untimed steps let those contacts settle in.
  sim.run(copies > 1 ? 200 : 1);  // the first step builds the lists; not timed, as the peers' setup is not
  const double box_area = 4 * half_x * half_y;
  const double phi_start = meanHeightFraction(sim, box_area);
  const long rebuilds_before = sim.stats().neighbor_rebuilds;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  sim.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // CPU time of all threads: on a loaded machine the wall time counts the waits for a core too.
  const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double bytes_per_cube = (residentBytes() - rss_before) / n;
  const double body_steps = double(n) * steps / wall;
  const int spheres = g_spheres_per_edge * g_spheres_per_edge * g_spheres_per_edge;
  long touching = 0;
  for (const ContactRecord& c : sim.contacts()) touching += c.body_j >= 0;
  std::printf("RESULT code=cubepack n=%d threads=%d steps=%ld wall_s=%.3f body_steps_per_s=%.4g sphere_steps_per_s=%.4g "
              "phi_start=%.4f phi_end=%.4f cpu_s=%.3f spheres=%d rebuilds=%ld candidates_per_cube=%.1f contacts_per_cube=%.2f "
              "bytes_per_cube=%.0f max_overlap_over_L=%.4f\n",
              n, threads, steps, wall, body_steps, spheres * body_steps, phi_start, meanHeightFraction(sim, box_area),
              cpu, spheres, sim.stats().neighbor_rebuilds - rebuilds_before, double(sim.stats().pair_count) / n,
              double(touching) / n, bytes_per_cube, sim.stats().max_overlap / kEdge);
  return 0;
}
