// Signed-distance queries against a procedural ~60-primitive sphere-mesh (a wavy sheet of
// wedges, two tapered chains of round cones, a few loose spheres): Shape queries, their batch
// form, and a brute-force loop over the primitives as the baseline; and the same near-point
// query on a sphere-mesh made from a real mesh (the seed paper's camel, as bench_assessment makes
// it: vertex clusters, one sphere each, segments between clusters sharing an edge).
// Target: >= 20 million queries per second on one core (Release).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "mesh_fixtures.h"
#include "spheremesh/shape.h"
#include "spheremesh/triangle_mesh.h"

namespace {

using namespace spheremesh;
using fixtures::crudeModel;
using fixtures::proceduralMesh;
using fixtures::readMesh;

// The shape the query benchmarks run on: with the candidate grid unless BM_*Bvh says otherwise.
const Shape& shape(bool grid = true) {
  static const Shape withGrid(proceduralMesh(), {.candidateGrid = true});
  static const Shape bvhOnly(proceduralMesh());
  return grid ? withGrid : bvhOnly;
}

// Points near the surface: uniform in the bounds grown by 10%, kept when within @p band times
// the bounds' diagonal of the boundary, inside or out.
std::vector<glm::vec3> bandPoints(float band, uint32_t seed, const Shape& sh = shape()) {
  Aabb b = sh.bounds();
  glm::vec3 grow = 0.1f * b.extent();
  float width = band * glm::length(b.extent());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(b.min.x - grow.x, b.max.x + grow.x),
      y(b.min.y - grow.y, b.max.y + grow.y), z(b.min.z - grow.z, b.max.z + grow.z);
  std::vector<glm::vec3> out;
  while (out.size() < 4096) {
    glm::vec3 p(x(rng), y(rng), z(rng));
    if (std::abs(sh.signedDistance(p)) < width) out.push_back(p);
  }
  return out;
}

// Within 10% of the diagonal of the surface.
const std::vector<glm::vec3>& nearPoints() {
  static const std::vector<glm::vec3> points = bandPoints(0.1f, 2024);
  return points;
}

// Within 2% of the diagonal (contact-like queries: cloth particles, rigid-body contacts).
const std::vector<glm::vec3>& surfacePoints() {
  static const std::vector<glm::vec3> points = bandPoints(0.02f, 2026);
  return points;
}

// Points uniform in the bounds grown by 50% (mostly far from the surface).
const std::vector<glm::vec3>& boxPoints() {
  static const std::vector<glm::vec3> points = [] {
    Aabb b = shape().bounds();
    glm::vec3 grow = 0.5f * b.extent();
    std::mt19937 rng(2025);
    std::uniform_real_distribution<float> x(b.min.x - grow.x, b.max.x + grow.x),
        y(b.min.y - grow.y, b.max.y + grow.y), z(b.min.z - grow.z, b.max.z + grow.z);
    std::vector<glm::vec3> out(4096);
    for (glm::vec3& p : out) p = {x(rng), y(rng), z(rng)};
    return out;
  }();
  return points;
}

void runQueries(benchmark::State& state, const std::vector<glm::vec3>& points,
                const Shape& sh = shape()) {
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sh.signedDistance(points[i]));
    i = (i + 1) & (points.size() - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["primitives"] = double(sh.primitives().size());
}

void BM_SignedDistanceNear(benchmark::State& state) {
  runQueries(state, nearPoints());
}
BENCHMARK(BM_SignedDistanceNear);

// The same near points without the candidate grid (the BVH alone, the default Shape).
void BM_SignedDistanceNearBvh(benchmark::State& state) {
  runQueries(state, nearPoints(), shape(false));
}
BENCHMARK(BM_SignedDistanceNearBvh);

void BM_SignedDistanceSurface(benchmark::State& state) {
  runQueries(state, surfacePoints());
}
BENCHMARK(BM_SignedDistanceSurface);

void BM_SignedDistanceBox(benchmark::State& state) {
  runQueries(state, boxPoints());
}
BENCHMARK(BM_SignedDistanceBox);

void BM_SignedDistancesBatchNear(benchmark::State& state) {
  const Shape& sh = shape();
  const std::vector<glm::vec3>& points = nearPoints();
  std::vector<float> out(points.size());
  for (auto _ : state) {
    sh.signedDistances(points, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(points.size()));
}
BENCHMARK(BM_SignedDistancesBatchNear);

void BM_ClosestNear(benchmark::State& state) {
  const Shape& sh = shape();
  const std::vector<glm::vec3>& points = nearPoints();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sh.closest(points[i]));
    i = (i + 1) & (points.size() - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_ClosestNear);

void BM_BruteForceNear(benchmark::State& state) {
  const Shape& sh = shape();
  const std::vector<glm::vec3>& points = nearPoints();
  size_t i = 0;
  for (auto _ : state) {
    float best = INFINITY;
    for (const Primitive& prim : sh.primitives())
      best = std::min(best, spheremesh::signedDistance(prim, points[i]));
    benchmark::DoNotOptimize(best);
    i = (i + 1) & (points.size() - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_BruteForceNear);

// ---- a sphere-mesh from a real mesh (copied from bench_assessment.cpp, which has the why) ----

// The camel's sphere-mesh as a Shape, or null when the mesh file is missing.
const Shape* camelShape() {
  static const std::unique_ptr<Shape> s = []() -> std::unique_ptr<Shape> {
    TriangleMesh mesh =
        readMesh(std::string(SPHEREMESH_SHARED_MESHES) + "/camel-reference-4040.obj");
    if (mesh.triangles.empty()) return nullptr;
    // 28 clusters: about 60 segments.
    return std::make_unique<Shape>(crudeModel(mesh, 28), ShapeSettings{.candidateGrid = true});
  }();
  return s.get();
}

void BM_SignedDistanceCamelNear(benchmark::State& state) {
  const Shape* sh = camelShape();
  if (!sh) {
    state.SkipWithError("camel-reference-4040.obj not found under SPHEREMESH_SHARED_MESHES");
    return;
  }
  static const std::vector<glm::vec3> points = bandPoints(0.1f, 2027, *sh);
  runQueries(state, points, *sh);
}
BENCHMARK(BM_SignedDistanceCamelNear);

void BM_ShapeBuildCamel(benchmark::State& state) {
  const Shape* sh = camelShape();
  if (!sh) {
    state.SkipWithError("camel-reference-4040.obj not found under SPHEREMESH_SHARED_MESHES");
    return;
  }
  const bool grid = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(Shape(sh->mesh(), {.candidateGrid = grid}));
}
BENCHMARK(BM_ShapeBuildCamel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
