// Shape and BVH against brute force: on seeded random sphere-meshes, every BVH-accelerated query
// must equal the minimum (or the filter) over all primitives; boundary projection must land on
// the union's boundary with no primitive containing the result.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fp_traps.h"
#include "random_sphere_meshes.h"
#include "spheremesh/bvh.h"
#include "spheremesh/error.h"
#include "spheremesh/shape.h"

namespace spheremesh {
namespace {

using test_support::randomMesh;

std::vector<glm::vec3> probes(const Shape& shape, std::mt19937& rng, int count) {
  Aabb box = shape.bounds();
  glm::vec3 mid = box.center(), half = 0.5f * box.extent();
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<glm::vec3> points;
  for (int k = 0; k < count; ++k) {
    float spread = k % 3 == 0 ? 4.0f : (k % 3 == 1 ? 1.1f : 0.5f);
    points.push_back(mid + spread * half * glm::vec3(u(rng), u(rng), u(rng)));
  }
  // Points at sphere centres: inside (or on, for zero radii).
  for (const Sphere& s : shape.mesh().spheres) points.push_back(s.center);
  return points;
}

float bruteDistance(const Shape& shape, glm::vec3 p) {
  float best = INFINITY;
  for (const Primitive& prim : shape.primitives()) best = std::min(best, signedDistance(prim, p));
  return best;
}

// ---- BVH -------------------------------------------------------------------------------------

std::vector<Aabb> randomBoxes(std::mt19937& rng, int count) {
  std::uniform_real_distribution<float> u(-10.0f, 10.0f), e(0.0f, 2.0f);
  std::vector<Aabb> boxes;
  for (int i = 0; i < count; ++i) {
    glm::vec3 c(u(rng), u(rng), u(rng)), h(e(rng), e(rng), e(rng));
    boxes.push_back({c - h, c + h});
  }
  return boxes;
}

TEST(Bvh, PointAndBoxQueriesMatchBruteForce) {
  std::mt19937 rng(31);
  std::vector<Aabb> boxes = randomBoxes(rng, 500);
  boxes[17] = Aabb{};  // an empty box is never reported
  Bvh bvh = Bvh::build(boxes);
  EXPECT_EQ(bvh.items().size(), boxes.size() - 1);
  EXPECT_LE(bvh.depth(), uint32_t(Bvh::kMaxDepth));
  std::uniform_real_distribution<float> u(-12.0f, 12.0f);
  for (int q = 0; q < 300; ++q) {
    glm::vec3 p(u(rng), u(rng), u(rng));
    std::vector<uint32_t> got, want;
    bvh.queryPoint(p, [&](uint32_t i) { got.push_back(i); });
    for (uint32_t i = 0; i < boxes.size(); ++i)
      if (!boxes[i].empty() && boxes[i].contains(p)) want.push_back(i);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);

    Aabb query{p - glm::vec3(1.5f), p + glm::vec3(0.5f, 2.0f, 1.0f)};
    got.clear();
    want.clear();
    bvh.queryBox(query, [&](uint32_t i) { got.push_back(i); });
    for (uint32_t i = 0; i < boxes.size(); ++i)
      if (!boxes[i].empty() && boxes[i].overlaps(query)) want.push_back(i);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
  }
}

TEST(Bvh, NearestWithNegativeDistancesMatchesBruteForce) {
  // Items are balls inscribed in their boxes, so distances go negative inside: pruning by the
  // signed box distance must still find the minimum.
  std::mt19937 rng(32);
  std::vector<Aabb> boxes = randomBoxes(rng, 300);
  std::vector<Sphere> balls;
  for (const Aabb& b : boxes) {
    glm::vec3 e = b.extent();
    balls.push_back({b.center(), 0.5f * std::min({e.x, e.y, e.z})});
  }
  Bvh bvh = Bvh::build(boxes, {.maxLeafSize = 3});
  std::uniform_real_distribution<float> u(-14.0f, 14.0f);
  int inside = 0;
  for (int q = 0; q < 1000; ++q) {
    glm::vec3 p = q % 2 ? glm::vec3(u(rng), u(rng), u(rng)) : balls[q % balls.size()].center;
    auto dist = [&](uint32_t i) { return glm::length(p - balls[i].center) - balls[i].radius; };
    uint32_t item = 0;
    float got = bvh.nearest(
        p, [&](uint32_t i, float) { return dist(i); }, INFINITY, &item);
    float want = INFINITY;
    for (uint32_t i = 0; i < balls.size(); ++i) want = std::min(want, dist(i));
    EXPECT_EQ(got, want);
    EXPECT_EQ(dist(item), want);
    if (want < 0) ++inside;
  }
  EXPECT_GT(inside, 400);
}

TEST(Bvh, NearestRespectsLimitAndEmptyTree) {
  Bvh empty = Bvh::build({});
  uint32_t item = 0;
  EXPECT_EQ(empty.nearest(
                {0, 0, 0}, [](uint32_t, float) { return 0.0f; }, 5.0f, &item),
            5.0f);
  EXPECT_EQ(item, UINT32_MAX);
  std::vector<Aabb> one{{glm::vec3(10), glm::vec3(11)}};
  Bvh bvh = Bvh::build(one);
  EXPECT_EQ(bvh.nearest(
                {0, 0, 0}, [](uint32_t, float) { return 17.0f; }, 5.0f, &item),
            5.0f);
  EXPECT_EQ(item, UINT32_MAX);
}

TEST(Bvh, BuildIsDeterministic) {
  std::mt19937 rng(33);
  std::vector<Aabb> boxes = randomBoxes(rng, 200);
  Bvh a = Bvh::build(boxes), b = Bvh::build(boxes);
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  EXPECT_EQ(a.items(), b.items());
  for (size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].offset, b.nodes()[i].offset);
    EXPECT_EQ(a.nodes()[i].count, b.nodes()[i].count);
  }
}

TEST(Bvh, IdenticalBoxesKeepTheDepthBounded) {
  std::vector<Aabb> boxes(20000, Aabb{glm::vec3(0), glm::vec3(1)});
  Bvh bvh = Bvh::build(boxes, {.maxLeafSize = 1});
  EXPECT_LE(bvh.depth(), uint32_t(Bvh::kMaxDepth));
  size_t count = 0;
  bvh.queryPoint({0.5f, 0.5f, 0.5f}, [&](uint32_t) { ++count; });
  EXPECT_EQ(count, boxes.size());
}

TEST(Bvh, SignedBoxDistance) {
  Aabb b{{0, 0, 0}, {2, 4, 6}};
  EXPECT_FLOAT_EQ(signedDistance(b, {1, 1, 1}), -1.0f);
  EXPECT_FLOAT_EQ(signedDistance(b, {-3, 8, 3}), 5.0f);
  EXPECT_FLOAT_EQ(distanceSquared(b, {-3, 8, 3}), 25.0f);
  EXPECT_FLOAT_EQ(signedDistance(b, {1, 2, 6}), 0.0f);
}

// ---- Shape -----------------------------------------------------------------------------------

TEST(Shape, PrimitivesFollowTheCanonicalMesh) {
  SphereMesh mesh;
  mesh.spheres = {{{0, 0, 0}, 0.1f},
                  {{1, 0, 0}, 0.1f},
                  {{0, 1, 0}, 0.1f},
                  {{5, 5, 5}, 0.3f},
                  {{3, 0, 0}, 0.2f}};
  mesh.triangles = {{0, 1, 2}};
  mesh.segments = {{1, 0}, {1, 4}};  // (1, 0) is a side of the triangle: dropped
  Shape shape(mesh);
  ASSERT_EQ(shape.primitives().size(), 3u);
  EXPECT_EQ(shape.source(0).element, PrimitiveKind::Sphere);
  EXPECT_EQ(shape.source(0).index, 3u);
  EXPECT_EQ(shape.source(1).element, PrimitiveKind::RoundCone);
  EXPECT_EQ(shape.source(2).element, PrimitiveKind::Wedge);
  EXPECT_EQ(shape.primitives()[2].kind, PrimitiveKind::Wedge);
  EXPECT_NEAR(shape.signedDistance({5, 5, 6}), 0.7f, 1e-6f);
  // The exact round-cone distance (the shortcut t = x / L would give 1 - 0.15).
  EXPECT_NEAR(shape.signedDistance({2, 0, 1}), 0.848749f, 1e-5f);
  Aabb box = shape.bounds();
  EXPECT_EQ(box.min, glm::vec3(-0.1f, -0.2f, -0.2f));
  EXPECT_EQ(box.max, glm::vec3(5.3f, 5.3f, 5.3f));
}

TEST(Shape, InvalidOrEmptyMeshThrows) {
  EXPECT_THROW(Shape(SphereMesh{}), Error);
  SphereMesh bad;
  bad.spheres = {{{0, 0, 0}, -1.0f}};
  EXPECT_THROW(Shape{bad}, Error);
  SphereMesh outOfRange;
  outOfRange.spheres = {{{0, 0, 0}, 1.0f}};
  outOfRange.segments = {{0, 3}};
  EXPECT_THROW(Shape{outOfRange}, Error);
}

TEST(Shape, RandomMeshesMatchBruteForce) {
  for (uint32_t run = 0; run < 24; ++run) {
    // Each mesh twice: the BVH alone, then with the candidate grid.
    const uint32_t seed = run / 2 + 1;
    Shape shape(randomMesh(seed), {.candidateGrid = run % 2 == 1});
    std::mt19937 rng(seed * 77);
    std::vector<glm::vec3> points = probes(shape, rng, 400);
    std::vector<float> batch(points.size());
    shape.signedDistances(points, batch);
    int inside = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      glm::vec3 p = points[k];
      float want = bruteDistance(shape, p);
      // Equal up to float rounding (4 ulps): pruning bounds are rounded too.
      EXPECT_FLOAT_EQ(shape.signedDistance(p), want) << "seed " << seed << " point " << k;
      EXPECT_FLOAT_EQ(batch[k], want);
      ShapeClosest c = shape.closest(p);
      EXPECT_FLOAT_EQ(c.distance, want);
      EXPECT_FLOAT_EQ(signedDistance(shape.primitives()[c.primitive], p), want);
      EXPECT_NEAR(glm::length(c.normal), 1.0f, 1e-5f);
      EXPECT_LT(glm::length((p - c.point) - c.distance * c.normal), 1e-4f);
      bool brute = false;
      for (const Primitive& prim : shape.primitives()) brute = brute || contains(prim, p);
      EXPECT_EQ(shape.contains(p), brute);
      if (std::abs(want) > 1e-6f) {
        EXPECT_EQ(shape.contains(p), want < 0.0f);
      }
      inside += want < 0.0f;
    }
    EXPECT_GT(inside, 30) << "seed " << seed;
  }
}

// Small shapes answer near points from a candidate grid, the rest through the BVH: points spread
// densely over and just past the grid (bounds grown by a tenth of their diagonal), points on the
// boundary (closest points, where the answer is about 0 and any pruning slip shows) and points
// at sphere centres must all give the brute-force minimum.
void expectDenseMatch(const Shape& shape, uint32_t seed, int count) {
  std::mt19937 rng(seed);
  Aabb box = shape.bounds();
  glm::vec3 grow(0.12f * glm::length(box.extent()));
  std::uniform_real_distribution<float> x(box.min.x - grow.x, box.max.x + grow.x),
      y(box.min.y - grow.y, box.max.y + grow.y), z(box.min.z - grow.z, box.max.z + grow.z);
  std::vector<glm::vec3> points;
  for (int k = 0; k < count; ++k) points.push_back({x(rng), y(rng), z(rng)});
  for (int k = 0; k < count / 4; ++k) points.push_back(shape.closest(points[k]).point);
  for (const Sphere& s : shape.mesh().spheres) points.push_back(s.center);
  int inside = 0, boundary = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    glm::vec3 p = points[k];
    float want = bruteDistance(shape, p);
    EXPECT_FLOAT_EQ(shape.signedDistance(p), want) << "seed " << seed << " point " << k;
    ShapeClosest c = shape.closest(p);
    EXPECT_FLOAT_EQ(c.distance, want) << "seed " << seed << " point " << k;
    EXPECT_FLOAT_EQ(signedDistance(shape.primitives()[c.primitive], p), want);
    inside += want < 0.0f;
    boundary += std::abs(want) <= shape.boundaryTolerance();
  }
  EXPECT_GT(inside, 0) << "seed " << seed;
  EXPECT_GE(boundary, count / 8) << "seed " << seed;
}

TEST(Shape, SmallShapesMatchBruteForceDensely) {
  for (uint32_t seed = 101; seed <= 108; ++seed)
    expectDenseMatch(Shape(randomMesh(seed)), seed, 3000);
}

TEST(Shape, LargeShapesMatchBruteForce) {
  // Over 256 primitives: the BVH alone.
  Shape shape(randomMesh(7, 600), {.candidateGrid = true});
  ASSERT_GT(shape.primitives().size(), 256u);
  EXPECT_FALSE(shape.hasCandidateGrid());
  expectDenseMatch(shape, 7, 1500);
}

TEST(Shape, FlatFarAndTinyShapesMatchBruteForce) {
  // A flat sheet (the grid is one cell thick), a shape far from the origin (the slack grows with
  // the coordinates' scale) and a tiny one.
  SphereMesh flat;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) flat.spheres.push_back({{float(i), float(j), 0.0f}, 0.05f});
  for (uint32_t i = 0; i < 2; ++i)
    for (uint32_t j = 0; j < 2; ++j) {
      uint32_t a = 3 * i + j;
      flat.triangles.push_back({a, a + 3, a + 4});
      flat.triangles.push_back({a, a + 4, a + 1});
    }
  expectDenseMatch(Shape(flat, {.candidateGrid = true}), 201, 2000);
  SphereMesh far = randomMesh(202);
  for (Sphere& s : far.spheres) s.center += glm::vec3(1000.0f, -2000.0f, 500.0f);
  expectDenseMatch(Shape(far, {.candidateGrid = true}), 202, 1000);
  SphereMesh tiny = randomMesh(203);
  for (Sphere& s : tiny.spheres) s = {1e-4f * s.center, 1e-4f * s.radius};
  expectDenseMatch(Shape(tiny, {.candidateGrid = true}), 203, 1000);
}

TEST(Shape, PointShapeAndNanQueries) {
  SphereMesh point;
  point.spheres = {{{1, 2, 3}, 0.0f}};
  Shape shape(point, {.candidateGrid = true});
  EXPECT_FLOAT_EQ(shape.signedDistance({1, 2, 4}), 1.0f);
  EXPECT_EQ(shape.signedDistance({1, 2, 3}), 0.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Shape small(randomMesh(9), {.candidateGrid = true});
  test_support::FpTrapsOff nanOnPurpose;  // a NaN query raises FE_INVALID by definition
  EXPECT_FALSE(std::isfinite(small.signedDistance({nan, 0, 0})));
  EXPECT_FALSE(std::isfinite(small.closest({0, nan, 0}).distance));
}

void expectOnBoundary(const Shape& shape, glm::vec3 q, const char* what) {
  float tol = shape.boundaryTolerance();
  EXPECT_NEAR(shape.signedDistance(q), 0.0f, tol) << what;
  for (const Primitive& prim : shape.primitives())
    EXPECT_GE(signedDistance(prim, q), -tol) << what << ": a primitive still contains the point";
}

TEST(Shape, ProjectToBoundaryFromOutsideIsTheClosestPoint) {
  Shape shape(randomMesh(5));
  std::mt19937 rng(55);
  for (glm::vec3 p : probes(shape, rng, 300)) {
    float d = shape.signedDistance(p);
    if (d <= 0.0f) continue;
    glm::vec3 q = shape.projectToBoundary(p);
    expectOnBoundary(shape, q, "outside");
    EXPECT_NEAR(glm::length(p - q), d, 1e-5f);
  }
}

TEST(Shape, ProjectToBoundaryFromInsideLeavesEveryPrimitive) {
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    Shape shape(randomMesh(seed));
    std::mt19937 rng(seed * 91);
    int inside = 0;
    for (glm::vec3 p : probes(shape, rng, 300)) {
      if (!shape.contains(p)) continue;
      ++inside;
      glm::vec3 q = shape.projectToBoundary(p);
      expectOnBoundary(shape, q, "inside");
    }
    EXPECT_GT(inside, 30);
  }
}

TEST(Shape, ProjectToBoundaryFromDeepInsideOverlaps) {
  // A chain of heavily overlapping capsules: a point on the common axis is inside several.
  SphereMesh mesh;
  for (int i = 0; i < 8; ++i) mesh.spheres.push_back({{0.2f * i, 0, 0}, 0.5f});
  for (uint32_t i = 0; i + 1 < 8; ++i) mesh.segments.push_back({i, i + 1});
  for (uint32_t i = 0; i + 2 < 8; ++i) mesh.segments.push_back({i, i + 2});
  Shape shape(mesh);
  for (float x : {0.0f, 0.3f, 0.7f, 1.4f}) {
    glm::vec3 q = shape.projectToBoundary({x, 0, 0});
    expectOnBoundary(shape, q, "deep");
    EXPECT_NEAR(std::hypot(q.y, q.z), 0.5f, 1e-4f);
  }
}

TEST(Shape, PointOnTheBoundaryStays) {
  SphereMesh mesh;
  mesh.spheres = {{{0, 0, 0}, 0.5f}, {{1, 0, 0}, 0.5f}};
  mesh.segments = {{0, 1}};
  Shape shape(mesh);
  glm::vec3 q = shape.projectToBoundary({0.5f, 0.5f, 0});
  EXPECT_LT(glm::length(q - glm::vec3(0.5f, 0.5f, 0)), 1e-6f);
}

}  // namespace
}  // namespace spheremesh
