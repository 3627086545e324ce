#pragma once
// What a picture or a VTU file of a packing states about the instant it shows, besides the bodies.
#include <limits>
#include <string>

namespace cubepack::render {

struct PackingFrame {
  std::string name;                                            ///< the job's name
  double time = 0;                                             ///< simulated time (s)
  std::string phase;                                           ///< "pour", "vibrate", "relax", "done"
  double density = std::numeric_limits<double>::quiet_NaN();   ///< packing density of the sampling region (-); NaN: unknown
};

}  // namespace cubepack::render
