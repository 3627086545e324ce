// Time to draw packing.png (and write packing.vtu) of constructed packings of 2000 and 20 000 cubes at
// 1280 x 960: random orientations on a lattice, so every cube is seen and shaded. See bench/README.md.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "cubepack/render/packing_image.hpp"
#include "cubepack/render/vtu_file.hpp"
#include "cubepack/snapshot.hpp"

namespace {

using namespace cubepack;
using Clock = std::chrono::steady_clock;

/// n cubes of edge 10 mm on a lattice of spacing 1.8 a, about 4 times as wide as tall, random orientations.
Snapshot lattice(int n) {
  ShapeSpec spec;
  spec.type = ShapeSpec::Type::Cube;
  spec.sides = Vec3::Constant(0.01);
  spec.spheres_per_edge = 3;
  Snapshot s;
  s.shapes.push_back(makeTemplate(spec, 2500, MassModel::Solid));
  const int side = static_cast<int>(std::ceil(std::cbrt(16.0 * n)));
  const int layers = (n + side * side - 1) / (side * side);
  const double spacing = 0.018;
  std::mt19937 random(1);
  std::normal_distribution<double> normal;
  for (int b = 0; b < n; ++b) {
    const int i = b % side, j = (b / side) % side, k = b / (side * side);
    s.shape.push_back(0);
    s.position.push_back(Vec3((i - (side - 1) / 2.0) * spacing, (j - (side - 1) / 2.0) * spacing, 0.009 + k * spacing));
    s.orientation.push_back(Quat(normal(random), normal(random), normal(random), normal(random)).normalized());
    s.velocity.push_back(Vec3::Zero());
    s.angular_velocity.push_back(Vec3::Zero());
  }
  s.container.width = s.container.depth = side * spacing;
  (void)layers;
  return s;
}

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

}  // namespace

int main() {
  const render::PackingFrame frame{"render bench", 1.0, "done", 0.6};
  std::printf("cubes,first_png_s,png_s,vtu_s,png_bytes\n");
  for (int n : {2000, 20000}) {
    const Snapshot s = lattice(n);
    auto t = Clock::now();
    auto png = render::packingPng(s, frame);
    const double first = seconds(t);
    constexpr int kRepeats = 3;
    t = Clock::now();
    for (int r = 0; r < kRepeats; ++r) png = render::packingPng(s, frame);
    const double each = seconds(t) / kRepeats;
    const auto vtu = std::filesystem::temp_directory_path() / "cubepack_render_bench.vtu";
    t = Clock::now();
    render::writePackingVtu(vtu, s, frame);
    const double write = seconds(t);
    std::filesystem::remove(vtu);
    std::printf("%d,%.3f,%.3f,%.3f,%zu\n", n, first, each, write, png.size());
  }
  return 0;
}
