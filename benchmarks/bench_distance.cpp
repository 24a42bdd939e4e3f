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

#include "spheremesh/shape.h"
#include "spheremesh/triangle_mesh.h"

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

// Positions and faces of an OBJ file ("v x y z", "f a[/..] b[/..] c[/..] ..." fan-triangulated,
// negative indices relative); empty when the file cannot be read.
TriangleMesh readObj(const std::string& path) {
  TriangleMesh m;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      glm::vec3 p;
      ls >> p.x >> p.y >> p.z;
      m.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<uint32_t> idx;
      std::string tok;
      while (ls >> tok) {
        const long i = std::stol(tok.substr(0, tok.find('/')));
        idx.push_back(uint32_t(i < 0 ? long(m.positions.size()) + i : i - 1));
      }
      for (size_t k = 2; k < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k - 1], idx[k]});
    }
  }
  return m;
}

// A crude sphere-mesh over @p clusters vertex clusters of @p mesh (see the file comment).
SphereMesh crudeModel(const TriangleMesh& mesh, size_t clusters) {
  const size_t n = mesh.positions.size();
  std::vector<glm::vec3> normal(n, glm::vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 f = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                   mesh.positions[t.z] - mesh.positions[t.x]);
    for (int k = 0; k < 3; ++k) normal[t[k]] += f;
  }
  // Farthest-point seeds, then nearest-seed assignment.
  std::vector<size_t> seeds = {0};
  std::vector<float> d2(n, std::numeric_limits<float>::infinity());
  std::vector<uint32_t> owner(n, 0);
  for (size_t s = 0; s < clusters; ++s) {
    const glm::vec3 c = mesh.positions[seeds[s]];
    for (size_t i = 0; i < n; ++i) {
      const float d = glm::dot(mesh.positions[i] - c, mesh.positions[i] - c);
      if (d < d2[i]) {
        d2[i] = d;
        owner[i] = uint32_t(s);
      }
    }
    if (s + 1 < clusters)
      seeds.push_back(size_t(std::max_element(d2.begin(), d2.end()) - d2.begin()));
  }
  std::vector<glm::vec3> centroid(clusters, glm::vec3(0.0f)), nsum(clusters, glm::vec3(0.0f));
  std::vector<float> count(clusters, 0.0f), spread(clusters, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    centroid[owner[i]] += mesh.positions[i];
    nsum[owner[i]] += normal[i];
    count[owner[i]] += 1.0f;
  }
  for (size_t s = 0; s < clusters; ++s) centroid[s] /= std::max(1.0f, count[s]);
  for (size_t i = 0; i < n; ++i)
    spread[owner[i]] += glm::length(mesh.positions[i] - centroid[owner[i]]);
  // Push the centre inward by half the cluster's spread (a one-sided patch of the body; a
  // cluster around a leg has a cancelling normal sum and stays on the axis), then take the
  // radius that reaches the cluster's vertices on average.
  std::vector<glm::vec3> centre(clusters);
  std::vector<float> reach(clusters, 0.0f);
  for (size_t s = 0; s < clusters; ++s) {
    const float r = 0.5f * spread[s] / std::max(1.0f, count[s]);
    const float len = glm::length(nsum[s]);
    const glm::vec3 inward = len > 0 ? -nsum[s] / len : glm::vec3(0.0f);
    centre[s] = centroid[s] + r * inward * std::min(1.0f, len / std::max(1e-30f, count[s]));
  }
  for (size_t i = 0; i < n; ++i)
    reach[owner[i]] += glm::length(mesh.positions[i] - centre[owner[i]]);
  SphereMesh model;
  for (size_t s = 0; s < clusters; ++s)
    model.spheres.push_back({centre[s], reach[s] / std::max(1.0f, count[s])});
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = owner[t[k]], b = owner[t[(k + 1) % 3]];
      if (a != b) edges.insert({std::min(a, b), std::max(a, b)});
    }
  for (const auto& [a, b] : edges) model.segments.push_back({a, b});
  return model;
}

// The camel's sphere-mesh as a Shape, or null when the mesh file is missing.
const Shape* camelShape() {
  static const std::unique_ptr<Shape> s = []() -> std::unique_ptr<Shape> {
    TriangleMesh mesh =
        readObj(std::string(SPHEREMESH_SHARED_MESHES) + "/camel-reference-4040.obj");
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
