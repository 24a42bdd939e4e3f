// The optimiser (issue 9): never worse than its input on the measured error, deterministic for
// a seed, minimal primitive counts on a capsule, a torus and a box, the inverse mode, and the
// seed paper's foot at the hand-tweaked resolution.
#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "spheremesh/builder.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/optimize.h"

namespace spheremesh {
namespace {

constexpr float kPi = 3.14159265358979f;

// ---- Procedural meshes (outward, counter-clockwise) ----

// A closed surface of revolution around z from a profile (radius, z) running bottom to top,
// with the two poles as single vertices.
TriangleMesh revolve(const std::vector<glm::vec2>& profile, int slices) {
  TriangleMesh m;
  const int rings = static_cast<int>(profile.size());
  m.positions.push_back({0, 0, profile.front().y});
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < slices; ++s) {
      const float a = 2.0f * kPi * s / slices;
      m.positions.push_back({profile[r].x * std::cos(a), profile[r].x * std::sin(a), profile[r].y});
    }
  m.positions.push_back({0, 0, profile.back().y});
  const uint32_t top = static_cast<uint32_t>(m.positions.size() - 1);
  auto at = [&](int r, int s) {
    return static_cast<uint32_t>(1 + (r - 1) * slices + (s % slices));
  };
  for (int s = 0; s < slices; ++s) m.triangles.push_back({0, at(1, s + 1), at(1, s)});
  for (int r = 1; r < rings - 2; ++r)
    for (int s = 0; s < slices; ++s) {
      m.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  for (int s = 0; s < slices; ++s)
    m.triangles.push_back({top, at(rings - 2, s), at(rings - 2, s + 1)});
  return m;
}

// Capsule along z: cylinder of half-length h, hemispherical caps of radius r.
TriangleMesh makeCapsule(float r, float h, int slices, int capStacks, int bodyRings) {
  std::vector<glm::vec2> profile;
  for (int i = 0; i <= capStacks; ++i) {
    const float t = -0.5f * kPi + 0.5f * kPi * i / capStacks;
    profile.push_back({r * std::cos(t), -h + r * std::sin(t)});
  }
  for (int i = 1; i < bodyRings; ++i) profile.push_back({r, -h + 2.0f * h * i / bodyRings});
  for (int i = 0; i <= capStacks; ++i) {
    const float t = 0.5f * kPi * i / capStacks;
    profile.push_back({r * std::cos(t), h + r * std::sin(t)});
  }
  profile.front().x = profile.back().x = 0.0f;
  return revolve(profile, slices);
}

TriangleMesh makeTorus(float major, float minor, int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float u = 2.0f * kPi * i / nu, v = 2.0f * kPi * j / nv;
      const float rr = major + minor * std::cos(v);
      m.positions.push_back({rr * std::cos(u), rr * std::sin(u), minor * std::sin(v)});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Box [-e, e] with each face an n x n grid; faces have their own vertices (welded by prepare).
TriangleMesh makeBox(glm::vec3 e, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          glm::vec3 p;
          p[axis] = side * e[axis];
          p[u] = e[u] * (-1.0f + 2.0f * i / n);
          p[v] = e[v] * (-1.0f + 2.0f * j / n);
          m.positions.push_back(p);
        }
      auto at = [&](int i, int j) { return base + static_cast<uint32_t>(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // (u, v, axis) is right-handed, so counter-clockwise in (u, v) faces +axis.
          if (side > 0) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
    }
  return m;
}

float worst(const AssessmentResult& r) {
  return std::max(r.meshToSphereMesh.maxPercent, r.sphereMeshToMesh.maxPercent);
}

OptimizeResult optimizeAt(const TriangleMesh& mesh, size_t spheres,
                          const OptimizeSettings& s = {}) {
  BuildSettings b;
  b.targetSpheres = spheres;
  return buildOptimized(mesh, b, s);
}

// A capsule is one segment; the bound is well above the tessellation error (about 0.1%).
TEST(Optimize, CapsuleIsOneSegment) {
  const TriangleMesh mesh = makeCapsule(0.5f, 1.5f, 24, 6, 12);
  const OptimizeResult r = optimizeAt(mesh, 2);
  const Counts c = countElements(r.build.mesh);
  EXPECT_EQ(c.spheres, 2u);
  EXPECT_EQ(c.segments, 1u);
  EXPECT_EQ(c.triangles, 0u);
  EXPECT_LT(worst(measure(mesh, r.build.mesh, 20000, 1)), 1.0f);
}

// A torus is a ring of segments: 8 capsules along the core circle, each chord sagging
// 2 (1 - cos 22.5 deg) = 0.15 from it (2.1% of the diagonal); the fit splits that both ways.
TEST(Optimize, TorusIsARingOfSegments) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 48, 12);
  const OptimizeResult r = optimizeAt(mesh, 8);
  const SphereMesh& sm = r.build.mesh;
  EXPECT_EQ(sm.spheres.size(), 8u);
  EXPECT_EQ(sm.triangles.size(), 0u);
  EXPECT_EQ(sm.segments.size(), 8u);
  std::vector<int> degree(sm.spheres.size(), 0);
  for (const Segment& s : sm.segments) ++degree[s.a], ++degree[s.b];
  for (int d : degree) EXPECT_EQ(d, 2);
  EXPECT_LT(worst(measure(mesh, sm, 20000, 1)), 2.0f);
}

// A box is a slab of two triangles over four spheres, or a few more; its sharp edges and
// corners are what a union of rounded primitives cannot follow (about 4-8% of the diagonal at
// four spheres for a 4 x 2 x 1 box).
TEST(Optimize, BoxIsAFewTriangles) {
  const TriangleMesh mesh = makeBox({2.0f, 1.0f, 0.5f}, 4);
  const OptimizeResult r = optimizeAt(mesh, 4);
  const Counts c = countElements(r.build.mesh);
  EXPECT_EQ(c.spheres, 4u);
  EXPECT_LE(c.triangles, 2u);
  EXPECT_GE(c.triangles, 1u);
  EXPECT_LT(worst(measure(mesh, r.build.mesh, 20000, 1)), 8.0f);
}

// The optimiser never returns something worse than what it was given, on its check measure.
TEST(Optimize, NeverWorseThanInput) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 32, 12);
  BuildSettings b;
  b.targetSpheres = 10;
  const SphereMesh sqem = buildSphereMesh(mesh, b).mesh;
  OptimizeSettings s;
  OptimizeReport rep;
  const SphereMesh out = optimizeSphereMesh(mesh, sqem, s, &rep);
  EXPECT_LE(worst(measure(mesh, out, s.checkSamples, s.seed)),
            worst(measure(mesh, sqem, s.checkSamples, s.seed)));
  EXPECT_LE(out.spheres.size(), sqem.spheres.size());
  // Also from a result that is already optimal: the exact capsule segment.
  const TriangleMesh capsule = makeCapsule(0.5f, 1.5f, 24, 6, 12);
  SphereMesh exact;
  exact.spheres = {{{0, 0, -1.5f}, 0.5f}, {{0, 0, 1.5f}, 0.5f}};
  exact.segments = {{0, 1}};
  const SphereMesh again = optimizeSphereMesh(capsule, exact, s);
  EXPECT_LE(worst(measure(capsule, again, s.checkSamples, s.seed)),
            worst(measure(capsule, exact, s.checkSamples, s.seed)));
  // And buildOptimized never does worse than SQEM alone at the same count.
  const OptimizeResult r = optimizeAt(mesh, 10);
  EXPECT_LE(std::max(r.optimize.abPercent, r.optimize.baPercent),
            std::max(r.optimize.sqemAbPercent, r.optimize.sqemBaPercent));
}

TEST(Optimize, DeterministicForASeed) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 32, 12);
  const SphereMesh a = optimizeAt(mesh, 9).build.mesh;
  const SphereMesh b = optimizeAt(mesh, 9).build.mesh;
  ASSERT_EQ(a.spheres.size(), b.spheres.size());
  ASSERT_EQ(a.segments.size(), b.segments.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (size_t i = 0; i < a.spheres.size(); ++i) {
    EXPECT_EQ(a.spheres[i].center, b.spheres[i].center);
    EXPECT_EQ(a.spheres[i].radius, b.spheres[i].radius);
  }
  for (size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].a, b.segments[i].a);
    EXPECT_EQ(a.segments[i].b, b.segments[i].b);
  }
}

// The inverse mode: the capsule under 1% needs one segment.
TEST(Optimize, InverseModeFindsTheFewestSpheres) {
  const TriangleMesh mesh = makeCapsule(0.5f, 1.5f, 16, 4, 6);
  OptimizeSettings s;
  s.maxHausdorffPercent = 1.0;
  s.meshSamples = 1000;  // a capsule needs few samples; keeps the 64-sphere start quick
  s.boundarySamples = 800;
  const OptimizeResult r = buildOptimized(mesh, {}, s);
  EXPECT_EQ(r.build.mesh.spheres.size(), 2u);
  EXPECT_LT(worst(measure(mesh, r.build.mesh, s.checkSamples, s.seed)), 1.0f);
}

// The seed paper's foot at the hand-tweaked 14 spheres: better than the reference editor's
// automatic mode at that count (4.02% / 2.58%, issue 9) on both figures.
TEST(Optimize, FootBeatsReferenceEditorAtTweakedCount) {
  const std::filesystem::path path = std::filesystem::path(SPHEREMESH_SHARED_MESHES) / "foot.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const TriangleMesh mesh = readTriangleMesh(path.string());
  BuildSettings b;
  b.targetSpheres = 14;
  b.eps = 0.04;
  const OptimizeResult r = buildOptimized(mesh, b);
  EXPECT_EQ(r.build.mesh.spheres.size(), 14u);
  const AssessmentResult q = measure(mesh, r.build.mesh, 50000, 7);
  EXPECT_LT(q.meshToSphereMesh.maxPercent, 4.02f);
  EXPECT_LT(q.sphereMeshToMesh.maxPercent, 2.58f);
}

}  // namespace
}  // namespace spheremesh
