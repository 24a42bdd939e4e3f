// Sampling of interpolated spheres: spacing meets the tolerance, counts match, the budget holds,
// spheres of S come first, and a dense brute-force check finds no gap along a segment.
#include <gtest/gtest.h>

#if __has_include(<spheremesh/viewer/sampling.h>)
#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

#include "spheremesh/primitive.h"
#include "spheremesh/viewer/sampling.h"

using namespace spheremesh;
using namespace spheremesh::viewer;

namespace {

SphereMesh capsuleAndWedge() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.5f}, {{4, 0, 0}, 0.2f}, {{2, 3, 0}, 0.3f}, {{6, 3, 1}, 0.1f}};
  m.triangles = {{0, 1, 2}};
  m.segments = {{1, 3}};
  return m;
}

// Deepest valley along segment (a, b): max over fine t of (true interpolated radius minus the
// distance from the true boundary point's centre to the union of samples' surfaces).
float deepestValley(const std::vector<SphereInstance>& samples, const Sphere& a, const Sphere& b,
                    float blend, float thin) {
  float worst = 0;
  for (int i = 0; i <= 2000; ++i) {
    float t = i / 2000.0f;
    glm::vec3 c = a.center + t * (b.center - a.center);
    float r = a.radius + t * (b.radius - a.radius);
    r = r + (thin - r) * blend;
    // Point on the interpolated sphere, perpendicular to the axis: covered to what depth?
    glm::vec3 axis = glm::normalize(b.center - a.center);
    glm::vec3 side = glm::normalize(glm::cross(axis, glm::vec3(0, 0, 1)));
    glm::vec3 p = c + r * side;
    float reach = -1e30f;
    for (const SphereInstance& s : samples) {
      float rs = s.blendable > 0.5f ? s.radius + (thin - s.radius) * blend : s.radius;
      reach = std::max(reach, rs - glm::length(p - s.center));
    }
    worst = std::max(worst, -reach);
  }
  return worst;
}

}  // namespace

TEST(ViewerSampling, SpheresOfSComeFirstAndCountMatches) {
  SphereMesh m = capsuleAndWedge();
  SamplingSettings s;
  s.tolerance = 0.01f;
  std::vector<SphereInstance> v = sampleSphereMesh(m, s);
  ASSERT_GE(v.size(), m.spheres.size());
  for (size_t i = 0; i < m.spheres.size(); ++i) {
    EXPECT_EQ(v[i].center, m.spheres[i].center);
    EXPECT_EQ(v[i].blendable, 0.0f);
  }
  EXPECT_EQ(v.size(), countSamples(m, s));
  for (size_t i = m.spheres.size(); i < v.size(); ++i) EXPECT_EQ(v[i].blendable, 1.0f);
}

TEST(ViewerSampling, NoGapDeeperThanToleranceAlongASegment) {
  SphereMesh m = capsuleAndWedge();
  for (float blend : {0.0f, 0.5f, 1.0f}) {
    SamplingSettings s;
    s.tolerance = 0.005f;
    s.thinRadius = 0.05f;
    s.blendLow = s.blendHigh = blend;
    std::vector<SphereInstance> v = sampleSphereMesh(m, s);
    EXPECT_LE(deepestValley(v, m.spheres[1], m.spheres[3], blend, s.thinRadius),
              s.tolerance * 1.01f)
        << "blend " << blend;
  }
}

TEST(ViewerSampling, SamplingForABlendRangeServesItsEnds) {
  SphereMesh m = capsuleAndWedge();
  SamplingSettings s;
  s.tolerance = 0.005f;
  s.thinRadius = 0.05f;
  s.blendLow = 0.2f;
  s.blendHigh = 0.9f;
  std::vector<SphereInstance> v = sampleSphereMesh(m, s);
  for (float blend : {0.2f, 0.9f})
    EXPECT_LE(deepestValley(v, m.spheres[1], m.spheres[3], blend, s.thinRadius),
              s.tolerance * 1.01f);
}

TEST(ViewerSampling, FinerToleranceGivesMoreSamples) {
  SphereMesh m = capsuleAndWedge();
  SamplingSettings coarse, fine;
  coarse.tolerance = 0.05f;
  fine.tolerance = 0.005f;
  EXPECT_LT(countSamples(m, coarse), countSamples(m, fine));
}

TEST(ViewerSampling, BudgetRaisesTheTolerance) {
  SphereMesh m = capsuleAndWedge();
  SamplingSettings s;
  s.tolerance = 1e-6f;
  s.thinRadius = 1e-4f;
  s.blendHigh = 1.0f;
  s.maxInstances = 20000;
  EXPECT_GT(effectiveTolerance(m, s), s.tolerance);
  EXPECT_LE(sampleSphereMesh(m, s).size(), s.maxInstances);
}

TEST(ViewerSampling, CoveringRadiusEdges) {
  // Valley bound for big spheres, smoothness bound, the pixel floor, zero radius.
  EXPECT_NEAR(coveringRadius(1.0f, 1e-4f, 1.0f), std::sqrt(2e-4f - 1e-8f), 1e-6f);
  EXPECT_NEAR(coveringRadius(1.0f, 1e-2f, 0.05f), std::sin(0.05f), 1e-6f);
  EXPECT_NEAR(coveringRadius(0.02f, 1e-2f, 0.01f), 0.017320508f, 1e-5f);
  EXPECT_GT(coveringRadius(0.0f, 1e-2f, 0.06f), 0.0f);
}

TEST(ViewerSampling, DegenerateElementsSampleFinitely) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.0f}, {{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.0f}};
  m.segments = {{0, 1}};
  m.triangles = {{0, 1, 2}};
  SamplingSettings s;
  s.tolerance = 0.01f;
  std::vector<SphereInstance> v = sampleSphereMesh(m, s);
  EXPECT_GE(v.size(), 3u);
  for (const SphereInstance& i : v)
    EXPECT_TRUE(std::isfinite(i.center.x) && std::isfinite(i.radius));
}
TEST(ViewerSampling, WedgeFacesLieOnTheWedgeBoundaryFacingOut) {
  const Sphere a{{0, 0, 0}, 0.3f}, b{{2, 0, 0}, 0.2f}, c{{0.5f, 1.5f, 0.2f}, 0.25f};
  std::vector<glm::vec3> p, n;
  ASSERT_TRUE(wedgeFaces(a, b, c, p, n));
  ASSERT_EQ(p.size(), 6u);
  const Primitive wedge = makeWedge(a, b, c);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(signedDistance(wedge, p[i]), 0.0f, 1e-5f);  // on the boundary
    EXPECT_NEAR(glm::length(n[i]), 1.0f, 1e-5f);
    // Outward: a step along the normal leaves the solid, a step against it enters.
    EXPECT_GT(signedDistance(wedge, p[i] + 0.01f * n[i]), 0.0f);
    EXPECT_LT(
        signedDistance(wedge, (p[i] + p[i - i % 3] + p[i - i % 3 + 1] + p[i - i % 3 + 2]) / 4.0f -
                                  0.01f * n[i]),
        0.0f);
  }
  // No faces where one sphere holds the others' plane: a big sphere swallowing two small ones.
  p.clear(), n.clear();
  EXPECT_FALSE(wedgeFaces({{0, 0, 0}, 2.0f}, {{0.5f, 0, 0}, 0.1f}, {{0, 0.5f, 0}, 0.1f}, p, n));
  EXPECT_TRUE(p.empty());
}

TEST(ViewerSampling, TrianglesWithDrawnFacesSampleOnlyTheirSides) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.3f}, {{2, 0, 0}, 0.2f}, {{0.5f, 1.5f, 0}, 0.25f}};
  m.triangles = {{0, 1, 2}};
  SamplingSettings s;
  s.tolerance = 0.005f;
  const size_t full = countSamples(m, s);
  s.facesDrawn = {1};
  const std::vector<SphereInstance> v = sampleSphereMesh(m, s);
  EXPECT_EQ(v.size(), countSamples(m, s));
  EXPECT_LT(v.size() * 5, full);  // 1D instead of 2D
  // Every sample lies on one of the three sides (brute force over the sides).
  for (size_t i = 3; i < v.size(); ++i) {
    float best = INFINITY;
    for (auto [x, y] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 0}}) {
      const glm::vec3 p0 = m.spheres[x].center, d = m.spheres[y].center - p0;
      const float t = std::clamp(glm::dot(v[i].center - p0, d) / glm::dot(d, d), 0.0f, 1.0f);
      best = std::min(best, glm::length(v[i].center - (p0 + t * d)));
    }
    EXPECT_LT(best, 1e-5f) << "sample " << i << " is inside the triangle";
  }
}
#else
TEST(ViewerSampling, Skipped) {
  GTEST_SKIP() << "viewer not built (no OpenGL/GLFW/ImGui)";
}
#endif
