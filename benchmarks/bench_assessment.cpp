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

#include "mesh_fixtures.h"
#include "spheremesh/assessment.h"
#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"
#include "spheremesh/triangle_distance.h"

namespace {

using namespace spheremesh;

struct Camel {
  TriangleMesh mesh;
  SphereMesh model;
  bool ok = false;
};

const Camel& camel() {
  static const Camel c = [] {
    Camel c;
    c.mesh =
        fixtures::readMesh(std::string(SPHEREMESH_SHARED_MESHES) + "/camel-reference-4040.obj");
    c.ok = !c.mesh.triangles.empty();
    // 28 clusters give about 60 segments on the camel.
    if (c.ok) c.model = fixtures::crudeModel(c.mesh, 28);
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
