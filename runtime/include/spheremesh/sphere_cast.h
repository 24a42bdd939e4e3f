#pragma once
/// @file sphere_cast.h
/// Exact sphere casts (sweeps): a sphere-mesh inflated by r (r added to every radius) is again a
/// sphere-mesh, and it is exactly the Minkowski sum of the solid with a ball of radius r (each
/// primitive is the convex hull of its corner spheres, and the hull of inflated spheres is the
/// inflated hull). So sweeping a ball of radius r against a shape is a ray cast against the
/// inflated shape, with the same closed forms.

#include <cstdint>
#include <limits>
#include <optional>

#include <glm/vec3.hpp>

#include "spheremesh/raycast.h"
#include "spheremesh/shape.h"
#include "spheremesh/shape_instance.h"

namespace spheremesh {

/// The shape whose solid is @p shape's grown by @p radius (>= 0; throws spheremesh::Error for a
/// negative or non-finite radius). Primitive indices match @p shape's.
Shape inflate(const Shape& shape, float radius);

/// Where a swept sphere first touches a shape.
struct SphereCastHit {
  float distance = 0.0f;               ///< How far the centre travelled along the unit direction.
  glm::vec3 center{0.0f};              ///< The sphere's centre at first touch.
  glm::vec3 point{0.0f};               ///< The touching point on the shape's surface.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Shape's outward unit normal at point.
  uint32_t primitive = kNoPrimitive;   ///< Index into the shape's primitives().
  bool initiallyOverlapping = false;   ///< The sphere overlapped at the start: distance is 0,
                                       ///< point and normal are those of the closest point.
};

/// Sweeps a ball of radius @p radius whose centre moves along @p ray against the shape that
/// @p inflated = inflate(shape, radius) was built from (pass the inflated one: it is built once
/// per radius and shared). Nothing when the sweep stays clear within maxDistance.
std::optional<SphereCastHit> sphereCast(const Shape& inflated, float radius, const Ray& ray);

/// sphereCast() against an instance in world space: @p inflated must be inflate(shape, radius /
/// inst.transform.scale) of the instance's shape (the local radius).
std::optional<SphereCastHit> sphereCast(const Shape& inflated, const Transform& placement,
                                        float radius, const Ray& ray);

}  // namespace spheremesh
