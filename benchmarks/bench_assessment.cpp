// Assessment speed: the seed paper's camel (4040 faces) against a crude sphere-mesh of about 60
// primitives, 100k samples each way (issue 3's target: under one second), and its phases.
//
// The mesh is read by a minimal OBJ reader here (the runtime has none by design; the builder's
// OpenMesh reader is not needed for timing). The sphere-mesh is made procedurally from the mesh:
// vertex clusters by farthest-point seeding, one sphere per cluster pushed inward along the
// cluster's mean normal, segments between clusters that share a mesh edge.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>

#include "spheremesh/assessment.h"
#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"
#include "spheremesh/triangle_distance.h"

namespace {

using namespace spheremesh;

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

struct Camel {
  TriangleMesh mesh;
  SphereMesh model;
  bool ok = false;
};

const Camel& camel() {
  static const Camel c = [] {
    Camel c;
    c.mesh = readObj(std::string(SPHEREMESH_SHARED_MESHES) + "/camel-reference-4040.obj");
    c.ok = !c.mesh.triangles.empty();
    // 28 clusters give about 60 segments on the camel.
    if (c.ok) c.model = crudeModel(c.mesh, 28);
    return c;
  }();
  return c;
}

bool skipWithoutCamel(benchmark::State& state) {
  if (camel().ok) return false;
  state.SkipWithError("camel-reference-4040.obj not found under SPHEREMESH_SHARED_MESHES");
  return true;
}

// The whole assessment, 100k samples each way; Arg = threads.
void BM_AssessCamel(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  const Shape shape(camel().model);
  AssessmentSettings s;
  s.threads = unsigned(state.range(0));
  AssessmentResult r;
  for (auto _ : state) {
    r = assess(camel().mesh, shape, s);
    benchmark::DoNotOptimize(r.meshToSphereMesh.max);
  }
  state.counters["primitives"] = double(shape.primitives().size());
  state.counters["A->B_%"] = r.meshToSphereMesh.maxPercent;
  state.counters["B->A_%"] = r.sphereMeshToMesh.maxPercent;
}
BENCHMARK(BM_AssessCamel)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Phase: 100k area-uniform mesh samples.
void BM_SampleCamelMesh(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(sampleTriangleMesh(camel().mesh, 100000, 1));
}
BENCHMARK(BM_SampleCamelMesh)->Unit(benchmark::kMillisecond);

// Phase: 100k boundary samples of the sphere-mesh (rejection included).
void BM_SampleCamelBoundary(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  const Shape shape(camel().model);
  BoundarySamples b;
  for (auto _ : state) {
    b = sampleBoundary(shape, {100000, 1});
    benchmark::DoNotOptimize(b.points.data());
  }
  state.counters["accepted"] = double(b.points.size()) / double(std::max<size_t>(1, b.candidates));
}
BENCHMARK(BM_SampleCamelBoundary)->Unit(benchmark::kMillisecond);

// Phase: point-to-mesh distance through the triangle BVH, for points on the boundary.
void BM_CamelTriangleDistance(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  const Shape shape(camel().model);
  const std::vector<SurfacePoint> pts = sampleBoundary(shape, 100000, 1);
  const TriangleMeshDistance tmd(camel().mesh);
  for (auto _ : state) {
    float sum = 0;
    for (const SurfacePoint& p : pts) sum += tmd.distance(p.position);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(pts.size()));
}
BENCHMARK(BM_CamelTriangleDistance)->Unit(benchmark::kMillisecond);

// Building the triangle BVH.
void BM_CamelTriangleBvhBuild(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(TriangleMeshDistance(camel().mesh).triangleCount());
}
BENCHMARK(BM_CamelTriangleBvhBuild)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
