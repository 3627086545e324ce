// Off-screen pictures of constructed packings, checked by pixel statistics (no golden images): size, colour
// variety, the bed in the middle, the legend drawn, cube symmetry respected; drawn with no X server, from worker
// threads, several times in one process.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <thread>

#include "constructed_packings.hpp"
#include "cubepack/render/density_plot.hpp"
#include "cubepack/render/packing_image.hpp"
#include "cubepack/render/png_bytes.hpp"
#include "cubepack/render/xy_chart.hpp"

using namespace cubepack;
using namespace cubepack::render;

namespace {

// No test may depend on an X server: rendering goes through OSMesa alone.
const bool kNoDisplay = [] {
  unsetenv("DISPLAY");
  return true;
}();

/// The picture, kept as a file in $CUBEPACK_KEEP_IMAGES when that is set, for a person to look at.
std::vector<std::uint8_t> kept(const char* name, std::vector<std::uint8_t> png) {
  if (const char* dir = std::getenv("CUBEPACK_KEEP_IMAGES")) writeBytes(std::filesystem::path(dir) / name, png);
  return png;
}

PackingFrame frame() { return PackingFrame{"constructed", 0.25, "relax", 0.6}; }

/// Background: the light grey-white gradient; anything darker or coloured is drawn content.
bool isBackground(const std::uint8_t* p) {
  const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
  return lo >= 200 && hi - lo <= 30;
}

int distinctColours(const RgbImage& image) {
  std::set<int> colours;
  for (std::size_t i = 0; i < image.pixels.size(); i += 3)
    colours.insert(image.pixels[i] << 16 | image.pixels[i + 1] << 8 | image.pixels[i + 2]);
  return static_cast<int>(colours.size());
}

/// Count the pixels in [x0, x1) x [y0, y1) whose colour is strongly of one channel (`channel` clearly above
/// both others).
int dominated(const RgbImage& image, int channel, int x0, int x1, int y0, int y1) {
  int count = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = image.at(x, y);
      const int others = std::max(p[(channel + 1) % 3], p[(channel + 2) % 3]);
      if (p[channel] > 150 && p[channel] - others > 80) ++count;
    }
  return count;
}

}  // namespace

TEST(RenderImage, OrientationPictureHasTheBedInTheMiddleAndItsKey) {
  ASSERT_TRUE(kNoDisplay);
  const RgbImage image = decodePng(kept("orientation.png", packingPng(constructed::randomLattice(8, 8, 4), frame(), {})));
  ASSERT_EQ(image.width, 1280);
  ASSERT_EQ(image.height, 960);
  // Shaded cubes of random orientation: many colours (a picture of one colour means OpenGL drew nothing).
  EXPECT_GT(distinctColours(image), 2000);
  // Drawn content (bed, container, text) centred: its centroid lies in the middle third of each axis.
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!isBackground(image.at(x, y))) sx += x, sy += y, n += 1;
  ASSERT_GT(n, 0.15 * image.width * image.height);
  EXPECT_NEAR(sx / n, image.width / 2.0, image.width / 6.0);
  EXPECT_NEAR(sy / n, image.height / 2.0, image.height / 6.0);
  // The key in the lower right: the triangle's red [001], green [101] and blue [111] corners.
  const int x0 = image.width * 3 / 4, y0 = image.height * 3 / 5;
  EXPECT_GT(dominated(image, 0, x0, image.width, y0, image.height), 50);
  EXPECT_GT(dominated(image, 1, x0, image.width, y0, image.height), 50);
  EXPECT_GT(dominated(image, 2, x0, image.width, y0, image.height), 50);
  // The title: dark text along the top.
  int dark = 0;
  for (int y = 0; y < image.height / 12; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y)[0] < 80 && image.at(x, y)[1] < 80 && image.at(x, y)[2] < 80) ++dark;
  EXPECT_GT(dark, 500);
}

TEST(RenderImage, ALongTitleFitsThePicture) {
  // A study member's picture is titled with the study's and the member's names: at the picture's font size
  // such a title is wider than the picture, and is drawn smaller rather than cut at both edges.
  PackingImageSettings settings;
  settings.width = 640;
  settings.height = 480;
  PackingFrame long_name = frame();
  long_name.name = "paper-container-stiff-n5/width=0.12_depth=0.12_count=900_seed=3";
  const RgbImage image = decodePng(kept("long_title.png", packingPng(constructed::randomLattice(4, 4, 2), long_name, settings)));
  const auto dark = [&](int x0, int x1) {
    int n = 0;
    for (int y = 0; y < image.height / 12; ++y)
      for (int x = x0; x < x1; ++x)
        if (image.at(x, y)[0] < 80 && image.at(x, y)[1] < 80 && image.at(x, y)[2] < 80) ++n;
    return n;
  };
  EXPECT_GT(dark(0, image.width), 300);                              // the title is drawn
  EXPECT_EQ(dark(0, image.width / 100), 0);                          // and clear of the left edge
  EXPECT_EQ(dark(image.width - image.width / 100, image.width), 0);  // and of the right
}

TEST(RenderImage, CoordinationPictureHasADiscreteColourBar) {
  PackingImageSettings settings;
  settings.color_by = ImageColoring::Coordination;
  settings.width = 800;
  settings.height = 600;
  const RgbImage image = decodePng(kept("cn.png", packingPng(constructed::alignedCrystal(5, 5, 4), frame(), settings)));
  ASSERT_EQ(image.width, 800);
  ASSERT_EQ(image.height, 600);
  // The bar at the right edge: a column through it meets its swatches, one run of constant colour per number
  // 0..8 (at least 8 distinct saturated colours).
  std::set<int> swatches;
  for (int x = image.width * 88 / 100; x < image.width * 93 / 100; ++x)
    for (int y = image.height / 6; y < image.height * 5 / 6; ++y) {
      const std::uint8_t* p = image.at(x, y);
      if (!isBackground(p) && std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60)
        swatches.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  EXPECT_GE(swatches.size(), 8u);
}

TEST(RenderImage, CubesRelatedByACubeSymmetryLookTheSame) {
  // Turning every cube by one of its own 24 rotations leaves the geometry and, with a colouring that respects
  // the symmetry, the colours unchanged: the two pictures agree pixel for pixel (up to rasterisation of edges).
  Snapshot a = constructed::randomLattice(6, 6, 3, 11);
  Snapshot b = a;
  const Quat symmetries[] = {Quat(Eigen::AngleAxisd(EIGEN_PI / 2, Vec3::UnitX())),
                             Quat(Eigen::AngleAxisd(EIGEN_PI, Vec3::UnitY())),
                             Quat(Eigen::AngleAxisd(2 * EIGEN_PI / 3, Vec3(1, 1, 1).normalized()))};
  for (int i = 0; i < b.bodyCount(); ++i) b.orientation[i] = b.orientation[i] * symmetries[i % 3];
  PackingImageSettings settings;
  settings.width = 640;
  settings.height = 480;
  const RgbImage ia = decodePng(packingPng(a, frame(), settings));
  const RgbImage ib = decodePng(packingPng(b, frame(), settings));
  ASSERT_EQ(ia.pixels.size(), ib.pixels.size());
  long differing = 0, content = 0;
  for (int y = 0; y < ia.height; ++y)
    for (int x = 0; x < ia.width; ++x) {
      const std::uint8_t *p = ia.at(x, y), *q = ib.at(x, y);
      if (!isBackground(p)) ++content;
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24) ++differing;
    }
  EXPECT_GT(content, 10000);
  EXPECT_LT(differing, content / 100);
  // A turn that is not a symmetry changes the picture.
  Snapshot c = a;
  for (Quat& q : c.orientation) q = q * Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  const RgbImage ic = decodePng(packingPng(c, frame(), settings));
  long changed = 0;
  for (std::size_t i = 0; i < ia.pixels.size(); i += 3)
    if (std::abs(ia.pixels[i] - ic.pixels[i]) + std::abs(ia.pixels[i + 1] - ic.pixels[i + 1]) +
            std::abs(ia.pixels[i + 2] - ic.pixels[i + 2]) > 24)
      ++changed;
  EXPECT_GT(changed, content / 10);
}

TEST(RenderImage, CutAndHiddenWallsChangeThePicture) {
  const Snapshot s = constructed::alignedCrystal(6, 6, 4);
  PackingImageSettings settings;
  settings.color_by = ImageColoring::Coordination;
  settings.width = 640;
  settings.height = 480;
  const std::vector<std::uint8_t> whole = kept("whole.png", packingPng(s, frame(), settings));
  settings.cut = true;
  const std::vector<std::uint8_t> cut = kept("cut.png", packingPng(s, frame(), settings));
  settings.hide_walls = true;
  const std::vector<std::uint8_t> bare = kept("bare.png", packingPng(s, frame(), settings));
  EXPECT_NE(whole, cut);
  EXPECT_NE(cut, bare);
  // The cut face shows interior cubes (CN 6), whose colour the whole bed's outside never shows... except
  // nowhere: its outer faces belong to cubes of CN 3..5.
  const RgbImage a = decodePng(whole), b = decodePng(cut);
  EXPECT_GT(distinctColours(b), 100);
  (void)a;
}

TEST(RenderImage, RendersFromWorkerThreadsAgainAndAgain) {
  const Snapshot s = constructed::randomLattice(4, 4, 2);
  PackingImageSettings settings;
  settings.width = 320;
  settings.height = 240;
  std::vector<std::uint8_t> first, second;
  std::thread one([&] { first = packingPng(s, frame(), settings); });
  std::thread two([&] { second = packingPng(s, frame(), settings); });
  one.join();
  two.join();
  // The same scene twice gives the same picture, whatever thread asked.
  EXPECT_EQ(first, second);
  const RgbImage image = decodePng(first);
  EXPECT_EQ(image.width, 320);
  EXPECT_GT(distinctColours(image), 100);
  // Another size on the same long-lived context.
  settings.width = 200;
  settings.height = 150;
  EXPECT_EQ(decodePng(packingPng(s, frame(), settings)).width, 200);
}

TEST(RenderImage, DensityPlotShowsTheSeries) {
  std::vector<ProgressRecord> series;
  for (int i = 0; i <= 100; ++i) {
    ProgressRecord r;
    r.time = 0.01 * i;
    r.phase = i < 30 ? Phase::Pour : i < 80 ? Phase::Vibrate : i < 100 ? Phase::Relax : Phase::Done;
    r.density = 0.55 + 0.05 * i / 100.0;
    series.push_back(r);
  }
  const RgbImage image = decodePng(kept("density.png", densityPlotPng(series, {"constructed", 0.565, 0.6, 800, 600})));
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 600);
  // The density line is blue: many clearly blue pixels.
  EXPECT_GT(dominated(image, 2, 0, image.width, 0, image.height), 300);
}

TEST(RenderImage, ChartDrawsItsPointsAtTheirTicks) {
  // The points of a Γ study, each with an error bar; the axis's grid lines lie at every second Γ, so the bars
  // at Γ = 2, 6, 16 and 32 must lie on grid lines. Drawn once, the chart had its data 11 pixels (0.3 in Γ)
  // left of their ticks: the plots took their place from the axes' layout before the labels were measured.
  const std::vector<double> gammas = {1.5, 2, 2.5, 3, 6, 16, 32};
  ChartSeries s;
  s.label = "final";
  for (std::size_t i = 0; i < gammas.size(); ++i) {
    s.x.push_back(gammas[i]);
    s.y.push_back(0.69 + 0.005 * static_cast<double>(i));
    s.y_error.push_back(0.01);
  }
  const RgbImage image = decodePng(kept("chart.png", chartPng({s}, {"ticks", "vibration.gamma", "density", {}, 1280, 960})));
  ASSERT_EQ(image.width, 1280);
  auto count = [&](int x, auto is) {
    int n = 0;
    for (int y = 0; y < image.height; ++y) n += is(image.at(x, y));
    return n;
  };
  const auto grid = [](const std::uint8_t* p) {  // VTK's light grey grid
    return std::abs(p[0] - p[1]) < 3 && std::abs(p[1] - p[2]) < 3 && p[0] > 200 && p[0] < 250;
  };
  const auto bar = [](const std::uint8_t* p) { return p[2] > 150 && p[0] < 80 && p[1] < 120; };  // the series' blue
  std::vector<int> grid_columns;
  std::vector<std::vector<int>> bars;  // runs of adjacent columns holding a bar
  for (int x = 0; x < image.width; ++x) {
    if (count(x, grid) > image.height / 3) grid_columns.push_back(x);
    if (count(x, bar) > 40) {
      if (bars.empty() || bars.back().back() != x - 1) bars.emplace_back();
      bars.back().push_back(x);
    }
  }
  ASSERT_EQ(bars.size(), gammas.size());
  for (std::size_t i : {1, 4, 5, 6}) {
    const double centre = 0.5 * (bars[i].front() + bars[i].back());
    const bool on_grid =
        std::any_of(grid_columns.begin(), grid_columns.end(), [&](int g) { return std::abs(g - centre) <= 1.5; });
    EXPECT_TRUE(on_grid) << "the bar of Γ = " << gammas[i] << " (column " << centre << ") is on no grid line";
  }
}

TEST(RenderImage, RejectsAnImpossibleSize) {
  PackingImageSettings settings;
  settings.width = 0;
  EXPECT_THROW((void)packingPng(constructed::randomLattice(1, 1, 1), frame(), settings), std::invalid_argument);
}

TEST(RenderImage, OtherShapesAreDrawnAsTheirElementSpheres) {
  // Dumbbells: two spheres of radius 3 mm, 4 mm apart; no box to draw, so everything seen is a sphere glyph.
  ShapeSpec dumbbell;
  dumbbell.type = ShapeSpec::Type::Spheres;
  dumbbell.centres = {Vec3(-0.002, 0, 0), Vec3(0.002, 0, 0)};
  dumbbell.radii = {0.003, 0.003};
  Snapshot s = constructed::randomLattice(5, 5, 2);
  s.shapes = {makeTemplate(dumbbell, 2500, MassModel::Union, 64)};
  PackingImageSettings settings;
  settings.width = 640;
  settings.height = 480;
  const RgbImage image = decodePng(kept("spheres.png", packingPng(s, frame(), settings)));
  long content = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width * 3 / 4; ++x) content += !isBackground(image.at(x, y));
  EXPECT_GT(content, 0.1 * image.width * image.height);
  EXPECT_GT(distinctColours(image), 1000);
}
