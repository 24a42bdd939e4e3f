// Sphere casts against a marching oracle: the swept ball first touches the solid where the
// centre's exact signed distance to the shape falls to the radius; sphere tracing on
// sd(centre) - r never overshoots it.

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "spheremesh/error.h"
#include "spheremesh/sphere_cast.h"

namespace spheremesh {
namespace {

SphereMesh testMesh() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.3f},
               {{1, 0, 0}, 0.2f},
               {{1, 1, 0}, 0.25f},
               {{0, 1, 0.2f}, 0.1f},
               {{-1, -1, 0}, 0.4f}};
  m.segments = {{0, 1}};
  m.triangles = {{1, 2, 3}};
  return m;
}

TEST(SphereCast, InflateKeepsPrimitiveOrderAndAddsRadius) {
  Shape s(testMesh());
  Shape big = inflate(s, 0.1f);
  ASSERT_EQ(big.primitives().size(), s.primitives().size());
  for (size_t i = 0; i < s.primitives().size(); ++i)
    EXPECT_EQ(big.primitives()[i].kind, s.primitives()[i].kind);
  for (glm::vec3 p : {glm::vec3(3, 0, 0), glm::vec3(0.5f, 0.5f, 2), glm::vec3(-2, -2, 1)})
    EXPECT_NEAR(big.signedDistance(p), s.signedDistance(p) - 0.1f, 1e-5f);
  EXPECT_THROW(inflate(s, -1.0f), Error);
}

TEST(SphereCast, MatchesMarchingOracle) {
  Shape s(testMesh());
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0;
  for (float radius : {0.0f, 0.05f, 0.2f}) {
    Shape inflated = inflate(s, radius);
    for (int k = 0; k < 300; ++k) {
      glm::vec3 o = 3.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
      glm::vec3 d = glm::normalize(0.8f * glm::vec3(u(rng), u(rng), u(rng)) - o);
      Ray ray{o, d, 6.0f};
      float t = 0.0f, want = INFINITY, minGap = INFINITY;
      for (int i = 0; i < 100000 && t <= 6.0f; ++i) {
        float gap = s.signedDistance(o + t * d) - radius;
        minGap = std::min(minGap, gap);
        if (gap < 1e-6f) {
          want = t;
          break;
        }
        t += std::max(gap, 1e-6f);
      }
      auto h = sphereCast(inflated, radius, ray);
      if (std::isfinite(want)) {
        ASSERT_TRUE(h) << radius << " " << k;
        EXPECT_NEAR(h->distance, want, 2e-4f);
        EXPECT_FALSE(h->initiallyOverlapping);
        EXPECT_NEAR(glm::length(h->center - h->point), radius, 1e-4f);
        EXPECT_NEAR(s.signedDistance(h->point), 0.0f, 1e-4f);
        ++hits;
      } else if (minGap > 1e-3f) {
        EXPECT_FALSE(h) << radius << " " << k;
      }
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(SphereCast, StartingOverlappedReportsZero) {
  Shape s(testMesh());
  Shape inflated = inflate(s, 0.2f);
  auto h = sphereCast(inflated, 0.2f, {{0.45f, 0, 0.35f}, {0, 0, 1}, 1.0f});
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->initiallyOverlapping);
  EXPECT_EQ(h->distance, 0.0f);
  // Overlapping with the exit beyond maxDistance still reports the overlap.
  auto deep = sphereCast(inflated, 0.2f, {{0.5f, 0, 0}, {0, 0, 1}, 0.01f});
  ASSERT_TRUE(deep);
  EXPECT_TRUE(deep->initiallyOverlapping);
  EXPECT_FALSE(sphereCast(inflated, 0.2f, {{5, 5, 5}, {0, 0, 0}}));  // zero direction
}

TEST(SphereCast, PlacedInstanceScalesTheRadius) {
  Shape s(testMesh());
  Transform t{glm::angleAxis(0.7f, glm::vec3(0, 0, 1)), {10, 0, 0}, 2.0f};
  const float radius = 0.4f;  // world; local 0.2
  Shape inflated = inflate(s, radius / t.scale);
  glm::vec3 start = toWorld(t, {0, 0, 3});
  auto h = sphereCast(inflated, t, radius, {start, t.rotation * glm::vec3(0, 0, -1), 10.0f});
  ASSERT_TRUE(h);
  // Locally the sphere (0, 0, 0) r 0.3 is met by a 0.2 ball at centre z = 0.5: 2.5 local, 5 world.
  EXPECT_NEAR(h->distance, 5.0f, 1e-4f);
  EXPECT_NEAR(glm::length(h->center - h->point), radius, 1e-4f);
}

}  // namespace
}  // namespace spheremesh
