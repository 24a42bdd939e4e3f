// Sphere casts as ray casts against the inflated shape (see sphere_cast.h). The contact point on
// the original surface is the inflated hit point moved back by r along the normal: for a convex
// primitive P, the closest point of P to a point at distance r from it is that point minus r
// times the outward normal, and the inflated and original primitives share normals.

#include "spheremesh/sphere_cast.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {

Shape inflate(const Shape& shape, float radius) {
  if (!(radius >= 0.0f) || !std::isfinite(radius))
    throw Error("inflate: radius must be finite and >= 0");
  SphereMesh mesh = shape.mesh();
  for (Sphere& s : mesh.spheres) s.radius += radius;
  // The mesh is already canonical and containment is preserved by a common offset, so the
  // compiled primitives come out in the same order with the same reductions.
  return Shape(mesh);
}

std::optional<SphereCastHit> sphereCast(const Shape& inflated, float radius, const Ray& ray) {
  const float len = glm::length(ray.direction);
  if (!(len > 0.0f) || !std::isfinite(len)) return std::nullopt;
  std::optional<RayHit> h = raycast(inflated, ray);
  SphereCastHit out;
  if (h && h->exit) {  // the centre starts inside the inflated solid: overlapping already
    ShapeClosest c = inflated.closest(ray.origin);
    out.distance = 0.0f;
    out.center = ray.origin;
    out.normal = c.normal;
    out.point = c.point - radius * c.normal;
    out.primitive = c.primitive;
    out.initiallyOverlapping = true;
    return out;
  }
  if (!h) {
    // raycast() reports no exit beyond maxDistance; an origin inside still overlaps.
    if (inflated.signedDistance(ray.origin) >= 0.0f) return std::nullopt;
    ShapeClosest c = inflated.closest(ray.origin);
    out = {0.0f, ray.origin, c.point - radius * c.normal, c.normal, c.primitive, true};
    return out;
  }
  out.distance = h->distance;
  out.center = h->point;
  out.normal = h->normal;
  out.point = h->point - radius * h->normal;
  out.primitive = h->primitive;
  return out;
}

std::optional<SphereCastHit> sphereCast(const Shape& inflated, const Transform& placement,
                                        float radius, const Ray& ray) {
  const float len = glm::length(ray.direction);
  if (!(len > 0.0f) || !std::isfinite(len)) return std::nullopt;
  const glm::vec3 d = ray.direction / len;
  Ray local{toLocal(placement, ray.origin), glm::conjugate(placement.rotation) * d,
            ray.maxDistance / placement.scale};
  std::optional<SphereCastHit> h = sphereCast(inflated, radius / placement.scale, local);
  if (!h) return h;
  h->distance *= placement.scale;
  h->center = toWorld(placement, h->center);
  h->point = toWorld(placement, h->point);
  h->normal = placement.rotation * h->normal;
  return h;
}

}  // namespace spheremesh
