#pragma once
// Bed height (docs/physics.md §6, used by the sampling region and the whole-bed density): the mean over a grid of
// x-y columns of the highest point of particle material in each column, measured from the floor.
#include "cubepack/snapshot.hpp"

namespace cubepack::analysis {

struct BedHeightSettings {
  double column_width = 1;     ///< target column width, in units of the length a (-); fitted to tile the section
  int probes_per_column = 4;   ///< vertical probe lines per column along x and along y (-)
};

struct BedHeight {
  double height = 0;         ///< mean over columns of the column top above the floor (m)
  double max_height = 0;     ///< highest column top above the floor (m)
  int columns = 0;           ///< columns averaged (-)
  int empty_columns = 0;     ///< columns no probe line of which meets a particle; they count as 0 (-)
  double column_width_x = 0; ///< column width in x (m)
  double column_width_y = 0; ///< column width in y (m)
};

/// Columns tile the section's bounding rectangle; a column is averaged when at least one of its probe lines lies
/// in the section. Its top is the highest point of any particle's true solid (a cube's highest corner region)
/// on its probe lines inside the section, minus the floor height; 0 when they meet nothing. `a` is the length
/// scale (m).
[[nodiscard]] BedHeight bedHeight(const Snapshot& snapshot, double a, const BedHeightSettings& settings = {},
                                  int threads = 0);

}  // namespace cubepack::analysis
