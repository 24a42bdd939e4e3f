// Shape instances: queries run in the shape's local frame and map back. A uniform scale keeps
// distances proportional (|s x| = s |x|), so a local signed distance times the scale is the world
// one and unit directions stay unit after the inverse rotation.

#include "spheremesh/shape_instance.h"

#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace spheremesh {

glm::vec3 toWorld(const Transform& t, glm::vec3 local) {
  return t.translation + t.rotation * (t.scale * local);
}

glm::vec3 toLocal(const Transform& t, glm::vec3 world) {
  return (glm::conjugate(t.rotation) * (world - t.translation)) / t.scale;
}

Transform operator*(const Transform& a, const Transform& b) {
  return {glm::normalize(a.rotation * b.rotation), toWorld(a, b.translation), a.scale * b.scale};
}

Transform inverse(const Transform& t) {
  const glm::quat r = glm::conjugate(t.rotation);
  return {r, -(r * t.translation) / t.scale, 1.0f / t.scale};
}

Aabb transformBox(const Transform& t, const Aabb& local) {
  if (local.empty()) return local;
  const glm::mat3 m = glm::mat3_cast(t.rotation) * t.scale;
  const glm::vec3 c = toWorld(t, local.center()), h = 0.5f * local.extent();
  glm::vec3 e;
  for (int i = 0; i < 3; ++i)
    e[i] = std::abs(m[0][i]) * h.x + std::abs(m[1][i]) * h.y + std::abs(m[2][i]) * h.z;
  return {c - e, c + e};
}

float signedDistance(const ShapeInstance& inst, glm::vec3 p) {
  assert(inst.shape);
  return inst.transform.scale * inst.shape->signedDistance(toLocal(inst.transform, p));
}

ShapeClosest closest(const ShapeInstance& inst, glm::vec3 p) {
  ShapeClosest c = inst.shape->closest(toLocal(inst.transform, p));
  c.distance *= inst.transform.scale;
  c.point = toWorld(inst.transform, c.point);
  c.normal = inst.transform.rotation * c.normal;
  return c;
}

bool contains(const ShapeInstance& inst, glm::vec3 p) {
  return inst.shape->contains(toLocal(inst.transform, p));
}

Aabb bounds(const ShapeInstance& inst) {
  return transformBox(inst.transform, inst.shape->bounds());
}

namespace {

// The ray in local space with a unit direction, so local distances are world ones / scale.
Ray localRay(const Transform& t, const Ray& ray) {
  const float len = glm::length(ray.direction);
  const glm::vec3 d = len > 0.0f ? ray.direction / len : glm::vec3(0.0f);
  return {toLocal(t, ray.origin), glm::conjugate(t.rotation) * d, ray.maxDistance / t.scale};
}

RayHit toWorldHit(const Transform& t, RayHit h) {
  h.distance *= t.scale;
  h.point = toWorld(t, h.point);
  h.normal = t.rotation * h.normal;
  return h;
}

}  // namespace

std::optional<RayHit> raycast(const ShapeInstance& inst, const Ray& ray) {
  std::optional<RayHit> h = raycast(*inst.shape, localRay(inst.transform, ray));
  if (h) *h = toWorldHit(inst.transform, *h);
  return h;
}

bool raycastAny(const ShapeInstance& inst, const Ray& ray) {
  return raycastAny(*inst.shape, localRay(inst.transform, ray));
}

size_t raycastAll(const ShapeInstance& inst, const Ray& ray, std::vector<RayHit>& out) {
  const size_t before = out.size();
  raycastAll(*inst.shape, localRay(inst.transform, ray), out);
  for (size_t i = before; i < out.size(); ++i) out[i] = toWorldHit(inst.transform, out[i]);
  return out.size() - before;
}

}  // namespace spheremesh
