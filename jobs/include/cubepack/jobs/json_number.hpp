#pragma once
// JSON has no NaN or infinity: every document the program writes gives a non-finite number (an empty sampling
// region's density, a study quantity no member measured) as null.
#include <cmath>

#include <nlohmann/json.hpp>

namespace cubepack {

/// `x` as a JSON number, or null when it is not finite; Json is nlohmann::json or nlohmann::ordered_json.
template <class Json = nlohmann::json>
[[nodiscard]] Json jsonNumber(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}

}  // namespace cubepack
