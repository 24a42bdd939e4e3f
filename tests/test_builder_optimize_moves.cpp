// The optimiser's topology moves on their own (builder/src/optimize_search.cpp, issue 9): the
// plate move replaces a sphere by a triangle of three spheres in the plane of the mesh it serves
// and hands its elements on to them.
#include <cmath>

#include <gtest/gtest.h>

#include "../builder/src/optimize_internal.h"
#include "procedural_meshes.h"

namespace spheremesh::detail {
namespace {

using namespace procedural;

// A thin slab, 2 x 2 x 0.2: one sphere is a poor fit, a plate in its mid-plane a better one
// (a triangle of three cannot reach all four corners, hence the loose bound below).
TriangleMesh slab() {
  return makeBox(glm::vec3(1.0f, 1.0f, 0.1f), 4);
}

TEST(OptimizeMoves, PlateLiesInTheSlab) {
  const TriangleMesh mesh = slab();
  const Target target = makeTarget(mesh, 2000, 1000, 1);
  Model one;
  one.spheres = {glm::dvec4(0.0, 0.0, 0.0, 0.3)};
  one.elems = {Elem{1, {0, 0, 0}}};
  const Measured s = measureModel(target, one, 1);
  Model plate = plateSphere(target, s, 0);
  ASSERT_EQ(plate.spheres.size(), 3u);
  ASSERT_EQ(plate.elems.size(), 1u);
  EXPECT_EQ(plate.elems[0].n, 3);
  for (const glm::dvec4& sp : plate.spheres) {
    EXPECT_LT(std::abs(sp.z), 0.05);               // in the mid-plane
    EXPECT_GT(std::hypot(sp.x, sp.y), 0.1 * 0.3);  // spread over it
    EXPECT_GT(sp.w, 0.0);
  }
  fitModel(target, one, FitOptions{});
  fitModel(target, plate, FitOptions{});
  EXPECT_LT(sampledError(target, plate).max(), 0.8 * sampledError(target, one).max());
}

TEST(OptimizeMoves, PlateInheritsTheSphereElements) {
  const TriangleMesh mesh = slab();
  const Target target = makeTarget(mesh, 2000, 1000, 1);
  Model m;
  m.spheres = {glm::dvec4(-0.5, 0.0, 0.0, 0.1), glm::dvec4(0.5, 0.0, 0.0, 0.1)};
  m.elems = {Elem{2, {0, 1, 0}}};
  const Measured s = measureModel(target, m, 1);
  const Model plate = plateSphere(target, s, 0);
  ASSERT_EQ(plate.spheres.size(), 4u);
  // The segment to sphere 1 becomes a fan of three triangles round the plate, plus the plate.
  ASSERT_EQ(plate.elems.size(), 4u);
  int toOther = 0;
  std::vector<int> uses(plate.spheres.size(), 0);
  for (const Elem& e : plate.elems) {
    EXPECT_EQ(e.n, 3);
    for (int k = 0; k < e.n; ++k) ++uses[e.v[k]];
    for (int k = 0; k < e.n; ++k) toOther += e.v[k] == 1;
  }
  EXPECT_EQ(toOther, 3);
  for (int u : uses) EXPECT_GE(u, 1);
}

}  // namespace
}  // namespace spheremesh::detail
