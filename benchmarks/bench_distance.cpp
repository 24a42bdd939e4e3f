// Signed-distance queries against a procedural ~60-primitive sphere-mesh (a wavy sheet of
// wedges, two tapered chains of round cones, a few loose spheres): BVH-accelerated Shape
// queries, their batch form, and a brute-force loop over the primitives as the baseline.
// Target: >= 20 million queries per second on one core (Release).

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "spheremesh/shape.h"

namespace {

using namespace spheremesh;

SphereMesh proceduralMesh() {
  SphereMesh mesh;
  // A 4 x 5 sheet of spheres, gently curved, two wedges per cell: 24 triangles.
  const int rows = 4, cols = 5;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      mesh.spheres.push_back({{0.5f * j, 0.5f * i, 0.15f * std::sin(1.3f * j + 0.7f * i)},
                              0.08f + 0.04f * float((i + 2 * j) % 3)});
  auto at = [&](int i, int j) { return uint32_t(i * cols + j); };
  for (int i = 0; i + 1 < rows; ++i)
    for (int j = 0; j + 1 < cols; ++j) {
      mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  // Two tapered chains hanging off the sheet, 15 segments each: 30 round cones.
  for (int chain = 0; chain < 2; ++chain) {
    uint32_t prev = at(chain == 0 ? 0 : rows - 1, cols - 1);
    for (int k = 1; k <= 15; ++k) {
      float s = float(k);
      glm::vec3 c(2.0f + 0.18f * s, chain == 0 ? -0.1f * s : 1.5f + 0.1f * s,
                  0.3f * std::sin(0.6f * s + float(chain)));
      mesh.spheres.push_back({c, 0.14f - 0.006f * s});
      uint32_t cur = uint32_t(mesh.spheres.size() - 1);
      mesh.segments.push_back({prev, cur});
      prev = cur;
    }
  }
  // Loose spheres around: 6 sphere primitives.
  for (int k = 0; k < 6; ++k)
    mesh.spheres.push_back({{-0.4f + 0.5f * k, 2.2f, 0.2f * float(k % 2)}, 0.1f + 0.02f * k});
  return mesh;
}

const Shape& shape() {
  static const Shape s(proceduralMesh());
  return s;
}

// Points near the surface: uniform in the bounds grown by 10%, kept when within @p band times
// the bounds' diagonal of the boundary, inside or out.
std::vector<glm::vec3> bandPoints(float band, uint32_t seed) {
  const Shape& sh = shape();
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

void runQueries(benchmark::State& state, const std::vector<glm::vec3>& points) {
  const Shape& sh = shape();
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

}  // namespace

BENCHMARK_MAIN();
