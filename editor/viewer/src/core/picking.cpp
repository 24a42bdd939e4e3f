#include "spheremesh/viewer/picking.h"

#include <glm/geometric.hpp>

#include "spheremesh/viewer/impostor.h"

namespace spheremesh::viewer {

std::optional<PickHit> pickSphere(std::span<const Sphere> spheres, const Ray& ray) {
  std::optional<PickHit> best;
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    glm::vec3 oc = ray.origin - s.center;
    if (glm::dot(oc, oc) <= s.radius * s.radius) continue;
    std::optional<float> t = raySphere(ray.origin, ray.direction, s.center, s.radius);
    if (t && (!best || *t < best->distance))
      best = PickHit{uint32_t(i), *t, ray.origin + *t * ray.direction};
  }
  return best;
}

}  // namespace spheremesh::viewer
