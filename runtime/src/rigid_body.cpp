// Rigid body construction: validation, mass properties and collision sampling.

#include "spheremesh/rigid_body.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "spheremesh/error.h"
#include "validation.h"

namespace spheremesh {

namespace {

using detail::finite;
using detail::finiteNonNegative;

Sphere lerp(const Sphere& a, const Sphere& b, float t) {
  return {a.center + t * (b.center - a.center), a.radius + t * (b.radius - a.radius)};
}

int intervals(float length, float minRadius, float spacing) {
  if (!(length > 0.0f)) return 1;
  float step = spacing * minRadius;
  if (!(step > 0.0f)) return 8;
  return std::clamp(int(std::ceil(length / step)), 1, 8);
}

}  // namespace

glm::vec3 RigidBody::worldToShape(glm::vec3 p) const {
  return glm::conjugate(orientation) * (p - position) + localCenter;
}

glm::mat3 RigidBody::inverseInertiaWorld() const {
  if (!movable()) return glm::mat3(0.0f);
  glm::mat3 r = glm::mat3_cast(orientation);
  return r * inverseInertiaLocal * glm::transpose(r);
}

Aabb RigidBody::worldBounds() const {
  glm::mat3 r = glm::mat3_cast(orientation);
  glm::vec3 c = position + r * boxCenter;
  glm::vec3 e(0.0f);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e[i] += std::abs(r[j][i]) * boxHalfExtent[j];
  return {c - e, c + e};
}

std::vector<Sphere> collisionSamples(const SphereMesh& mesh, float spacing, uint32_t* cornerCount) {
  std::vector<Sphere> out(mesh.spheres.begin(), mesh.spheres.end());
  if (cornerCount) *cornerCount = uint32_t(out.size());
  auto edge = [&](uint32_t a, uint32_t b, int n) {
    const Sphere &sa = mesh.spheres[a], &sb = mesh.spheres[b];
    for (int i = 1; i < n; ++i) out.push_back(lerp(sa, sb, float(i) / float(n)));
  };
  auto edgeIntervals = [&](uint32_t a, uint32_t b) {
    const Sphere &sa = mesh.spheres[a], &sb = mesh.spheres[b];
    return intervals(glm::length(sb.center - sa.center), std::min(sa.radius, sb.radius), spacing);
  };
  // Each edge once, in sorted order, so samples do not depend on element order beyond the mesh.
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const Segment& s : mesh.segments) edges.insert(std::minmax(s.a, s.b));
  for (const Triangle& t : mesh.triangles) {
    edges.insert(std::minmax(t.a, t.b));
    edges.insert(std::minmax(t.b, t.c));
    edges.insert(std::minmax(t.c, t.a));
  }
  for (auto [a, b] : edges)
    if (a != b) edge(a, b, edgeIntervals(a, b));
  for (const Triangle& t : mesh.triangles) {
    const Sphere &s0 = mesh.spheres[t.a], &s1 = mesh.spheres[t.b], &s2 = mesh.spheres[t.c];
    int n = std::max({edgeIntervals(t.a, t.b), edgeIntervals(t.b, t.c), edgeIntervals(t.c, t.a)});
    for (int i = 1; i < n; ++i)
      for (int j = 1; i + j < n; ++j) {
        float u = float(i) / float(n), v = float(j) / float(n), w = 1.0f - u - v;
        out.push_back({w * s0.center + u * s1.center + v * s2.center,
                       w * s0.radius + u * s1.radius + v * s2.radius});
      }
  }
  return out;
}

RigidBody makeRigidBody(const RigidBodyDef& def) {
  if (!def.shape) throw Error("body: no shape");
  if (!finite(def.position)) throw Error("body: position is not finite");
  glm::vec4 q(def.orientation.x, def.orientation.y, def.orientation.z, def.orientation.w);
  float qlen = glm::length(q);
  if (!std::isfinite(qlen) || qlen < 1e-6f) throw Error("body: orientation is not a rotation");
  if (!finite(def.linearVelocity) || !finite(def.angularVelocity))
    throw Error("body: velocity is not finite");
  if (!finiteNonNegative(def.staticFriction) || !finiteNonNegative(def.dynamicFriction))
    throw Error("body: friction must be finite and >= 0");
  if (!(def.restitution >= 0.0f && def.restitution <= 1.0f))
    throw Error("body: restitution must be in [0, 1]");
  if (!finiteNonNegative(def.rollingResistance))
    throw Error("body: rollingResistance must be finite and >= 0");
  if (!finiteNonNegative(def.linearDamping) || !finiteNonNegative(def.angularDamping))
    throw Error("body: damping must be finite and >= 0");
  if (!(def.sampleSpacing > 0.0f) || !std::isfinite(def.sampleSpacing))
    throw Error("body: sampleSpacing must be finite and > 0");

  RigidBody b;
  b.type = def.type;
  b.shape = def.shape;
  b.orientation = glm::normalize(def.orientation);
  b.staticFriction = def.staticFriction;
  b.dynamicFriction = def.dynamicFriction;
  b.restitution = def.restitution;
  b.rollingResistance = def.rollingResistance;
  b.linearDamping = def.linearDamping;
  b.angularDamping = def.angularDamping;
  b.allowSleep = def.allowSleep;
  b.userData = def.userData;
  if (def.type == RigidBodyType::Dynamic) {
    if (!(std::isfinite(def.density) && def.density > 0.0f))
      throw Error("body: a dynamic body needs a finite density > 0, got " +
                  std::to_string(def.density));
    MassProperties mp = def.massProperties
                            ? *def.massProperties
                            : computeMassProperties(*def.shape, def.density, def.massSettings);
    if (!(mp.mass > 0.0f) || !std::isfinite(mp.mass))
      throw Error("body: a dynamic body needs a mass > 0 (zero-volume shape?)");
    float det = glm::determinant(mp.inertia);
    if (!(det > 0.0f) || !std::isfinite(det))
      throw Error("body: the inertia tensor is not positive definite (degenerate shape?)");
    b.localCenter = mp.centerOfMass;
    b.mass = mp.mass;
    b.inverseMass = 1.0f / mp.mass;
    b.inertiaLocal = mp.inertia;
    b.inverseInertiaLocal = glm::inverse(mp.inertia);
    b.linearVelocity = def.linearVelocity;
    b.angularVelocity = def.angularVelocity;
  } else if (def.type == RigidBodyType::Kinematic) {
    b.localCenter = def.shape->bounds().center();
    b.linearVelocity = def.linearVelocity;
    b.angularVelocity = def.angularVelocity;
  } else {
    b.localCenter = def.shape->bounds().center();
  }
  b.position = def.position + b.orientation * b.localCenter;
  b.previousPosition = b.position;
  b.previousOrientation = b.orientation;

  b.samples = collisionSamples(def.shape->mesh(), def.sampleSpacing, &b.cornerCount);
  const std::vector<Primitive>& prims = def.shape->primitives();
  if (prims.size() <= RigidBody::kMaskedPrimitives) {
    for (const Sphere& s : b.samples) {
      uint8_t mask = 0;
      for (size_t p = 0; p < prims.size(); ++p) {
        const Sphere& bs = prims[p].boundingSphere;
        if (glm::length(s.center - bs.center) + s.radius <= bs.radius) mask |= uint8_t(1u << p);
      }
      // Rounding can leave a sample on a bounding sphere just outside it: then it is tested
      // against everything (the mask only ever removes what cannot touch).
      b.samplePrimitives.push_back(mask ? mask : uint8_t(0xff));
    }
  }
  for (Sphere& s : b.samples) s.center -= b.localCenter;
  Aabb box = def.shape->bounds();
  b.boxCenter = box.center() - b.localCenter;
  b.boxHalfExtent = 0.5f * box.extent();
  for (const Sphere& s : b.samples)
    b.boundingRadius = std::max(b.boundingRadius, glm::length(s.center) + s.radius);
  for (size_t first = 0; first < b.samples.size(); first += RigidBody::kSampleGroup) {
    size_t last = std::min(first + RigidBody::kSampleGroup, b.samples.size());
    Aabb box;
    for (size_t i = first; i < last; ++i) box.grow(b.samples[i].center);
    Sphere g{box.center(), 0.0f};
    for (size_t i = first; i < last; ++i)
      g.radius =
          std::max(g.radius, glm::length(b.samples[i].center - g.center) + b.samples[i].radius);
    b.sampleGroups.push_back(g);
    if (!b.samplePrimitives.empty()) {
      uint8_t mask = 0;
      for (size_t i = first; i < last; ++i) mask |= b.samplePrimitives[i];
      b.groupPrimitives.push_back(mask);
    }
  }
  return b;
}

}  // namespace spheremesh
