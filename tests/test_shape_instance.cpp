// Shape instances against an explicitly transformed sphere-mesh: moving every sphere centre by
// the placement and scaling every radius gives the same solid, compiled on its own, so every
// world-space query of the instance must agree with the plain query on that shape.

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/shape_instance.h"

namespace spheremesh {
namespace {

SphereMesh chain(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.05f, 0.3f);
  SphereMesh m;
  for (int i = 0; i < 12; ++i) m.spheres.push_back({{u(rng), u(rng), u(rng)}, r(rng)});
  for (uint32_t i = 0; i + 1 < 6; ++i) m.segments.push_back({i, i + 1});
  for (uint32_t i = 6; i + 2 < 12; i += 2) m.triangles.push_back({i, i + 1, i + 2});
  return m;
}

Transform randomTransform(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), s(0.3f, 3.0f);
  glm::quat q = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
  return {q, 5.0f * glm::vec3(u(rng), u(rng), u(rng)), s(rng)};
}

SphereMesh transformed(const SphereMesh& m, const Transform& t) {
  SphereMesh out = m;
  for (Sphere& s : out.spheres) s = {toWorld(t, s.center), s.radius * t.scale};
  return out;
}

TEST(Transform, InverseAndComposition) {
  std::mt19937 rng(1);
  for (int k = 0; k < 50; ++k) {
    Transform a = randomTransform(rng), b = randomTransform(rng);
    glm::vec3 x(0.3f, -0.7f, 1.1f);
    glm::vec3 y = toWorld(inverse(a), toWorld(a, x));
    EXPECT_LT(glm::length(y - x), 1e-4f);
    glm::vec3 ab = toWorld(a * b, x), seq = toWorld(a, toWorld(b, x));
    EXPECT_LT(glm::length(ab - seq), 1e-3f * (1.0f + glm::length(seq)));
  }
}

TEST(ShapeInstance, PointQueriesMatchTransformedShape) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    Shape local(chain(seed));
    Transform t = randomTransform(rng);
    Shape world(transformed(local.mesh(), t));
    ShapeInstance inst{&local, t};
    Aabb wb = world.bounds(), ib = bounds(inst);
    for (int i = 0; i < 3; ++i) {  // the instance box holds the solid's box
      EXPECT_LE(ib.min[i], wb.min[i] + 1e-4f);
      EXPECT_GE(ib.max[i], wb.max[i] - 1e-4f);
    }
    for (int k = 0; k < 200; ++k) {
      glm::vec3 p = toWorld(t, 1.5f * glm::vec3(u(rng), u(rng), u(rng)));
      const float tol = 2e-5f * (10.0f + 10.0f * t.scale);
      EXPECT_NEAR(signedDistance(inst, p), world.signedDistance(p), tol);
      ShapeClosest a = closest(inst, p), b = world.closest(p);
      EXPECT_NEAR(a.distance, b.distance, tol);
      if (std::abs(a.distance - b.distance) < tol && a.primitive == b.primitive) {
        EXPECT_LT(glm::length(a.point - b.point), 10 * tol);
        EXPECT_GT(glm::dot(a.normal, b.normal), 0.999f);
      }
      if (std::abs(b.distance) > tol) {
        EXPECT_EQ(contains(inst, p), world.contains(p));
      }
    }
  }
}

TEST(ShapeInstance, RaysMatchTransformedShape) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    Shape local(chain(seed));
    Transform t = randomTransform(rng);
    Shape world(transformed(local.mesh(), t));
    ShapeInstance inst{&local, t};
    for (int k = 0; k < 200; ++k) {
      glm::vec3 o = toWorld(t, 3.0f * glm::vec3(u(rng), u(rng), u(rng)));
      glm::vec3 target = toWorld(t, 0.7f * glm::vec3(u(rng), u(rng), u(rng)));
      Ray ray{o, 2.0f * (target - o), 4.0f * t.scale};
      auto a = raycast(inst, ray);
      auto b = raycast(world, ray);
      if (a && b) {
        EXPECT_NEAR(a->distance, b->distance, 1e-4f * (1.0f + b->distance));
        EXPECT_EQ(a->exit, b->exit);
        EXPECT_GT(glm::dot(a->normal, b->normal), 0.999f);
      } else if (a || b) {
        // Only a graze may differ: the hit point must be on the surface either way.
        const RayHit& h = a ? *a : *b;
        EXPECT_NEAR(world.signedDistance(h.point), 0.0f, 1e-3f);
        EXPECT_NEAR(std::abs(glm::dot(h.normal, glm::normalize(ray.direction))), 0.0f, 0.05f);
      }
      EXPECT_EQ(raycastAny(inst, ray), bool(a) || world.signedDistance(o) < 0.0f);
      std::vector<RayHit> all;
      raycastAll(inst, ray, all);
      if (!all.empty() && a) {
        EXPECT_NEAR(all[0].distance, a->distance, 1e-6f * (1.0f + a->distance));
      }
    }
  }
}

}  // namespace
}  // namespace spheremesh
