// Ray casts, ours beside Bullet's in the same binary (ratios hold on a noisy machine):
// - the procedural 60-primitive sphere-mesh (bench_distance's): our exact first hit, any hit and
//   batch, against a Bullet compound of one btMultiSphereShape per primitive (same solid);
// - the seed paper's camel: our cast against a built sphere-mesh proxy (64 spheres) vs Bullet's
//   btBvhTriangleMeshShape of the 4040-face mesh and vs the compound of the proxy.
// Each benchmark reports its error against an oracle in its counters: ours against sphere
// tracing on the exact distance (max |t - t_oracle| / diagonal), Bullet's compound against our
// exact casts (hits reported where there is none, hits missed, max |t error| / diagonal).
// Target (issue 5): >= 10 M rays/s on one core against the 60-primitive shape; >= 5x Bullet.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "collision_fixtures.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape.h"

#if __has_include("spheremesh/builder.h")
#include "spheremesh/builder.h"
#define HAVE_BUILDER 1
#endif

namespace {

using namespace spheremesh;

constexpr size_t kRays = 4096;  // power of two: the benchmarks cycle through them

// Rays from a sphere of radius = diagonal around the shape toward uniform points of its box.
std::vector<Ray> makeRays(const Aabb& box, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), s(-1.0f, 1.0f);
  const float diag = glm::length(box.extent());
  std::vector<Ray> rays;
  while (rays.size() < kRays) {
    glm::vec3 dir(s(rng), s(rng), s(rng));
    if (glm::length(dir) < 0.1f || glm::length(dir) > 1.0f) continue;
    glm::vec3 o = box.center() + diag * glm::normalize(dir);
    glm::vec3 target = box.min + box.extent() * glm::vec3(u(rng), u(rng), u(rng));
    rays.push_back({o, glm::normalize(target - o), 2.0f * diag});
  }
  return rays;
}

// Sphere tracing oracle on the exact signed distance (never overshoots).
float traceOracle(const Shape& shape, const Ray& r) {
  float t = 0.0f;
  for (int k = 0; k < 100000 && t <= r.maxDistance; ++k) {
    float v = shape.signedDistance(r.origin + t * r.direction);
    if (v < 1e-6f) return t;
    t += std::max(v, 1e-6f);
  }
  return INFINITY;
}

struct Fixture {
  Shape shape;
  std::vector<Ray> rays;
  float diagonal;
  double oracleError = 0.0;   // max |t - oracle| / diagonal over the rays both say hit
  size_t oracleDisagree = 0;  // rays where hit/miss differ from the oracle (clear misses only)
  double hitFraction = 0.0;
  explicit Fixture(const SphereMesh& mesh, uint32_t seed)
      : shape(mesh),
        rays(makeRays(shape.bounds(), seed)),
        diagonal(glm::length(shape.bounds().extent())) {
    size_t hits = 0;
    for (size_t i = 0; i < 1024; ++i) {
      const Ray& r = rays[i];
      auto h = raycast(shape, r);
      float want = traceOracle(shape, r);
      hits += h.has_value();
      if (h && std::isfinite(want))
        oracleError = std::max(oracleError, double(std::abs(h->distance - want)) / diagonal);
      else if (bool(h) != std::isfinite(want))
        ++oracleDisagree;  // a graze within the oracle's 1e-6 stopping distance counts here
    }
    hitFraction = double(hits) / 1024.0;
  }
  void counters(benchmark::State& state) const {
    state.counters["primitives"] = double(shape.primitives().size());
    state.counters["hit_fraction"] = hitFraction;
    state.counters["err_vs_oracle"] = oracleError;
    state.counters["disagree_vs_oracle"] = double(oracleDisagree);
  }
};

// Times @p cast(ray) -> distance (infinity for a miss) over the fixture's rays: the one loop that
// every single-ray benchmark here shares, ours and Bullet's alike. Returns the hit fraction seen.
template <class Cast>
double timeCasts(benchmark::State& state, const Fixture& f, Cast&& cast) {
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    const float t = cast(f.rays[i]);
    hits += std::isfinite(t);
    benchmark::DoNotOptimize(t);
    i = (i + 1) & (kRays - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  return double(hits) / double(std::max<int64_t>(1, state.iterations()));
}

// Our closest hit as a distance (infinity for a miss), for timeCasts().
float oursFirstHit(const Shape& shape, const Ray& ray) {
  const std::optional<RayHit> h = raycast(shape, ray);
  return h ? h->distance : INFINITY;
}

const Fixture& procedural() {
  static const Fixture f(fixtures::proceduralMesh(), 77);
  return f;
}

void BM_Raycast_Ours_Procedural(benchmark::State& state) {
  const Fixture& f = procedural();
  timeCasts(state, f, [&](const Ray& r) { return oursFirstHit(f.shape, r); });
  f.counters(state);
}
BENCHMARK(BM_Raycast_Ours_Procedural);

void BM_RaycastAny_Ours_Procedural(benchmark::State& state) {
  const Fixture& f = procedural();
  state.counters["hit_fraction"] =
      timeCasts(state, f, [&](const Ray& r) { return raycastAny(f.shape, r) ? 0.0f : INFINITY; });
}
BENCHMARK(BM_RaycastAny_Ours_Procedural);

void BM_RaycastBatch_Ours_Procedural(benchmark::State& state) {
  const Fixture& f = procedural();
  std::vector<RayHit> hits(kRays);
  for (auto _ : state) {
    raycast(f.shape, f.rays, hits);
    benchmark::DoNotOptimize(hits.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kRays));
}
BENCHMARK(BM_RaycastBatch_Ours_Procedural);

#if SPHEREMESH_HAVE_BULLET

using fixtures::bt;

// Bullet's closest-hit ray against one collision shape at the identity.
struct BulletCaster {
  btCollisionObject object;
  explicit BulletCaster(btCollisionShape* shape) {
    object.setCollisionShape(shape);
    btTransform id;
    id.setIdentity();
    object.setWorldTransform(id);
  }
  // Distance along the ray of the closest hit, or infinity.
  float cast(const Ray& r) {
    btVector3 from = bt(r.origin), to = bt(r.origin + r.maxDistance * r.direction);
    btTransform a, b;
    a.setIdentity();
    b.setIdentity();
    a.setOrigin(from);
    b.setOrigin(to);
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    btCollisionWorld::rayTestSingle(a, b, &object, object.getCollisionShape(),
                                    object.getWorldTransform(), cb);
    return cb.hasHit() ? cb.m_closestHitFraction * r.maxDistance : INFINITY;
  }
};

// Bullet's answers against our exact ones (validated against the oracle above).
void bulletErrors(benchmark::State& state, const Fixture& f, BulletCaster& caster) {
  size_t falseHits = 0, missed = 0, hits = 0;
  double maxErr = 0.0;
  for (size_t i = 0; i < 1024; ++i) {
    float tb = caster.cast(f.rays[i]);
    auto h = raycast(f.shape, f.rays[i]);
    if (std::isfinite(tb) && !h) ++falseHits;
    if (!std::isfinite(tb) && h) ++missed;
    if (std::isfinite(tb) && h) {
      ++hits;
      maxErr = std::max(maxErr, double(std::abs(tb - h->distance)) / f.diagonal);
    }
  }
  state.counters["false_hits"] = double(falseHits);
  state.counters["missed_hits"] = double(missed);
  state.counters["err_vs_exact"] = maxErr;
}

void BM_Raycast_BulletCompound_Procedural(benchmark::State& state) {
  const Fixture& f = procedural();
  static fixtures::BulletCompound compound(f.shape);
  BulletCaster caster(compound.compound.get());
  timeCasts(state, f, [&](const Ray& r) { return caster.cast(r); });
  bulletErrors(state, f, caster);
}
BENCHMARK(BM_Raycast_BulletCompound_Procedural);

#endif

// ---- the camel -------------------------------------------------------------------------------

#if HAVE_BUILDER

struct Camel {
  TriangleMesh mesh;
  std::unique_ptr<Fixture> proxy;
  std::vector<Ray> meshRays;
  bool ok = false;
};

const Camel& camel() {
  static const Camel c = [] {
    Camel c;
    c.mesh =
        fixtures::readMesh(std::string(SPHEREMESH_SHARED_MESHES) + "/camel-reference-4040.obj");
    c.ok = !c.mesh.triangles.empty();
    if (!c.ok) return c;
    BuildSettings settings;
    settings.targetSpheres = 64;
    c.proxy = std::make_unique<Fixture>(buildSphereMesh(c.mesh, settings).mesh, 78);
    return c;
  }();
  return c;
}

bool skipWithoutCamel(benchmark::State& state) {
  if (camel().ok) return false;
  state.SkipWithError("camel-reference-4040.obj not found under SPHEREMESH_SHARED_MESHES");
  return true;
}

void BM_Raycast_Ours_CamelProxy(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  const Fixture& f = *camel().proxy;
  timeCasts(state, f, [&](const Ray& r) { return oursFirstHit(f.shape, r); });
  f.counters(state);
}
BENCHMARK(BM_Raycast_Ours_CamelProxy);

#if SPHEREMESH_HAVE_BULLET

void BM_Raycast_BulletTriangleMesh_Camel(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  const Fixture& f = *camel().proxy;  // the same rays (aimed at the proxy's box)
  static fixtures::BulletTriangleMesh tri(camel().mesh);
  BulletCaster caster(tri.shape.get());
  state.counters["hit_fraction"] =
      timeCasts(state, f, [&](const Ray& r) { return caster.cast(r); });
  state.counters["triangles"] = double(camel().mesh.triangles.size());
}
BENCHMARK(BM_Raycast_BulletTriangleMesh_Camel);

void BM_Raycast_BulletCompound_CamelProxy(benchmark::State& state) {
  if (skipWithoutCamel(state)) return;
  const Fixture& f = *camel().proxy;
  static fixtures::BulletCompound compound(f.shape);
  BulletCaster caster(compound.compound.get());
  timeCasts(state, f, [&](const Ray& r) { return caster.cast(r); });
  bulletErrors(state, f, caster);
}
BENCHMARK(BM_Raycast_BulletCompound_CamelProxy);

#endif
#endif

}  // namespace

BENCHMARK_MAIN();
