// Point-triangle distance (Ericson 5.1.5) against a dense-sampling oracle, and the triangle-mesh
// BVH against brute force over all triangles.
#include "spheremesh/triangle_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fp_traps.h"
#include "spheremesh/sampling.h"

namespace spheremesh {
namespace {

struct Tri {
  glm::vec3 a, b, c;
};

// Oracle: the minimum distance over a barycentric grid of the triangle plus a finer sampling
// of its edges. It is never below the true distance, and above it by at most the grid's
// spacing: every point of the triangle is within maxEdge / n of a grid point.
double oracleDistance(const glm::vec3& p, const Tri& t, int n, double& spacing) {
  const glm::dvec3 pd(p), a(t.a), b(t.b), c(t.c);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const glm::dvec3 q = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
      best = std::min(best, glm::length(pd - q));
    }
  const int m = 20 * n;
  const glm::dvec3 corners[3] = {a, b, c};
  for (int e = 0; e < 3; ++e)
    for (int k = 0; k <= m; ++k) {
      const glm::dvec3 q = glm::mix(corners[e], corners[(e + 1) % 3], double(k) / m);
      best = std::min(best, glm::length(pd - q));
    }
  const double maxEdge = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
  spacing = maxEdge / n;
  return best;
}

// A second exact method, independent of the Voronoi regions: the plane's foot point when it
// falls inside the triangle (same-side tests against each edge), else the nearest point of
// the three edges. Used to pin the exact distance tightly; the sampling oracle pins both.
double projectionOrEdgesDistance(const glm::vec3& p, const Tri& t) {
  const glm::dvec3 pd(p), a(t.a), b(t.b), c(t.c);
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double n2 = glm::dot(n, n);
  if (n2 > 0.0) {
    const glm::dvec3 f = pd - (glm::dot(n, pd - a) / n2) * n;
    if (glm::dot(n, glm::cross(b - a, f - a)) >= 0 && glm::dot(n, glm::cross(c - b, f - b)) >= 0 &&
        glm::dot(n, glm::cross(a - c, f - c)) >= 0)
      return glm::length(pd - f);
  }
  auto seg = [&](const glm::dvec3& u, const glm::dvec3& v) {
    const glm::dvec3 d = v - u;
    const double l2 = glm::dot(d, d);
    const double s = l2 > 0 ? std::clamp(glm::dot(pd - u, d) / l2, 0.0, 1.0) : 0.0;
    return glm::length(pd - (u + s * d));
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

glm::vec3 randomPoint(Rng& rng, float extent) {
  return {float((rng.uniform() * 2 - 1) * extent), float((rng.uniform() * 2 - 1) * extent),
          float((rng.uniform() * 2 - 1) * extent)};
}

// The exact distance lies within the oracle's spacing below the oracle, and the returned
// closest point is on the triangle and realises it.
void checkAgainstOracle(const glm::vec3& p, const Tri& t, const char* what) {
  double spacing = 0.0;
  const double oracle = oracleDistance(p, t, 120, spacing);
  const double exact = std::sqrt(double(pointTriangleDistanceSquared(p, t.a, t.b, t.c)));
  const double scale = 1e-5 * (1.0 + glm::length(p));
  EXPECT_LE(exact, oracle + scale) << what;
  EXPECT_GE(exact, oracle - spacing - scale) << what;
  EXPECT_NEAR(exact, projectionOrEdgesDistance(p, t), scale) << what;
  // The closest point is on the triangle and realises the distance.
  const glm::vec3 q = closestPointOnTriangle(p, t.a, t.b, t.c);
  EXPECT_NEAR(glm::length(p - q), exact, scale) << what;
  EXPECT_LE(std::sqrt(pointTriangleDistanceSquared(q, t.a, t.b, t.c)), scale) << what;
}

void runRandom(const char* what, uint64_t seed, Tri (*make)(Rng&)) {
  Rng rng(seed);
  for (int trial = 0; trial < 60; ++trial) {
    const Tri t = make(rng);
    for (int k = 0; k < 8; ++k) checkAgainstOracle(randomPoint(rng, 2.0f), t, what);
  }
}

TEST(PointTriangle, RandomTrianglesMatchOracle) {
  runRandom("random", 11, [](Rng& r) {
    return Tri{randomPoint(r, 1.0f), randomPoint(r, 1.0f), randomPoint(r, 1.0f)};
  });
}

TEST(PointTriangle, DegenerateCollinearMatchesOracle) {
  runRandom("collinear", 12, [](Rng& r) {
    const glm::vec3 a = randomPoint(r, 1.0f), b = randomPoint(r, 1.0f);
    // The third corner on the line, inside or outside the segment.
    const float t = float(r.uniform() * 3.0 - 1.0);
    return Tri{a, b, a + t * (b - a)};
  });
}

TEST(PointTriangle, DegenerateCoincidentCornersMatchOracle) {
  runRandom("two coincident", 13, [](Rng& r) {
    const glm::vec3 a = randomPoint(r, 1.0f), c = randomPoint(r, 1.0f);
    return Tri{a, a, c};
  });
  runRandom("three coincident", 14, [](Rng& r) {
    const glm::vec3 a = randomPoint(r, 1.0f);
    return Tri{a, a, a};
  });
}

TEST(PointTriangle, DegenerateNeedleMatchesOracle) {
  runRandom("needle", 15, [](Rng& r) {
    const glm::vec3 a = randomPoint(r, 1.0f), b = randomPoint(r, 1.0f);
    // Third corner a hair off the segment: a long thin sliver.
    const glm::vec3 off = 1e-4f * glm::normalize(randomPoint(r, 1.0f));
    return Tri{a, b, glm::mix(a, b, float(r.uniform())) + off};
  });
}

TEST(PointTriangle, FaceRegionIsPlaneDistance) {
  const glm::vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_FLOAT_EQ(pointTriangleDistanceSquared({0.2f, 0.3f, 0.5f}, a, b, c), 0.25f);
  EXPECT_FLOAT_EQ(pointTriangleDistanceSquared({0.2f, 0.3f, -2.0f}, a, b, c), 4.0f);
  const glm::vec3 q = closestPointOnTriangle({0.2f, 0.3f, 0.5f}, a, b, c);
  EXPECT_NEAR(q.x, 0.2f, 1e-7f);
  EXPECT_NEAR(q.y, 0.3f, 1e-7f);
  EXPECT_NEAR(q.z, 0.0f, 1e-7f);
}

TEST(PointTriangle, VertexAndEdgeRegions) {
  const glm::vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closestPointOnTriangle({-1, -1, 0}, a, b, c), a);
  EXPECT_EQ(closestPointOnTriangle({2, -0.5f, 1}, a, b, c), b);
  EXPECT_EQ(closestPointOnTriangle({-0.5f, 3, 0}, a, b, c), c);
  const glm::vec3 onAb = closestPointOnTriangle({0.5f, -1, 0}, a, b, c);
  EXPECT_NEAR(onAb.x, 0.5f, 1e-7f);
  EXPECT_NEAR(onAb.y, 0.0f, 1e-7f);
  const glm::vec3 onBc = closestPointOnTriangle({1, 1, 0}, a, b, c);
  EXPECT_NEAR(onBc.x, 0.5f, 1e-7f);
  EXPECT_NEAR(onBc.y, 0.5f, 1e-7f);
}

TEST(PointTriangle, PointOnTriangleHasZeroDistance) {
  const glm::vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(pointTriangleDistanceSquared(a, a, b, c), 0.0f);
  EXPECT_EQ(pointTriangleDistanceSquared({0.25f, 0.25f, 0}, a, b, c), 0.0f);
  EXPECT_EQ(pointTriangleDistanceSquared({0.5f, 0.5f, 0}, a, b, c), 0.0f);
}

TEST(Segment, DegenerateZeroLengthGivesEndpoint) {
  const glm::vec3 a(1, 2, 3);
  EXPECT_EQ(closestPointOnSegment({5, 5, 5}, a, a), a);
  EXPECT_EQ(closestPointOnSegment({-5, 0, 0}, {0, 0, 0}, {1, 0, 0}), glm::vec3(0, 0, 0));
  EXPECT_EQ(closestPointOnSegment({0.5f, 3, 0}, {0, 0, 0}, {1, 0, 0}), glm::vec3(0.5f, 0, 0));
}

// A soup of random triangles, some of them degenerate, and a few corners shared.
TriangleMesh randomSoup(uint64_t seed, int triangles) {
  Rng rng(seed);
  TriangleMesh m;
  for (int i = 0; i < triangles; ++i) {
    const glm::vec3 centre = randomPoint(rng, 3.0f);
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.push_back(centre + randomPoint(rng, 0.4f));
    m.positions.push_back(centre + randomPoint(rng, 0.4f));
    if (i % 7 == 3)  // Collinear.
      m.positions.push_back(glm::mix(m.positions[base], m.positions[base + 1], 0.3f));
    else if (i % 13 == 7)  // Needle.
      m.positions.push_back(glm::mix(m.positions[base], m.positions[base + 1], 0.6f) +
                            glm::vec3(1e-4f, -1e-4f, 0.0f));
    else if (i % 11 == 5)  // Coincident corners.
      m.positions.push_back(m.positions[base]);
    else
      m.positions.push_back(centre + randomPoint(rng, 0.4f));
    m.triangles.push_back({base, base + 1, base + 2});
    if (i > 0 && i % 5 == 0)  // A face over corners of earlier faces.
      m.triangles.push_back({base - 1, base, base + 2});
  }
  return m;
}

// Sizes 1 and 3 (degenerate trees: a root that is a leaf, a wide node with empty slots), 6 (one
// level of four children, some leaves) and 300 (deep), soups with degenerate triangles.
TEST(TriangleMeshDistance, MatchesBruteForceOverAllTriangles) {
  for (int size : {1, 3, 6, 300}) {
    const TriangleMesh mesh = randomSoup(21, size);
    const TriangleMeshDistance tmd(mesh);
    ASSERT_EQ(tmd.triangleCount(), mesh.triangles.size());
    Rng rng(22);
    for (int k = 0; k < (size < 300 ? 300 : 2000); ++k) {
      const glm::vec3 p = randomPoint(rng, 4.5f);
      float best2 = std::numeric_limits<float>::infinity();
      for (const glm::uvec3& t : mesh.triangles)
        best2 =
            std::min(best2, pointTriangleDistanceSquared(p, mesh.positions[t.x],
                                                         mesh.positions[t.y], mesh.positions[t.z]));
      const TriangleHit hit = tmd.nearest(p);
      ASSERT_LT(hit.triangle, mesh.triangles.size());
      // Well-shaped triangles are evaluated in float inside the BVH: equal up to rounding.
      const float tol = 2e-6f * (1.0f + glm::length(p));
      EXPECT_NEAR(hit.distance, std::sqrt(best2), tol) << k;
      // The reported triangle and point realise the distance.
      const glm::uvec3& t = mesh.triangles[hit.triangle];
      EXPECT_NEAR(std::sqrt(pointTriangleDistanceSquared(p, mesh.positions[t.x],
                                                         mesh.positions[t.y], mesh.positions[t.z])),
                  std::sqrt(best2), tol);
      EXPECT_NEAR(glm::length(hit.point - p), hit.distance, 1e-5f * (1 + hit.distance));
    }
  }
}

// A hint (the optimiser passes each moving sample's last answer) bounds the search from the
// start; the answer must be the unhinted one exactly (triangle, distance and point), whatever the
// hint. Oracle: the unhinted query. Hints: the answer for a point 1e-3 away (the intended use),
// a random triangle, a degenerate one (collinear: index 3), the answer itself, and none
// (UINT32_MAX, and an index past the end).
TEST(TriangleMeshDistance, HintedQueryGivesTheUnhintedAnswer) {
  const TriangleMesh mesh = randomSoup(25, 300);
  const TriangleMeshDistance tmd(mesh);
  const uint32_t count = uint32_t(tmd.triangleCount());
  Rng rng(26);
  for (int k = 0; k < 2000; ++k) {
    const glm::vec3 p = randomPoint(rng, 4.5f);
    const TriangleHit plain = tmd.nearest(p);
    const uint32_t random = uint32_t(rng.uniform() * double(count)) % count;
    for (uint32_t hint : {tmd.nearest(p + randomPoint(rng, 1e-3f)).triangle, random, 3u,
                          plain.triangle, UINT32_MAX, count + 5}) {
      const TriangleHit hinted = tmd.nearest(p, hint);
      ASSERT_EQ(hinted.triangle, plain.triangle) << k << " hint " << hint;
      ASSERT_EQ(hinted.distance, plain.distance) << k;
      ASSERT_EQ(hinted.point, plain.point) << k;
    }
  }
  // Degenerate: points on the mesh (distance 0, where the bound is 0: found in review, the hint
  // won over the first triangle met), at shared corners and edge midpoints of a grid of squares
  // in z = 0 (flat, axis-aligned boxes) and of the soup, with every triangle as the hint.
  TriangleMesh grid;
  for (int y = 0; y <= 3; ++y)
    for (int x = 0; x <= 3; ++x) grid.positions.push_back({float(x), float(y), 0.0f});
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < 3; ++x) {
      const uint32_t c = 4 * y + x;
      grid.triangles.push_back({c, c + 1, c + 5});
      grid.triangles.push_back({c, c + 5, c + 4});
    }
  for (const TriangleMesh* m : {static_cast<const TriangleMesh*>(&grid), &mesh}) {
    const TriangleMeshDistance on(*m);
    std::vector<glm::vec3> points = m->positions;
    for (const glm::uvec3& t : m->triangles)
      for (int k = 0; k < 3; ++k)
        points.push_back(0.5f * (m->positions[t[k]] + m->positions[t[(k + 1) % 3]]));
    for (const glm::vec3& p : points) {
      const TriangleHit plain = on.nearest(p);
      for (uint32_t hint = 0; hint < on.triangleCount(); hint += m == &grid ? 1 : 7) {
        const TriangleHit hinted = on.nearest(p, hint);
        ASSERT_EQ(hinted.triangle, plain.triangle) << "hint " << hint;
        ASSERT_EQ(hinted.distance, plain.distance);
      }
    }
  }
  // No faces, with a hint in range of nothing; non-finite points (infinite ones compute with
  // the traps on: a mesh small enough to leave empty slots in the root, hinted and not).
  EXPECT_EQ(TriangleMeshDistance{}.nearest({0, 0, 0}, 0).triangle, UINT32_MAX);
  const float inf = std::numeric_limits<float>::infinity();
  const TriangleMeshDistance small(randomSoup(27, 3));
  for (const glm::vec3 p : {glm::vec3(inf, 0, 0), glm::vec3(inf, -inf, 0), glm::vec3(0, 0, -inf)}) {
    EXPECT_EQ(small.nearest(p).triangle, UINT32_MAX);
    EXPECT_EQ(small.nearest(p, 0).triangle, UINT32_MAX);
    EXPECT_EQ(tmd.nearest(p, 0).triangle, UINT32_MAX);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  test_support::FpTrapsOff nanOnPurpose;  // a NaN query raises FE_INVALID by definition
  EXPECT_EQ(tmd.nearest({nan, 0, 0}, 0).triangle, UINT32_MAX);
}

TEST(TriangleMeshDistance, PointsOnTheMeshAreAtZero) {
  const TriangleMesh mesh = randomSoup(23, 50);
  const TriangleMeshDistance tmd(mesh);
  for (const glm::vec3& v : mesh.positions) EXPECT_EQ(tmd.distance(v), 0.0f);
}

TEST(TriangleMeshDistance, DegenerateEmptyMeshAnswersNoTriangle) {
  const TriangleMeshDistance empty;
  EXPECT_EQ(empty.nearest({0, 0, 0}).triangle, UINT32_MAX);
  EXPECT_TRUE(std::isinf(empty.distance({0, 0, 0})));
  const TriangleMeshDistance none{TriangleMesh{}};
  EXPECT_EQ(none.triangleCount(), 0u);
  EXPECT_TRUE(std::isinf(none.distance({1, 2, 3})));
}

TEST(TriangleMeshDistance, DegenerateNonFiniteQueryAnswersNoTriangle) {
  const TriangleMeshDistance tmd(randomSoup(24, 10));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  test_support::FpTrapsOff nanOnPurpose;  // a NaN query raises FE_INVALID by definition
  EXPECT_EQ(tmd.nearest({nan, 0, 0}).triangle, UINT32_MAX);
}

}  // namespace
}  // namespace spheremesh
