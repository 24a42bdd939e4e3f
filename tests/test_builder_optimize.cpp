// The optimiser (issue 9): never worse than its input on the measured error, deterministic for
// a seed, minimal primitive counts on a capsule, a torus and a box, the inverse mode, and the
// seed paper's foot at the hand-tweaked resolution.
#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "procedural_meshes.h"
#include "spheremesh/builder.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/optimize.h"

namespace spheremesh {
namespace {

using namespace procedural;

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

// The inverse mode's settings for the capsule of the tests below, under @p percent: a capsule
// needs few samples, which keeps the 64-sphere start quick.
OptimizeSettings capsuleInverse(double percent) {
  OptimizeSettings s;
  s.maxHausdorffPercent = percent;
  s.meshSamples = 1000;
  s.boundarySamples = 800;
  return s;
}

// The inverse mode: the capsule under 1% needs one segment.
TEST(Optimize, InverseModeFindsTheFewestSpheres) {
  const TriangleMesh mesh = makeCapsule(0.5f, 1.5f, 16, 4, 6);
  const OptimizeSettings s = capsuleInverse(1.0);
  const OptimizeResult r = buildOptimized(mesh, {}, s);
  EXPECT_EQ(r.build.mesh.spheres.size(), 2u);
  EXPECT_LT(worst(measure(mesh, r.build.mesh, s.checkSamples, s.seed)), 1.0f);
  EXPECT_TRUE(r.optimize.boundMet);
}

// A bound no sphere-mesh reaches (the capsule's 16-sided facets alone are about 0.3% of the
// diagonal from any round surface): said in the report, and the best result found returned,
// better than the 64-sphere SQEM start.
TEST(Optimize, InverseModeReportsAnUnreachableBound) {
  const TriangleMesh mesh = makeCapsule(0.5f, 1.5f, 16, 4, 6);
  const OptimizeSettings s = capsuleInverse(0.01);
  const OptimizeResult r = buildOptimized(mesh, {}, s);
  EXPECT_FALSE(r.optimize.boundMet);
  const float got = worst(measure(mesh, r.build.mesh, s.checkSamples, s.seed));
  EXPECT_GT(got, 0.01f);
  EXPECT_LE(got, std::max(r.optimize.sqemAbPercent, r.optimize.sqemBaPercent) + 1e-4);
}

// The foot under 1.1% (the forward mode at 14 spheres gets about 1.0%): the inverse mode polishes
// up to two of the counts it collapses to; before, with the collapse alone, it found nothing
// under 1.1% and returned the 64-sphere SQEM result at 3.04% without saying so. Which counts it
// tries follows the collapse's sampled errors: from the file as the CLI reads it (unprepared) it
// finds 14 spheres, from the prepared mesh read here 21.
TEST(Optimize, InverseModeReachesTheFootsTweakedCount) {
  const std::filesystem::path path = std::filesystem::path(SPHEREMESH_SHARED_MESHES) / "foot.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const TriangleMesh mesh = readTriangleMesh(path.string());
  OptimizeSettings s;
  s.maxHausdorffPercent = 1.1;
  const OptimizeResult r = buildOptimized(mesh, {}, s);
  EXPECT_TRUE(r.optimize.boundMet);
  EXPECT_LE(r.build.mesh.spheres.size(), 24u);
  EXPECT_LT(worst(measure(mesh, r.build.mesh, 50000, 7)), 1.1f);
}

// The seed paper's foot at the hand-tweaked 14 spheres: better than the reference editor's
// automatic mode at that count (4.02% / 2.58%, issue 9) on both figures, and, with the topology
// search (split-merge and element moves), under 1.5% both ways: the collapse, element moves and
// fit alone stopped at about 1.8%; the paper's hand-tweaked row is 0.85% / 0.87%, the search
// gets about 1.1-1.3% over seeds 1-3.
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
  EXPECT_GT(r.optimize.connectivityMoves, 0u);
  EXPECT_LT(q.meshToSphereMesh.maxPercent, 1.5f);
  EXPECT_LT(q.sphereMeshToMesh.maxPercent, 1.5f);
}

}  // namespace
}  // namespace spheremesh
