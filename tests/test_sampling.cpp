// Area-uniform sampling of triangle meshes and of sphere-mesh boundaries: uniformity (counts
// against areas), determinism, points on the boundary, and boundary areas against closed forms.
#include "spheremesh/sampling.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "spheremesh/triangle_distance.h"

namespace spheremesh {
namespace {

constexpr double kPi = std::numbers::pi;

// Pearson's statistic for observed counts against expected probabilities.
double chiSquare(const std::vector<size_t>& observed, const std::vector<double>& probability) {
  size_t n = 0;
  for (size_t o : observed) n += o;
  double chi = 0.0;
  for (size_t i = 0; i < observed.size(); ++i) {
    const double e = probability[i] * double(n);
    chi += (double(observed[i]) - e) * (double(observed[i]) - e) / e;
  }
  return chi;
}

TEST(Rng, SameSeedSameStreamAndUniformInUnitInterval) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    differs |= x != c.next();
  }
  EXPECT_TRUE(differs);
  Rng u(0);  // Seed 0 is as good as any (splitmix64 spreads it).
  for (int i = 0; i < 100000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
}

// Two triangles of areas 1 and 3 in different planes.
TriangleMesh areaOneAndThree() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 5}, {3, 0, 5}, {0, 0, 7}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};  // Areas 1 and 3 (3 x 2 / 2).
  return m;
}

TEST(SampleTriangleMesh, UniformByAreaOneToThree) {
  const TriangleMesh m = areaOneAndThree();
  const auto pts = sampleTriangleMesh(m, 40000, 7);
  ASSERT_EQ(pts.size(), 40000u);
  std::vector<size_t> counts(2, 0);
  for (const SurfacePoint& s : pts) ++counts.at(s.element);
  // One degree of freedom: 15 is beyond the 99.99th percentile.
  EXPECT_LT(chiSquare(counts, {0.25, 0.75}), 15.0) << counts[0] << " " << counts[1];
}

TEST(SampleTriangleMesh, PointsLieOnTheirFaceWithItsNormal) {
  const TriangleMesh m = areaOneAndThree();
  for (const SurfacePoint& s : sampleTriangleMesh(m, 2000, 8)) {
    const glm::uvec3& t = m.triangles[s.element];
    EXPECT_LT(pointTriangleDistanceSquared(s.position, m.positions[t.x], m.positions[t.y],
                                           m.positions[t.z]),
              1e-12f);
    const glm::vec3 n = glm::normalize(
        glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
    EXPECT_NEAR(glm::dot(s.normal, n), 1.0f, 1e-6f);
  }
}

TEST(SampleTriangleMesh, UniformInsideATriangle) {
  // The four midpoint sub-triangles have equal areas, so each gets a quarter of the samples.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {4, 0, 0}, {1, 3, 0}};
  m.triangles = {{0, 1, 2}};
  std::vector<size_t> counts(4, 0);
  for (const SurfacePoint& s : sampleTriangleMesh(m, 40000, 9)) {
    // Barycentrics of the planar point.
    const glm::vec2 p(s.position), a(0, 0), b(4, 0), c(1, 3);
    const float det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    const float v = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
    const float w = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
    const float u = 1 - v - w;
    const int region = u > 0.5f ? 0 : v > 0.5f ? 1 : w > 0.5f ? 2 : 3;
    ++counts[region];
  }
  EXPECT_LT(chiSquare(counts, {0.25, 0.25, 0.25, 0.25}), 22.0);  // 3 dof, p ~ 1e-4.
}

TEST(SampleTriangleMesh, DeterministicForASeed) {
  const TriangleMesh m = areaOneAndThree();
  const auto a = sampleTriangleMesh(m, 500, 3), b = sampleTriangleMesh(m, 500, 3),
             c = sampleTriangleMesh(m, 500, 4);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].element, b[i].element);
    differs |= a[i].position != c[i].position;
  }
  EXPECT_TRUE(differs);
}

TEST(SampleTriangleMesh, DegenerateZeroAreaFacesNeverChosen) {
  TriangleMesh m = areaOneAndThree();
  m.positions.push_back({9, 9, 9});
  m.triangles.insert(m.triangles.begin(), glm::uvec3(6, 6, 6));  // Point face, first.
  m.triangles.push_back({0, 1, 1});                              // Segment face, last.
  for (const SurfacePoint& s : sampleTriangleMesh(m, 5000, 10)) {
    EXPECT_NE(s.element, 0u);
    EXPECT_NE(s.element, 3u);
  }
}

TEST(SampleTriangleMesh, DegenerateZeroTotalAreaOrNoFacesGivesNoPoints) {
  TriangleMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_TRUE(sampleTriangleMesh(flat, 100, 1).empty());
  EXPECT_TRUE(sampleTriangleMesh(TriangleMesh{}, 100, 1).empty());
  EXPECT_TRUE(sampleTriangleMesh(areaOneAndThree(), 0, 1).empty());
}

// ---- sphere-mesh boundary ----------------------------------------------------------------

SphereMesh mixedModel() {
  // Spheres joined by a segment chain and a wedge, overlapping each other, plus an isolated
  // sphere half-buried in the wedge and one far away.
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.5f},  {{1.5f, 0, 0}, 0.3f},     {{2.5f, 1, 0}, 0.4f},
               {{0, 2, 0}, 0.35f}, {{1, 1.5f, 0.2f}, 0.25f}, {{0.8f, 0.8f, 0.3f}, 0.3f},
               {{5, 5, 5}, 0.6f}};
  m.segments = {{0, 1}, {1, 2}};
  m.triangles = {{0, 3, 4}};
  return m;
}

TEST(SampleBoundary, PointsAreOnTheUnionBoundaryAndInNoPrimitive) {
  const Shape shape(mixedModel());
  const BoundarySamples b = sampleBoundary(shape, {20000, 5});
  ASSERT_TRUE(b.complete);
  ASSERT_EQ(b.points.size(), 20000u);
  const float diag = glm::length(shape.bounds().extent());
  const float tol = 2e-5f * diag;
  size_t outwardOk = 0;
  for (const SurfacePoint& s : b.points) {
    EXPECT_LE(std::abs(shape.signedDistance(s.position)), tol);
    for (const Primitive& p : shape.primitives()) ASSERT_GE(signedDistance(p, s.position), -tol);
    ASSERT_LT(s.element, shape.primitives().size());
    // On the primitive it names.
    EXPECT_LE(std::abs(signedDistance(shape.primitives()[s.element], s.position)), tol);
    EXPECT_NEAR(glm::length(s.normal), 1.0f, 1e-5f);
    // Outward: a small step along the normal leaves the solid (except right at creases).
    const float h = 1e-3f * diag;
    if (std::abs(shape.signedDistance(s.position + h * s.normal) - h) < 0.05f * h) ++outwardOk;
  }
  EXPECT_GT(outwardOk, b.points.size() * 99 / 100);
}

TEST(SampleBoundary, DeterministicForASeed) {
  const Shape shape(mixedModel());
  const BoundarySamples a = sampleBoundary(shape, {3000, 17});
  const BoundarySamples b = sampleBoundary(shape, {3000, 17});
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.boundaryArea, b.boundaryArea);
  for (size_t i = 0; i < a.points.size(); ++i)
    EXPECT_EQ(a.points[i].position, b.points[i].position);
  EXPECT_EQ(sampleBoundary(shape, 3000, 17).size(), 3000u);
}

TEST(SampleBoundary, SamePointsForEveryThreadCount) {
  const Shape shape(mixedModel());
  BoundarySampleSettings s;
  s.count = 30000;
  s.seed = 12;
  const BoundarySamples one = sampleBoundary(shape, s);
  for (unsigned threads : {2u, 3u, 0u}) {
    s.threads = threads;
    const BoundarySamples many = sampleBoundary(shape, s);
    ASSERT_EQ(one.points.size(), many.points.size());
    EXPECT_EQ(one.candidates, many.candidates);
    EXPECT_EQ(one.boundaryArea, many.boundaryArea);
    for (size_t i = 0; i < one.points.size(); ++i) {
      ASSERT_EQ(one.points[i].position, many.points[i].position) << i;
      ASSERT_EQ(one.points[i].normal, many.points[i].normal) << i;
      ASSERT_EQ(one.points[i].element, many.points[i].element) << i;
    }
  }
}

TEST(SampleBoundary, TwoDisjointSpheresOneToFourByArea) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}, {{10, 0, 0}, 2.0f}};
  const Shape shape(m);
  const BoundarySamples b = sampleBoundary(shape, {50000, 3});
  std::vector<size_t> counts(2, 0);
  for (const SurfacePoint& s : b.points) ++counts[s.position.x > 5.0f ? 1 : 0];
  EXPECT_LT(chiSquare(counts, {0.2, 0.8}), 15.0) << counts[0] << " " << counts[1];
  // Nothing is swallowed: every candidate is kept and the area is exact.
  EXPECT_EQ(b.candidates, 50000u);
  EXPECT_NEAR(b.boundaryArea, 4 * kPi * 5, 1e-3);
}

TEST(SampleBoundary, TwoOverlappingSpheresAreaMatchesClosedForm) {
  // Union of two spheres of radius r at distance d: each loses a cap of height h = r - d / 2,
  // of area 2 pi r h.
  const double r = 1.0, d = 1.2, h = r - d / 2;
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, float(r)}, {{float(d), 0, 0}, float(r)}};
  const Shape shape(m);
  const BoundarySamples b = sampleBoundary(shape, {100000, 4});
  const double exact = 2 * (4 * kPi * r * r - 2 * kPi * r * h);
  EXPECT_NEAR(b.boundaryArea / exact, 1.0, 0.01);
  EXPECT_NEAR(b.partArea, 8 * kPi * r * r, 1e-4);
  // By symmetry, half of the points on each side of the mid-plane.
  size_t left = 0;
  for (const SurfacePoint& s : b.points) left += s.position.x < d / 2;
  EXPECT_NEAR(double(left) / double(b.points.size()), 0.5, 0.01);
}

TEST(SampleBoundary, CapsuleAreaMatchesClosedForm) {
  const double r = 0.4, len = 2.0;
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, float(r)}, {{0, float(len), 0}, float(r)}};
  m.segments = {{0, 1}};
  const BoundarySamples b = sampleBoundary(Shape(m), {100000, 6});
  EXPECT_NEAR(b.boundaryArea / (4 * kPi * r * r + 2 * kPi * r * len), 1.0, 0.01);
  // Uniform along the axis on the cylinder part (its area grows linearly with y).
  size_t lower = 0, cylinder = 0;
  for (const SurfacePoint& s : b.points)
    if (s.position.y > 0 && s.position.y < len) {
      ++cylinder;
      lower += s.position.y < len / 2;
    }
  EXPECT_NEAR(double(lower) / double(cylinder), 0.5, 0.01);
}

TEST(SampleBoundary, TaperedConeAreaMatchesClosedForm) {
  // Lateral surface pi (r0 + r1) cosA sqrt(L^2 - dr^2), sinA = dr / L; the spheres show caps of
  // heights r0 (1 - sinA) and r1 (1 + sinA).
  const double r0 = 0.5, r1 = 1.0, len = 3.0, dr = r1 - r0, sinA = dr / len;
  const double cosA = std::sqrt(1 - sinA * sinA);
  const double exact = kPi * (r0 + r1) * cosA * std::sqrt(len * len - dr * dr) +
                       2 * kPi * r0 * r0 * (1 - sinA) + 2 * kPi * r1 * r1 * (1 + sinA);
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, float(r0)}, {{float(len), 0, 0}, float(r1)}};
  m.segments = {{0, 1}};
  const BoundarySamples b = sampleBoundary(Shape(m), {100000, 7});
  EXPECT_NEAR(b.boundaryArea / exact, 1.0, 0.01);
}

TEST(SampleBoundary, EqualRadiiWedgeAreaMatchesSteinerFormula) {
  // A flat triangle swept by a ball of radius r: area 2 A + pi r P + 4 pi r^2 (Steiner).
  const double r = 0.3;
  const glm::dvec3 a(0, 0, 0), bb(2, 0, 0), c(0, 1.5, 0);
  const double area = 0.5 * glm::length(glm::cross(bb - a, c - a));
  const double perimeter = glm::length(bb - a) + glm::length(c - bb) + glm::length(a - c);
  SphereMesh m;
  m.spheres = {{glm::vec3(a), float(r)}, {glm::vec3(bb), float(r)}, {glm::vec3(c), float(r)}};
  m.triangles = {{0, 1, 2}};
  const BoundarySamples b = sampleBoundary(Shape(m), {100000, 8});
  const double exact = 2 * area + kPi * r * perimeter + 4 * kPi * r * r;
  EXPECT_NEAR(b.boundaryArea / exact, 1.0, 0.01);
}

TEST(SampleBoundary, DegenerateSwallowedSphereGetsNoPoints) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 2.0f}, {{0.5f, 0, 0}, 0.5f}};  // The second is inside the first.
  const BoundarySamples b = sampleBoundary(Shape(m), {20000, 9});
  ASSERT_TRUE(b.complete);
  for (const SurfacePoint& s : b.points) EXPECT_NEAR(glm::length(s.position), 2.0f, 1e-5f);
  EXPECT_NEAR(b.boundaryArea / (4 * kPi * 4), 1.0, 0.01);
}

TEST(SampleBoundary, DegenerateDuplicateSpheresCountOnce) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}, {{0, 0, 0}, 1.0f}, {{5, 0, 0}, 1.0f}};
  const BoundarySamples b = sampleBoundary(Shape(m), {20000, 10});
  EXPECT_NEAR(b.partArea, 8 * kPi, 1e-4);
  size_t first = 0;
  for (const SurfacePoint& s : b.points) first += s.position.x < 2.5f;
  EXPECT_NEAR(double(first) / 20000.0, 0.5, 0.02);
}

TEST(SampleBoundary, DegenerateZeroRadiiEndsAtOnceWithNoPoints) {
  // A zero-radius segment and a point: no area at all.
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.0f}, {{0, 1, 0}, 0.0f}};
  m.segments = {{0, 1}};
  const BoundarySamples b = sampleBoundary(Shape(m), {1000, 1});
  EXPECT_FALSE(b.complete);
  EXPECT_TRUE(b.points.empty());
  EXPECT_EQ(b.candidates, 0u);
  EXPECT_EQ(b.boundaryArea, 0.0);
}

TEST(SampleBoundary, DegenerateZeroRadiiWedgeIsATwoSidedTriangle) {
  // A wedge of zero radii is its flat centre triangle; both tangent triangles coincide with
  // it, so the sampled area counts it on both sides, 2 A.
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.0f}, {{0, 1, 0}, 0.0f}};
  m.triangles = {{0, 1, 2}};
  const BoundarySamples b = sampleBoundary(Shape(m), {1000, 1});
  EXPECT_TRUE(b.complete);
  EXPECT_NEAR(b.boundaryArea, 1.0, 1e-6);
  for (const SurfacePoint& s : b.points) EXPECT_NEAR(s.position.z, 0.0f, 1e-7f);
}

TEST(SampleBoundary, DegenerateCandidateCapEndsIncomplete) {
  // Half of the part area is swallowed; with one candidate allowed per point the sampler must
  // stop at the cap and say so.
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}, {{0.1f, 0, 0}, 0.99f}};
  BoundarySampleSettings s;
  s.count = 1000;
  s.seed = 2;
  s.maxCandidatesPerPoint = 1;
  const BoundarySamples b = sampleBoundary(Shape(m), s);
  EXPECT_FALSE(b.complete);
  EXPECT_EQ(b.candidates, 1000u);
  EXPECT_LT(b.points.size(), 1000u);
  EXPECT_GT(b.points.size(), 0u);
}

TEST(SampleBoundary, DegenerateWedgeWithoutTangentPlanesIsItsCones) {
  // Radii so different that no plane touches all three spheres: the boundary is spheres and
  // edge cones only; every point must still be on the boundary.
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}, {{1.2f, 0, 0}, 0.1f}, {{0, 1.2f, 0}, 0.1f}};
  m.triangles = {{0, 1, 2}};
  const Shape shape(m);
  const BoundarySamples b = sampleBoundary(shape, {5000, 3});
  ASSERT_TRUE(b.complete);
  for (const SurfacePoint& s : b.points)
    EXPECT_LE(std::abs(shape.signedDistance(s.position)), 1e-4f);
}

}  // namespace
}  // namespace spheremesh
