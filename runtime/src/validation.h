#pragma once
// Private checks of user-given values shared by the runtime's constructors and setters (cloth.cpp,
// rigid_body.cpp, physics_world.cpp). Each tests finiteness first: an ordered comparison with NaN
// raises FE_INVALID, which the tests trap.

#include <cmath>

#include <glm/vec3.hpp>

namespace spheremesh::detail {

/// True when every component of @p v is finite.
inline bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// True for a finite @p v >= 0.
inline bool finiteNonNegative(float v) {
  return std::isfinite(v) && v >= 0.0f;
}

}  // namespace spheremesh::detail
