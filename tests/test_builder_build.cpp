// The automatic builder: collapse connectivity case by case (TGB13 section 3.1), procedural
// shapes, stop reasons, callbacks, bad input, determinism, and the seed paper's meshes.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "procedural_meshes.h"
#include "spheremesh/assessment.h"
#include "spheremesh/builder.h"
#include "spheremesh/collapse.h"
#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/primitive.h"

namespace spheremesh {
namespace {

using namespace procedural;

// Largest distance from a vertex of @p mesh to the solid of @p sm (0 inside): an exact
// one-sided check at the vertices, through the runtime's primitive distances.
float maxVertexDistance(const TriangleMesh& mesh, const SphereMesh& sm) {
  std::vector<Primitive> prims;
  std::vector<char> used(sm.spheres.size(), 0);
  for (const Segment& s : sm.segments) {
    prims.push_back(makeRoundCone(sm.spheres[s.a], sm.spheres[s.b]));
    used[s.a] = used[s.b] = 1;
  }
  for (const Triangle& t : sm.triangles) {
    prims.push_back(makeWedge(sm.spheres[t.a], sm.spheres[t.b], sm.spheres[t.c]));
    used[t.a] = used[t.b] = used[t.c] = 1;
  }
  for (size_t i = 0; i < sm.spheres.size(); ++i)
    if (!used[i]) prims.push_back(spheremesh::makeSphere(sm.spheres[i]));
  float worst = 0.0f;
  for (const glm::vec3& p : mesh.positions) {
    float d = INFINITY;
    for (const Primitive& prim : prims) d = std::min(d, signedDistance(prim, p));
    worst = std::max(worst, std::abs(d));
  }
  return worst;
}

void expectInsideBox(const SphereMesh& sm, glm::vec3 lo, glm::vec3 hi, float slack) {
  for (size_t i = 0; i < sm.spheres.size(); ++i) {
    const Sphere& s = sm.spheres[i];
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(s.center[a] - s.radius, lo[a] - slack) << "sphere " << i;
      EXPECT_LE(s.center[a] + s.radius, hi[a] + slack) << "sphere " << i;
    }
  }
}

void expectValidCanonical(const BuildResult& r) {
  EXPECT_FALSE(validate(r.mesh).has_value()) << validate(r.mesh)->message;
  const SphereMesh again = canonicalize(r.mesh);
  EXPECT_EQ(again.segments.size(), r.mesh.segments.size());
  EXPECT_EQ(again.triangles.size(), r.mesh.triangles.size());
  EXPECT_EQ(r.report.counts.spheres, r.mesh.spheres.size());
  EXPECT_EQ(r.report.counts.isolated, countElements(r.mesh).isolated);
}

// ---- Connectivity, case by case ----

SphereMesh spheresOnly(size_t n) {
  SphereMesh m;
  for (size_t i = 0; i < n; ++i) m.spheres.push_back({glm::vec3(float(i), 0, 0), 0.1f});
  return m;
}

TEST(Collapse, SegmentBetweenMergedSpheresDisappears) {
  SphereMesh m = spheresOnly(2);
  m.segments = {{0, 1}};
  const SphereMesh out = collapseSpheres(m, 0, 1, {glm::vec3(0.5f, 0, 0), 0.2f});
  EXPECT_EQ(out.spheres.size(), 1u);
  EXPECT_TRUE(out.segments.empty());
  EXPECT_TRUE(out.triangles.empty());
  EXPECT_FLOAT_EQ(out.spheres[0].radius, 0.2f);
}

TEST(Collapse, TriangleWithBothBecomesSegmentWhicheverTwoCorners) {
  // Each pair of corners of (0, 1, 2), merged either way round.
  const uint32_t pairs[6][2] = {{0, 1}, {1, 0}, {1, 2}, {2, 1}, {0, 2}, {2, 0}};
  for (const auto& pr : pairs) {
    ElementGraph g(3, {}, {{0, 1, 2}});
    g.merge(pr[0], pr[1]);
    EXPECT_EQ(g.triangleCount(), 0u) << pr[0] << "<-" << pr[1];
    ASSERT_EQ(g.segmentCount(), 1u) << pr[0] << "<-" << pr[1];
    const Segment s = g.segments()[0];
    const uint32_t third = 3 - pr[0] - pr[1];
    EXPECT_EQ(std::minmax(s.a, s.b), std::minmax(pr[0], third));
  }
}

TEST(Collapse, TriangleWithOnlyOneKeepsItsOrientation) {
  ElementGraph g(4, {}, {{0, 1, 2}});
  g.merge(3, 1);  // 1 -> 3: the triangle becomes (0, 3, 2)
  ASSERT_EQ(g.triangleCount(), 1u);
  const Triangle t = g.triangles()[0];
  EXPECT_EQ(t.a, 0u);
  EXPECT_EQ(t.b, 3u);
  EXPECT_EQ(t.c, 2u);
}

TEST(Collapse, SegmentThatBecomesTriangleSideDisappears) {
  ElementGraph g(4, {{2, 3}}, {{0, 1, 2}});
  EXPECT_EQ(g.segmentCount(), 1u);
  g.merge(1, 3);  // segment (2, 3) -> (2, 1), a side of (0, 1, 2)
  EXPECT_EQ(g.segmentCount(), 0u);
  EXPECT_EQ(g.triangleCount(), 1u);
}

TEST(Collapse, SegmentFromTriangleThatIsSideOfAnotherDisappears) {
  // (0, 1, 2) collapses to segment (0, 2), which is a side of (0, 2, 3).
  ElementGraph g(4, {}, {{0, 1, 2}, {0, 2, 3}});
  g.merge(0, 1);
  EXPECT_EQ(g.triangleCount(), 1u);
  EXPECT_EQ(g.segmentCount(), 0u);
}

TEST(Collapse, DuplicateTrianglesGo) {
  // (0, 1, 2) and (0, 2, 3): merging 3 into 1 makes the second (0, 2, 1), the same spheres.
  ElementGraph g(4, {}, {{0, 1, 2}, {0, 2, 3}});
  g.merge(1, 3);
  EXPECT_EQ(g.triangleCount(), 1u);
  EXPECT_EQ(g.segmentCount(), 0u);
  const Triangle t = g.triangles()[0];
  EXPECT_EQ(t.a, 0u);  // the first one stays, as it was
  EXPECT_EQ(t.b, 1u);
  EXPECT_EQ(t.c, 2u);
}

TEST(Collapse, DuplicateSegmentsGo) {
  ElementGraph g(3, {{0, 2}, {1, 2}}, {});
  g.merge(0, 1);
  ASSERT_EQ(g.segmentCount(), 1u);
  EXPECT_EQ(std::minmax(g.segments()[0].a, g.segments()[0].b), std::minmax(0u, 2u));
}

TEST(Collapse, TriangleToExistingSegmentGivesOneSegment) {
  ElementGraph g(4, {{0, 3}}, {{0, 1, 2}});
  g.merge(1, 0);  // triangle -> (1, 2); segment (0, 3) -> (1, 3)
  EXPECT_EQ(g.triangleCount(), 0u);
  EXPECT_EQ(g.segmentCount(), 2u);
  ElementGraph h(3, {{0, 2}}, {{0, 1, 2}});  // (0, 2) is a side: canonical start drops it
  EXPECT_EQ(h.segmentCount(), 0u);
  h.merge(0, 1);
  EXPECT_EQ(h.segmentCount(), 1u);
}

TEST(Collapse, FanAroundVertexCollapsesToSegments) {
  // A closed fan of 4 triangles around sphere 0; merging rim sphere 1 into hub 0 leaves two
  // triangles and turns the two with both into (0, 2) and (0, 4), sides of the rest.
  ElementGraph g(5, {}, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}});
  g.merge(0, 1);
  EXPECT_EQ(g.triangleCount(), 2u);
  EXPECT_EQ(g.segmentCount(), 0u);
}

TEST(Collapse, EditorCollapseRemapsIndices) {
  SphereMesh m = spheresOnly(4);
  m.triangles = {{0, 1, 2}};
  m.segments = {{2, 3}};
  const SphereMesh out = collapseSpheres(m, 2, 0, {glm::vec3(9, 0, 0), 1.0f});
  ASSERT_EQ(out.spheres.size(), 3u);
  EXPECT_FLOAT_EQ(out.spheres[1].center.x, 9.0f);  // old 2 is now 1
  EXPECT_FALSE(validate(out).has_value());
  ASSERT_EQ(out.segments.size(), 2u);  // (1, 0) from the triangle, (1, 2) from the segment
  EXPECT_TRUE(out.triangles.empty());
  EXPECT_THROW(collapseSpheres(m, 1, 1, {}), Error);
  EXPECT_THROW(collapseSpheres(m, 0, 7, {}), Error);
}

// ---- Procedural shapes ----

TEST(BuildShapes, SphereCollapsesToOneSphere) {
  const TriangleMesh mesh = makeUvSphere(2.0f, 24, 12);
  BuildSettings s;
  s.targetSpheres = 1;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  ASSERT_EQ(r.mesh.spheres.size(), 1u);
  EXPECT_EQ(r.report.stopReason, StopReason::TargetReached);
  EXPECT_LT(glm::length(r.mesh.spheres[0].center), 0.05f);
  EXPECT_NEAR(r.mesh.spheres[0].radius, 2.0f, 0.1f);
}

TEST(BuildShapes, CapsuleBecomesAFewSpheresOnItsAxis) {
  const TriangleMesh mesh = makeCapsule(0.5f, 1.5f, 24, 6, 12);
  BuildSettings s;
  s.targetSpheres = 4;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.mesh.spheres.size(), 4u);
  EXPECT_EQ(r.report.stopReason, StopReason::TargetReached);
  expectInsideBox(r.mesh, {-0.5f, -0.5f, -2.0f}, {0.5f, 0.5f, 2.0f}, 0.05f);
  for (const Sphere& sp : r.mesh.spheres) {
    EXPECT_LT(std::hypot(sp.center.x, sp.center.y), 0.1f);
    EXPECT_LE(sp.radius, 0.55f);
  }
  EXPECT_LT(maxVertexDistance(mesh, r.mesh), 0.1f);
}

TEST(BuildShapes, TorusStaysInItsBoxAndCoversTheSurface) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 48, 16);
  BuildSettings s;
  s.targetSpheres = 16;
  s.eps = 0.02;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.mesh.spheres.size(), 16u);
  expectInsideBox(r.mesh, {-2.5f, -2.5f, -0.5f}, {2.5f, 2.5f, 0.5f}, 0.05f);
  for (const Sphere& sp : r.mesh.spheres) {
    // Centres near the core circle, radii about the tube's.
    EXPECT_NEAR(std::hypot(sp.center.x, sp.center.y), 2.0f, 0.25f);
    EXPECT_LE(sp.radius, 0.55f);
  }
  EXPECT_LT(maxVertexDistance(mesh, r.mesh), 0.15f);
}

TEST(BuildShapes, BoxStaysInsideAndCoversCorners) {
  const TriangleMesh mesh = makeBox({2.0f, 1.0f, 0.5f}, 6);
  BuildSettings s;
  s.targetSpheres = 8;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.report.preparedVertices, 6u * 7u * 7u - 12u * 7u + 8u);  // welded seams
  EXPECT_EQ(r.mesh.spheres.size(), 8u);
  expectInsideBox(r.mesh, {-2.0f, -1.0f, -0.5f}, {2.0f, 1.0f, 0.5f}, 0.05f);
  // Rounded corners: a sphere of radius <= 0.5 misses a corner by up to (sqrt(3) - 1) 0.5.
  EXPECT_LT(maxVertexDistance(mesh, r.mesh), 0.4f);
}

TEST(BuildShapes, TwoDistantPartsEndAsTwoSpheresWithoutTarget) {
  TriangleMesh a = makeUvSphere(1.0f, 12, 6), b = makeUvSphere(1.0f, 12, 6);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (glm::vec3 p : b.positions) a.positions.push_back(p + glm::vec3(10, 0, 0));
  for (glm::uvec3 t : b.triangles) a.triangles.push_back(t + offset);
  BuildSettings s;
  s.targetSpheres = 0;
  const BuildResult r = buildSphereMesh(a, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.report.stopReason, StopReason::NoCandidates);
  EXPECT_EQ(r.mesh.spheres.size(), 2u);
  EXPECT_EQ(r.report.counts.isolated, 2u);
}

TEST(BuildShapes, ProximityPairsJoinCloseParts) {
  TriangleMesh a = makeUvSphere(1.0f, 12, 6), b = makeUvSphere(1.0f, 12, 6);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (glm::vec3 p : b.positions) a.positions.push_back(p + glm::vec3(2.05f, 0, 0));
  for (glm::uvec3 t : b.triangles) a.triangles.push_back(t + offset);
  BuildSettings s;
  s.targetSpheres = 0;
  s.eps = 0.1;  // diagonal ~5.4: pairs closer than 0.54 bridge the 0.05 gap
  const BuildResult r = buildSphereMesh(a, s);
  EXPECT_GT(r.report.proximityPairs, 0u);
  EXPECT_EQ(r.mesh.spheres.size(), 1u);
}

// ---- Stopping, callbacks ----

TEST(BuildStop, MaxErrorStopsEarlierThanNone) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 32, 12);
  BuildSettings s;
  s.targetSpheres = 0;
  s.maxError = 1e-5;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.report.stopReason, StopReason::MaxErrorReached);
  EXPECT_GT(r.mesh.spheres.size(), 1u);
  EXPECT_LT(r.mesh.spheres.size(), mesh.positions.size());
  EXPECT_LE(r.report.finalErrorRelative, 1e-5 * double(mesh.positions.size()));
  s.maxError = 0.0;  // nothing is free on a curved surface: no collapse at all... or flat ones
  const BuildResult none = buildSphereMesh(mesh, s);
  EXPECT_EQ(none.report.stopReason, StopReason::MaxErrorReached);
  EXPECT_GE(none.mesh.spheres.size(), r.mesh.spheres.size());
}

TEST(BuildStop, ProgressIsMonotoneAndEndsAtOne) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 64, 16);
  std::vector<float> seen;
  BuildCallbacks cb;
  cb.progress = [&](float f) { seen.push_back(f); };
  BuildSettings s;
  s.targetSpheres = 10;
  buildSphereMesh(mesh, s, cb);
  ASSERT_GE(seen.size(), 10u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_FLOAT_EQ(seen.back(), 1.0f);
  EXPECT_GE(seen.front(), 0.0f);
}

TEST(BuildStop, CancelledBuildReturnsValidMesh) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 64, 16);
  BuildSettings s;
  s.targetSpheres = 10;
  int polls = 0;
  BuildCallbacks cb;
  cb.cancelled = [&] { return ++polls > 3; };
  const BuildResult r = buildSphereMesh(mesh, s, cb);
  EXPECT_EQ(r.report.stopReason, StopReason::Cancelled);
  expectValidCanonical(r);
  EXPECT_GT(r.mesh.spheres.size(), 10u);

  std::atomic<bool> flag{true};
  BuildCallbacks byFlag;
  byFlag.cancelFlag = &flag;
  const BuildResult r2 = buildSphereMesh(mesh, s, byFlag);
  EXPECT_EQ(r2.report.stopReason, StopReason::Cancelled);
  EXPECT_EQ(r2.report.collapses, 0u);
  expectValidCanonical(r2);
}

TEST(BuildStop, StopReasonNames) {
  EXPECT_STREQ(toString(StopReason::TargetReached), "target reached");
  EXPECT_STREQ(toString(StopReason::Cancelled), "cancelled");
}

// ---- Bad input ----

TEST(BuildBadInput, EmptyMeshThrows) {
  EXPECT_THROW(buildSphereMesh(TriangleMesh{}), Error);
}

TEST(BuildBadInput, OneTriangleGivesTinyValidMesh) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  BuildSettings s;
  s.targetSpheres = 0;
  const BuildResult r = buildSphereMesh(m, s);
  expectValidCanonical(r);
  EXPECT_GE(r.mesh.spheres.size(), 1u);
  expectInsideBox(r.mesh, {0, 0, 0}, {1, 1, 0}, 1e-3f);
  s.targetSpheres = 3;
  const BuildResult keep = buildSphereMesh(m, s);
  EXPECT_EQ(keep.mesh.triangles.size(), 1u);
  EXPECT_EQ(keep.report.stopReason, StopReason::TargetReached);
}

TEST(BuildBadInput, NanVertexThrows) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}};
  m.triangles = {{0, 1, 2}};
  EXPECT_THROW(buildSphereMesh(m), Error);
  m.positions[2] = {0, INFINITY, 0};
  EXPECT_THROW(buildSphereMesh(m), Error);
}

TEST(BuildBadInput, IndexOutOfRangeThrows) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 5}};
  EXPECT_THROW(buildSphereMesh(m), Error);
}

TEST(BuildBadInput, AllCoincidentVerticesThrowClearly) {
  TriangleMesh m;
  m.positions = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  try {
    buildSphereMesh(m);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
  }
}

TEST(BuildBadInput, CollinearAndDegenerateFacesAreDropped) {
  TriangleMesh m = makeUvSphere(1.0f, 12, 6);
  const uint32_t n = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({5, 0, 0});
  m.positions.push_back({6, 0, 0});
  m.positions.push_back({7, 0, 0});
  m.triangles.push_back({n, n + 1, n + 2});  // zero area
  m.triangles.push_back({0, 0, 1});          // repeated index
  BuildSettings s;
  s.targetSpheres = 5;
  const BuildResult r = buildSphereMesh(m, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.report.preparedFaces, m.triangles.size() - 2);
  expectInsideBox(r.mesh, {-1, -1, -1}, {1, 1, 1}, 0.05f);
}

TEST(BuildBadInput, FlatSquareSheetBuilds) {
  TriangleMesh m;
  const int n = 8;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.positions.push_back({float(i) / n, float(j) / n, 0.0f});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = i * (n + 1) + j, b = a + (n + 1);
      m.triangles.push_back({a, b, b + 1});
      m.triangles.push_back({a, b + 1, a + 1});
    }
  BuildSettings s;
  s.targetSpheres = 4;
  const BuildResult r = buildSphereMesh(m, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.mesh.spheres.size(), 4u);
  expectInsideBox(r.mesh, {0, 0, 0}, {1, 1, 0}, 0.05f);
}

// ---- Determinism ----

TEST(BuildDeterminism, TwoBuildsAreEqualFieldByField) {
  const TriangleMesh mesh = makeTorus(2.0f, 0.5f, 40, 14);
  BuildSettings s;
  s.targetSpheres = 12;
  const BuildResult a = buildSphereMesh(mesh, s);
  const BuildResult b = buildSphereMesh(mesh, s);
  ASSERT_EQ(a.mesh.spheres.size(), b.mesh.spheres.size());
  ASSERT_EQ(a.mesh.segments.size(), b.mesh.segments.size());
  ASSERT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size());
  EXPECT_EQ(0, std::memcmp(a.mesh.spheres.data(), b.mesh.spheres.data(),
                           a.mesh.spheres.size() * sizeof(Sphere)));
  for (size_t i = 0; i < a.mesh.segments.size(); ++i) {
    EXPECT_EQ(a.mesh.segments[i].a, b.mesh.segments[i].a);
    EXPECT_EQ(a.mesh.segments[i].b, b.mesh.segments[i].b);
  }
  for (size_t i = 0; i < a.mesh.triangles.size(); ++i) {
    EXPECT_EQ(a.mesh.triangles[i].a, b.mesh.triangles[i].a);
    EXPECT_EQ(a.mesh.triangles[i].b, b.mesh.triangles[i].b);
    EXPECT_EQ(a.mesh.triangles[i].c, b.mesh.triangles[i].c);
  }
  EXPECT_EQ(a.report.collapses, b.report.collapses);
  EXPECT_EQ(a.report.finalError, b.report.finalError);
}

TEST(BuildDeterminism, FaceOrderDoesNotBreakValidity) {
  TriangleMesh mesh = makeTorus(2.0f, 0.5f, 40, 14);
  std::reverse(mesh.triangles.begin(), mesh.triangles.end());
  BuildSettings s;
  s.targetSpheres = 12;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.mesh.spheres.size(), 12u);
}

// ---- The seed paper's meshes (Table 1), when ../shared/meshes is there ----

struct PaperCase {
  const char* file;
  double eps;
  size_t spheres;  // the paper's automatic row
};

class PaperMeshes : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperMeshes, BuildsAtPaperEpsAndSphereCount) {
  const PaperCase c = GetParam();
  const std::string path = std::string(SPHEREMESH_SHARED_MESHES) + "/" + c.file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found (paper meshes absent)";
  const TriangleMesh mesh = readTriangleMesh(path);
  BuildSettings s;
  s.eps = c.eps;
  s.targetSpheres = c.spheres;
  const BuildResult r = buildSphereMesh(mesh, s);
  expectValidCanonical(r);
  EXPECT_EQ(r.mesh.spheres.size(), c.spheres);
  EXPECT_EQ(r.report.stopReason, StopReason::TargetReached);
  AssessmentSettings as;
  as.meshSamples = 20000;
  as.boundarySamples = 20000;
  const AssessmentResult a = assess(mesh, r.mesh, as);
  std::printf(
      "%s: %zu faces, eps %.3f: %zu spheres, %zu segments, %zu triangles, %.1f ms "
      "(setup %.1f, collapse %.1f); A->B %.2f%% B->A %.2f%%\n",
      c.file, mesh.triangles.size(), c.eps, r.report.counts.spheres, r.report.counts.segments,
      r.report.counts.triangles, r.report.totalMs, r.report.setupMs, r.report.collapseMs,
      a.meshToSphereMesh.maxPercent, a.sphereMeshToMesh.maxPercent);
  // Loose sanity bounds; the figures to beat are in DESIGN.md's Table 1 and issue 4.
  EXPECT_LT(a.meshToSphereMesh.maxPercent, 25.0f);
  EXPECT_LT(a.sphereMeshToMesh.maxPercent, 25.0f);
}

INSTANTIATE_TEST_SUITE_P(Table1, PaperMeshes,
                         ::testing::Values(PaperCase{"foot.obj", 0.040, 64},
                                           PaperCase{"camel-reference-4040.obj", 0.040, 66},
                                           PaperCase{"bunny250NH.obj", 0.095, 24},
                                           PaperCase{"hand-1600.obj", 0.035, 74}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           n = n.substr(0, n.find('.'));
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace spheremesh
