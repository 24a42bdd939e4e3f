// The automatic builder on the seed paper's four Table 1 meshes at the paper's eps and sphere
// counts: collapse alone (input read and prepared outside the loop) and with set-up included
// (read, prepare, build), the figure the 100 ms camel target is about.
#include <cmath>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "spheremesh/builder.h"
#include "spheremesh/mesh_input.h"

namespace spheremesh {
namespace {

struct PaperCase {
  const char* file;
  double eps;
  size_t spheres;  // the paper's automatic row
};

constexpr PaperCase kCases[] = {
    {"foot.obj", 0.040, 64},
    {"camel-reference-4040.obj", 0.040, 66},
    {"bunny250NH.obj", 0.095, 24},
    {"hand-1600.obj", 0.035, 74},
};

std::string meshPath(const PaperCase& c) {
  return std::string(SPHEREMESH_SHARED_MESHES) + "/" + c.file;
}

void setCounters(benchmark::State& state, const BuildResult& r) {
  state.counters["spheres"] = static_cast<double>(r.report.counts.spheres);
  state.counters["segments"] = static_cast<double>(r.report.counts.segments);
  state.counters["triangles"] = static_cast<double>(r.report.counts.triangles);
  state.counters["faces"] = static_cast<double>(r.report.preparedFaces);
  state.counters["pairs"] = static_cast<double>(r.report.candidatePairs);
}

// Build only: the mesh is read and prepared once, outside the timed loop.
void BM_Build(benchmark::State& state, PaperCase c) {
  const std::string path = meshPath(c);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError((path + " not found").c_str());
    return;
  }
  const TriangleMesh mesh = readTriangleMesh(path);
  BuildSettings s;
  s.eps = c.eps;
  s.targetSpheres = c.spheres;
  s.prepare = false;  // already prepared by readTriangleMesh
  BuildResult r;
  for (auto _ : state) {
    r = buildSphereMesh(mesh, s);
    benchmark::DoNotOptimize(r.mesh.spheres.data());
  }
  setCounters(state, r);
}

// Everything: read the file, prepare, build.
void BM_ReadPrepareBuild(benchmark::State& state, PaperCase c) {
  const std::string path = meshPath(c);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError((path + " not found").c_str());
    return;
  }
  BuildSettings s;
  s.eps = c.eps;
  s.targetSpheres = c.spheres;
  BuildResult r;
  for (auto _ : state) {
    r = buildSphereMesh(readTriangleMesh(path), s);
    benchmark::DoNotOptimize(r.mesh.spheres.data());
  }
  setCounters(state, r);
}

// A procedural torus with about 2 * n * n / 4 faces: how the build scales (pairs capped).
void BM_BuildTorus(benchmark::State& state) {
  const int nu = static_cast<int>(state.range(0)), nv = nu / 4;
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float u = 6.2831853f * i / nu, v = 6.2831853f * j / nv;
      const float rr = 2.0f + 0.5f * std::cos(v);
      m.positions.push_back({rr * std::cos(u), rr * std::sin(u), 0.5f * std::sin(v)});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  BuildSettings s;
  s.targetSpheres = 64;
  BuildResult r;
  for (auto _ : state) {
    r = buildSphereMesh(m, s);
    benchmark::DoNotOptimize(r.mesh.spheres.data());
  }
  setCounters(state, r);
  state.counters["setup_ms"] = r.report.setupMs;
  state.counters["collapse_ms"] = r.report.collapseMs;
}

int registerAll() {
  for (const PaperCase& c : kCases) {
    std::string name = c.file;
    name = name.substr(0, name.find('.'));
    benchmark::RegisterBenchmark(("BM_Build/" + name).c_str(), BM_Build, c)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_ReadPrepareBuild/" + name).c_str(), BM_ReadPrepareBuild, c)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("BM_BuildTorus", BM_BuildTorus)
      ->Arg(128)
      ->Arg(512)
      ->Unit(benchmark::kMillisecond);
  return 0;
}
const int registered = registerAll();

}  // namespace
}  // namespace spheremesh

BENCHMARK_MAIN();
