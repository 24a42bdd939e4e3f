#pragma once
/// @file shape_instance.h
/// A Shape placed in the world by a rigid transform and a uniform scale, so that many bodies
/// share one compiled shape: world = translation + rotation * (scale * local). Point queries and
/// ray casts in world space; distances scale by `scale`, normals rotate.

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/bvh.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape.h"

namespace spheremesh {

/// A rigid placement with uniform scale: x_world = translation + rotation * (scale * x_local).
struct Transform {
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  ///< Unit quaternion (w, x, y, z).
  glm::vec3 translation{0.0f};                 ///< World position of the local origin.
  float scale = 1.0f;                          ///< Uniform scale, > 0.
};

/// A placed shape. The shape is not owned and must outlive every instance that points at it.
struct ShapeInstance {
  const Shape* shape = nullptr;  ///< The shared compiled shape (not owned, not null for queries).
  Transform transform;           ///< Where it is.
};

/// @p local mapped to world space by @p t.
glm::vec3 toWorld(const Transform& t, glm::vec3 local);
/// @p world mapped to local space by the inverse of @p t.
glm::vec3 toLocal(const Transform& t, glm::vec3 world);
/// The composition a * b (first b, then a): toWorld(a * b, x) = toWorld(a, toWorld(b, x)).
Transform operator*(const Transform& a, const Transform& b);
/// The inverse placement: toWorld(inverse(t), toWorld(t, x)) = x.
Transform inverse(const Transform& t);
/// World box of the local box @p local under @p t (Arvo 1990: exact for the box's corners, so a
/// tight bound of the box, not of the solid inside it).
Aabb transformBox(const Transform& t, const Aabb& local);

/// World-space signed distance from @p p to the instance's solid (negative inside).
float signedDistance(const ShapeInstance& inst, glm::vec3 p);
/// World-space closest boundary point, outward normal and signed distance; primitive as local.
ShapeClosest closest(const ShapeInstance& inst, glm::vec3 p);
/// True when @p p is strictly inside the instance's solid.
bool contains(const ShapeInstance& inst, glm::vec3 p);
/// World box of the instance's solid (the shape's bounds transformed; see transformBox()).
Aabb bounds(const ShapeInstance& inst);

/// First hit of a world-space ray (see raycast(const Shape&, const Ray&)); distances, points and
/// normals in world space.
std::optional<RayHit> raycast(const ShapeInstance& inst, const Ray& ray);
/// Occlusion test of a world-space ray (see raycastAny(const Shape&, const Ray&)).
bool raycastAny(const ShapeInstance& inst, const Ray& ray);
/// All boundary crossings of a world-space ray, appended to @p out in world space.
size_t raycastAll(const ShapeInstance& inst, const Ray& ray, std::vector<RayHit>& out);

}  // namespace spheremesh
