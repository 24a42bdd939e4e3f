#pragma once
/// @file picking.h
/// Which sphere is under the cursor: a CPU ray cast against the spheres of S (for the editor).

#include <cstdint>
#include <optional>
#include <span>

#include <glm/vec3.hpp>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/viewer/camera.h"

namespace spheremesh::viewer {

/// The nearest sphere a ray hits.
struct PickHit {
  uint32_t index = 0;     ///< Index of the sphere in the span given.
  float distance = 0.0f;  ///< Ray parameter of the hit (world units along the ray).
  glm::vec3 point{0.0f};  ///< Hit point on the sphere, world space.
};

/// The sphere of @p spheres that @p ray enters first (ties: the lower index), or nothing. A
/// sphere containing the ray's origin is skipped, as the renderer draws nothing for it.
std::optional<PickHit> pickSphere(std::span<const Sphere> spheres, const Ray& ray);

}  // namespace spheremesh::viewer
