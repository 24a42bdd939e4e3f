// Two-sided Hausdorff assessment against cases with known answers: a sphere against a fine
// icosphere (the tessellation error), a capsule mesh against one round cone, and a small
// sphere inside a big one (asymmetric, closed-form max and mean both ways).
#include "spheremesh/assessment.h"

#include <cmath>
#include <map>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

constexpr double kPi = std::numbers::pi;

// An icosahedron subdivided @p levels times, vertices pushed onto the sphere (centre, radius).
TriangleMesh icosphere(int levels, glm::vec3 centre, float radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (glm::dvec3& p : v) p = glm::normalize(p);
  std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<glm::uvec3> next;
    for (const glm::uvec3& tri : f) {
      const uint32_t ab = midpoint(tri.x, tri.y), bc = midpoint(tri.y, tri.z),
                     ca = midpoint(tri.z, tri.x);
      next.insert(next.end(), {{tri.x, ab, ca}, {tri.y, bc, ab}, {tri.z, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  TriangleMesh m;
  for (const glm::dvec3& p : v) m.positions.push_back(centre + float(radius) * glm::vec3(p));
  m.triangles = f;
  return m;
}

// The icosphere's tessellation error: the deepest point of a face below the sphere is the foot
// of the perpendicular from the centre (inside every face of an icosphere), at depth
// radius - (distance from the centre to the face's plane).
double tessellationError(const TriangleMesh& m, glm::vec3 centre, float radius) {
  double worst = 0.0;
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 a = glm::dvec3(m.positions[t.x] - centre),
                     b = glm::dvec3(m.positions[t.y] - centre),
                     c = glm::dvec3(m.positions[t.z] - centre);
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    worst = std::max(worst, double(radius) - std::abs(glm::dot(n, a)));
  }
  return worst;
}

SphereMesh oneSphere(glm::vec3 centre, float radius) {
  SphereMesh m;
  m.spheres = {{centre, radius}};
  return m;
}

TEST(Assess, SphereAgainstFineIcosphereIsTheTessellationError) {
  const glm::vec3 c(0.3f, -0.2f, 0.1f);
  const float r = 1.5f;
  const TriangleMesh mesh = icosphere(4, c, r);  // 5120 faces.
  const double tess = tessellationError(mesh, c, r);
  const AssessmentResult a = assess(mesh, oneSphere(c, r));
  ASSERT_TRUE(a.boundaryComplete);
  const double slack = 1e-5;
  // Every mesh point is inside the sphere by at most the error, and every sphere point is
  // within it of the mesh; dense samples come close to the worst point from below.
  EXPECT_LE(a.meshToSphereMesh.max, tess + slack);
  EXPECT_GE(a.meshToSphereMesh.max, 0.8 * tess);
  EXPECT_LE(a.sphereMeshToMesh.max, tess + slack);
  EXPECT_GE(a.sphereMeshToMesh.max, 0.8 * tess);
  EXPECT_GT(a.meshToSphereMesh.mean, 0.0f);
  EXPECT_LT(a.meshToSphereMesh.mean, a.meshToSphereMesh.max);
  EXPECT_LE(a.meshToSphereMesh.mean, a.meshToSphereMesh.rms);
  EXPECT_FLOAT_EQ(a.diagonal, boundingBoxDiagonal(mesh));
  EXPECT_NEAR(a.meshToSphereMesh.maxPercent, 100.0f * a.meshToSphereMesh.max / a.diagonal, 1e-6);
  EXPECT_EQ(a.meshToSphereMesh.samples, 100000 + mesh.positions.size());
  EXPECT_EQ(a.sphereMeshToMesh.samples, 100000u);
  EXPECT_NEAR(a.boundaryArea / (4 * kPi * r * r), 1.0, 1e-9);
  EXPECT_FLOAT_EQ(a.hausdorff(), std::max(a.meshToSphereMesh.max, a.sphereMeshToMesh.max));
}

// A capsule (axis y from 0 to len, radius r): two hemispheres of `rings` latitude steps and a
// cylinder, `around` steps in longitude; every vertex on the exact surface.
TriangleMesh capsuleMesh(float r, float len, int rings, int around) {
  TriangleMesh m;
  // Profile (y, rho) from the bottom pole to the top pole; the equator ring appears at y = 0
  // and at y = len, which makes the cylinder band.
  std::vector<std::pair<double, double>> profile;
  for (int i = 0; i <= rings; ++i) {
    const double th = -kPi / 2 + (kPi / 2) * i / rings;
    profile.push_back({r * std::sin(th), r * std::cos(th)});
  }
  for (int i = 0; i <= rings; ++i) {
    const double th = (kPi / 2) * i / rings;
    profile.push_back({len + r * std::sin(th), r * std::cos(th)});
  }
  // Poles are single vertices; other profile points are rings.
  std::vector<uint32_t> start(profile.size());
  for (size_t k = 0; k < profile.size(); ++k) {
    start[k] = uint32_t(m.positions.size());
    const bool pole = k == 0 || k + 1 == profile.size();
    for (int j = 0; j < (pole ? 1 : around); ++j) {
      const double phi = 2 * kPi * j / around;
      m.positions.push_back(glm::vec3(float(profile[k].second * std::cos(phi)),
                                      float(profile[k].first),
                                      float(profile[k].second * std::sin(phi))));
    }
  }
  const size_t last = profile.size() - 1;
  for (int j = 0; j < around; ++j) {
    const uint32_t j1 = uint32_t((j + 1) % around);
    m.triangles.push_back({start[0], start[1] + j, start[1] + j1});
    m.triangles.push_back({start[last], start[last - 1] + j1, start[last - 1] + j});
  }
  for (size_t k = 1; k + 1 < last; ++k)
    for (int j = 0; j < around; ++j) {
      const uint32_t j1 = uint32_t((j + 1) % around);
      const uint32_t a = start[k] + j, b = start[k] + j1, c = start[k + 1] + j,
                     d = start[k + 1] + j1;
      m.triangles.push_back({a, c, b});
      m.triangles.push_back({b, c, d});
    }
  return m;
}

TEST(Assess, CapsuleMeshAgainstOneRoundConeIsSmallBothWays) {
  const float r = 0.5f, len = 2.0f;
  const int rings = 24, around = 96;
  const TriangleMesh mesh = capsuleMesh(r, len, rings, around);
  SphereMesh model;
  model.spheres = {{{0, 0, 0}, r}, {{0, len, 0}, r}};
  model.segments = {{0, 1}};
  const AssessmentResult a = assess(mesh, model);
  // A face spans at most dphi around and dtheta along; its corners lie on the surface, so it
  // is below it by at most r - sqrt(r^2 - rho^2) with rho the half-diagonal of its cell.
  const double dphi = 2 * kPi / around, dth = (kPi / 2) / rings;
  const double rho2 = r * r * (dphi * dphi + dth * dth) / 4;
  const double bound = r - std::sqrt(r * r - rho2);
  EXPECT_LE(a.meshToSphereMesh.max, 1.5 * bound);
  EXPECT_LE(a.sphereMeshToMesh.max, 1.5 * bound);
  EXPECT_LT(a.hausdorffPercent(), 0.1f);
  // The mesh is inward of the capsule: mesh points are inside (their distance is a depth).
  EXPECT_GT(a.meshToSphereMesh.max, 0.0f);
}

TEST(Assess, SmallSphereInsideBigSphereIsAsymmetric) {
  // Mesh: sphere of radius 0.5 at (1, 0, 0); model: sphere of radius 2 at the origin.
  // M -> dA: 2 - |p|, largest at the mesh point nearest the origin: 1.5; its mean over the
  // small sphere (cos of the angle to x uniform on [-1, 1]) is
  // 2 - (1/3) (2.25^1.5 - 0.25^1.5) = 11/12.
  // dA -> M: |q - (1, 0, 0)| - 0.5, largest at (-2, 0, 0): 2.5; its mean over the big sphere
  // is (1/12) (27 - 1) - 0.5 = 5/3.
  const glm::vec3 c(1, 0, 0);
  const TriangleMesh mesh = icosphere(4, c, 0.5f);
  const double tess = tessellationError(mesh, c, 0.5f);
  AssessmentSettings s;
  s.keepPerPoint = true;
  const AssessmentResult a = assess(mesh, oneSphere({0, 0, 0}, 2.0f), s);
  EXPECT_GE(a.meshToSphereMesh.max, 1.5 - 1e-5);
  EXPECT_LE(a.meshToSphereMesh.max, 1.5 + tess + 1e-5);
  EXPECT_NEAR(a.meshToSphereMesh.mean, 11.0 / 12.0, 0.005);
  EXPECT_GE(a.sphereMeshToMesh.max, 2.5 - 1e-3);
  EXPECT_LE(a.sphereMeshToMesh.max, 2.5 + tess + 1e-5);
  EXPECT_NEAR(a.sphereMeshToMesh.mean, 5.0 / 3.0, 0.005);
  EXPECT_NEAR(a.hausdorff(), 2.5, tess + 1e-3);
  EXPECT_NEAR(a.sphereMeshToMesh.maxPercent, 100 * a.sphereMeshToMesh.max / a.diagonal, 1e-4);

  // Per-point data: vertices first (point i is vertex i), then the samples.
  ASSERT_EQ(a.meshPoints.size(), mesh.positions.size() + s.meshSamples);
  ASSERT_EQ(a.meshPointDistances.size(), a.meshPoints.size());
  ASSERT_EQ(a.boundaryPoints.size(), s.boundarySamples);
  ASSERT_EQ(a.boundaryPointDistances.size(), a.boundaryPoints.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    EXPECT_EQ(a.meshPoints[i].position, mesh.positions[i]);
    EXPECT_NEAR(a.meshPointDistances[i], 2.0f - glm::length(mesh.positions[i]), 1e-5f);
  }
  float worst = 0;
  for (float d : a.boundaryPointDistances) worst = std::max(worst, d);
  EXPECT_EQ(worst, a.sphereMeshToMesh.max);
}

TEST(Assess, PerPointDataOnlyWhenAsked) {
  const TriangleMesh mesh = icosphere(2, {0, 0, 0}, 1.0f);
  AssessmentSettings s;
  s.meshSamples = s.boundarySamples = 1000;
  const AssessmentResult a = assess(mesh, oneSphere({0, 0, 0}, 1.0f), s);
  EXPECT_TRUE(a.meshPoints.empty());
  EXPECT_TRUE(a.meshPointDistances.empty());
  EXPECT_TRUE(a.boundaryPoints.empty());
  EXPECT_TRUE(a.boundaryPointDistances.empty());
}

TEST(Assess, BitIdenticalForEveryThreadCount) {
  const TriangleMesh mesh = icosphere(3, {0, 0, 0}, 1.0f);
  SphereMesh model;
  model.spheres = {{{-0.5f, 0, 0}, 0.6f}, {{0.5f, 0, 0}, 0.5f}, {{0, 0.6f, 0}, 0.4f}};
  model.triangles = {{0, 1, 2}};
  AssessmentSettings s;
  s.meshSamples = s.boundarySamples = 20000;
  s.keepPerPoint = true;
  s.threads = 1;
  const AssessmentResult one = assess(mesh, model, s);
  for (unsigned threads : {2u, 3u, 0u}) {
    s.threads = threads;
    const AssessmentResult many = assess(mesh, model, s);
    EXPECT_EQ(one.meshToSphereMesh.max, many.meshToSphereMesh.max);
    EXPECT_EQ(one.meshToSphereMesh.mean, many.meshToSphereMesh.mean);
    EXPECT_EQ(one.meshToSphereMesh.rms, many.meshToSphereMesh.rms);
    EXPECT_EQ(one.sphereMeshToMesh.max, many.sphereMeshToMesh.max);
    EXPECT_EQ(one.sphereMeshToMesh.mean, many.sphereMeshToMesh.mean);
    EXPECT_EQ(one.sphereMeshToMesh.rms, many.sphereMeshToMesh.rms);
    EXPECT_EQ(one.meshPointDistances, many.meshPointDistances);
    EXPECT_EQ(one.boundaryPointDistances, many.boundaryPointDistances);
  }
}

TEST(Assess, SameSeedSameResultAndShapeOverloadAgrees) {
  const TriangleMesh mesh = icosphere(2, {0, 0, 0}, 1.0f);
  const SphereMesh model = oneSphere({0.1f, 0, 0}, 0.9f);
  AssessmentSettings s;
  s.meshSamples = s.boundarySamples = 5000;
  const AssessmentResult a = assess(mesh, model, s);
  const AssessmentResult b = assess(mesh, Shape(model), s);
  EXPECT_EQ(a.meshToSphereMesh.max, b.meshToSphereMesh.max);
  EXPECT_EQ(a.sphereMeshToMesh.mean, b.sphereMeshToMesh.mean);
  s.seed = 2;
  const AssessmentResult c = assess(mesh, model, s);
  EXPECT_NE(a.sphereMeshToMesh.mean, c.sphereMeshToMesh.mean);
}

TEST(Assess, DegenerateVertexInNoFaceIsLeftOutOfTheStatistics) {
  TriangleMesh mesh = icosphere(2, {0, 0, 0}, 1.0f);
  mesh.positions.push_back({100, 0, 0});  // Far away and in no face.
  AssessmentSettings s;
  s.meshSamples = s.boundarySamples = 2000;
  s.keepPerPoint = true;
  const AssessmentResult a = assess(mesh, oneSphere({0, 0, 0}, 1.0f), s);
  EXPECT_LT(a.meshToSphereMesh.max, 0.1f);
  EXPECT_EQ(a.meshPoints[mesh.positions.size() - 1].element, UINT32_MAX);
  EXPECT_EQ(a.meshToSphereMesh.samples, mesh.positions.size() - 1 + 2000);
}

TEST(Assess, DegenerateZeroSamplesUsesVerticesForTheMean) {
  const TriangleMesh mesh = icosphere(1, {0, 0, 0}, 1.0f);
  AssessmentSettings s;
  s.meshSamples = 0;
  s.boundarySamples = 0;
  const AssessmentResult a = assess(mesh, oneSphere({0, 0, 0}, 0.5f), s);
  EXPECT_NEAR(a.meshToSphereMesh.mean, 0.5f, 1e-5f);  // Every vertex is 0.5 outside.
  EXPECT_EQ(a.sphereMeshToMesh.samples, 0u);
  EXPECT_EQ(a.sphereMeshToMesh.max, 0.0f);
}

TEST(Assess, DegenerateInvalidInputThrows) {
  EXPECT_THROW(assess(TriangleMesh{}, oneSphere({0, 0, 0}, 1.0f)), Error);
  TriangleMesh bad = icosphere(0, {0, 0, 0}, 1.0f);
  bad.triangles.push_back({0, 1, 999});
  EXPECT_THROW(assess(bad, oneSphere({0, 0, 0}, 1.0f)), Error);
  EXPECT_THROW(assess(icosphere(0, {0, 0, 0}, 1.0f), SphereMesh{}), Error);
}

}  // namespace
}  // namespace spheremesh
