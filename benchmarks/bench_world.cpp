// A world of 10k bodies (80% dynamic, 20% static; capsules, balls and wedge plates, about 1 unit
// across, in a 60-unit cube) in our World beside a Bullet btCollisionWorld on btDbvtBroadphase
// with the same solids (btMultiSphereShape per primitive, a compound for the two-primitive
// plate), in the same binary:
// - world ray casts (closest hit, 50-unit rays through the cube);
// - a broad-phase step: move 10% of the dynamic bodies a little (and 0.5% far), then all
//   overlapping pairs (ours: DynamicTree fat boxes queried per dynamic body; Bullet: its
//   incremental pair cache after updateSingleAabb and calculateOverlappingPairs);
// - ours only: the exact overlapping pairs (broad phase, then the shape-vs-shape test).
// Counters: pairs found; for rays, Bullet's disagreement with our exact casts.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "collision_fixtures.h"
#include "spheremesh/world.h"

namespace {

using namespace spheremesh;

constexpr int kBodies = 10000;
constexpr float kCube = 60.0f;
constexpr size_t kRays = 4096;

SphereMesh capsuleMesh() {
  SphereMesh m;
  m.spheres = {{{0, 0, -0.4f}, 0.25f}, {{0, 0, 0.4f}, 0.2f}};
  m.segments = {{0, 1}};
  return m;
}
SphereMesh ballMesh() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.4f}};
  return m;
}
SphereMesh plateMesh() {
  SphereMesh m;
  m.spheres = {{{-0.5f, -0.5f, 0}, 0.1f},
               {{0.5f, -0.5f, 0}, 0.15f},
               {{0, 0.5f, 0}, 0.1f},
               {{0, 0, 0.4f}, 0.15f}};
  m.triangles = {{0, 1, 2}};
  return m;
}

struct Scene {
  Shape shapes[3] = {Shape(capsuleMesh()), Shape(ballMesh()), Shape(plateMesh())};
  std::vector<Transform> transforms;
  std::vector<int> kind;
  std::vector<bool> dynamic;
  std::vector<Ray> rays;
  Scene() {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < kBodies; ++i) {
      transforms.push_back({glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng))),
                            0.5f * kCube * glm::vec3(u(rng), u(rng), u(rng)), 1.0f});
      kind.push_back(i % 3);
      dynamic.push_back(i % 5 != 0);
    }
    while (rays.size() < kRays) {
      glm::vec3 o = 0.5f * kCube * glm::vec3(u(rng), u(rng), u(rng));
      glm::vec3 d = glm::vec3(u(rng), u(rng), u(rng));
      if (glm::length(d) < 0.1f) continue;
      rays.push_back({o, glm::normalize(d), 50.0f});
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

struct OurWorld {
  World world;
  std::vector<BodyId> ids;
  OurWorld() {
    const Scene& s = scene();
    for (int i = 0; i < kBodies; ++i) {
      BodyDef def;
      def.shape = &s.shapes[s.kind[i]];
      def.transform = s.transforms[i];
      def.type = s.dynamic[i] ? BodyType::Dynamic : BodyType::Static;
      ids.push_back(world.createBody(def));
    }
  }
};

void BM_WorldRaycast_Ours(benchmark::State& state) {
  static OurWorld w;
  const Scene& s = scene();
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    auto h = w.world.raycast(s.rays[i]);
    hits += h.has_value();
    benchmark::DoNotOptimize(h);
    i = (i + 1) & (kRays - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["hit_fraction"] = double(hits) / double(std::max<int64_t>(1, state.iterations()));
  state.counters["tree_height"] = w.world.broadPhase().height();
}
BENCHMARK(BM_WorldRaycast_Ours);

// One step of motion (the same for both worlds): 10% of dynamic bodies nudged, 0.5% teleported.
struct Motion {
  std::mt19937 rng{7};
  std::uniform_real_distribution<float> u{-1.0f, 1.0f};
  std::uniform_int_distribution<int> pick{0, kBodies - 1};
  template <class Apply>
  void step(std::vector<Transform>& current, Apply&& apply) {
    for (int k = 0; k < kBodies / 10; ++k) {
      int i = pick(rng);
      if (!scene().dynamic[i]) continue;
      current[i].translation += 0.05f * glm::vec3(u(rng), u(rng), u(rng));
      if (k % 20 == 0) current[i].translation = 0.5f * kCube * glm::vec3(u(rng), u(rng), u(rng));
      apply(i, current[i]);
    }
  }
};

void BM_WorldPairsStep_Ours(benchmark::State& state) {
  OurWorld w;
  w.world.updatePairs();
  std::vector<Transform> current = scene().transforms;
  Motion motion;
  for (auto _ : state) {
    motion.step(current, [&](int i, const Transform& t) { w.world.setTransform(w.ids[i], t); });
    w.world.updatePairs();
    benchmark::DoNotOptimize(w.world.pairs().data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["pairs"] = double(w.world.pairs().size());
}
BENCHMARK(BM_WorldPairsStep_Ours)->Unit(benchmark::kMillisecond);

void BM_WorldExactPairs_Ours(benchmark::State& state) {
  static OurWorld w;
  std::vector<BodyPair> pairs;
  for (auto _ : state) {
    pairs.clear();
    w.world.overlappingPairs(pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["pairs"] = double(pairs.size());
}
BENCHMARK(BM_WorldExactPairs_Ours)->Unit(benchmark::kMillisecond);

#if SPHEREMESH_HAVE_BULLET

using fixtures::bt;

struct BulletWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btMultiSphereShape>> parts;
  std::vector<std::unique_ptr<btCompoundShape>> compounds;
  btCollisionShape* shapes[3] = {};
  std::vector<std::unique_ptr<btCollisionObject>> objects;

  static btTransform toBt(const Transform& t) {
    btTransform x;
    x.setOrigin(bt(t.translation));
    x.setRotation(btQuaternion(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w));
    return x;
  }
  BulletWorld() {
    const Scene& s = scene();
    for (int k = 0; k < 3; ++k) {
      const auto& prims = s.shapes[k].primitives();
      if (prims.size() == 1) {
        parts.push_back(fixtures::multiSphere(prims[0]));
        shapes[k] = parts.back().get();
      } else {
        compounds.push_back(std::make_unique<btCompoundShape>());
        btTransform id;
        id.setIdentity();
        for (const Primitive& p : prims) {
          parts.push_back(fixtures::multiSphere(p));
          compounds.back()->addChildShape(id, parts.back().get());
        }
        shapes[k] = compounds.back().get();
      }
    }
    for (int i = 0; i < kBodies; ++i) {
      auto o = std::make_unique<btCollisionObject>();
      o->setCollisionShape(shapes[s.kind[i]]);
      o->setWorldTransform(toBt(s.transforms[i]));
      if (s.dynamic[i]) {
        world.addCollisionObject(o.get(), btBroadphaseProxy::DefaultFilter,
                                 btBroadphaseProxy::AllFilter);
      } else {
        o->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
        world.addCollisionObject(o.get(), btBroadphaseProxy::StaticFilter,
                                 btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      }
      objects.push_back(std::move(o));
    }
    world.updateAabbs();
    broadphase.calculateOverlappingPairs(&dispatcher);
  }
  float raycast(const Ray& r) {
    btVector3 from = bt(r.origin), to = bt(r.origin + r.maxDistance * r.direction);
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    world.rayTest(from, to, cb);
    return cb.hasHit() ? cb.m_closestHitFraction * r.maxDistance : INFINITY;
  }
};

void BM_WorldRaycast_Bullet(benchmark::State& state) {
  static BulletWorld w;
  static OurWorld ours;
  const Scene& s = scene();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.raycast(s.rays[i]));
    i = (i + 1) & (kRays - 1);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  size_t disagree = 0, falseHits = 0, missed = 0;
  double worst = 0.0;
  for (size_t k = 0; k < 1024; ++k) {
    float tb = w.raycast(s.rays[k]);
    auto h = ours.world.raycast(s.rays[k]);
    if (std::isfinite(tb) && !h) ++falseHits;
    if (!std::isfinite(tb) && h) ++missed;
    if (std::isfinite(tb) && h) {
      worst = std::max(worst, double(std::abs(tb - h->hit.distance)));
      disagree += std::abs(tb - h->hit.distance) > 0.01f;
    }
  }
  state.counters["false_hits"] = double(falseHits);
  state.counters["missed_hits"] = double(missed);
  state.counters["off_by_1cm"] = double(disagree);
  state.counters["err_vs_exact"] = worst;
}
BENCHMARK(BM_WorldRaycast_Bullet);

void BM_WorldPairsStep_Bullet(benchmark::State& state) {
  BulletWorld w;
  std::vector<Transform> current = scene().transforms;
  Motion motion;
  for (auto _ : state) {
    motion.step(current, [&](int i, const Transform& t) {
      w.objects[i]->setWorldTransform(BulletWorld::toBt(t));
      w.world.updateSingleAabb(w.objects[i].get());
    });
    w.broadphase.calculateOverlappingPairs(&w.dispatcher);
    benchmark::DoNotOptimize(w.broadphase.getOverlappingPairCache()->getNumOverlappingPairs());
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["pairs"] =
      double(w.broadphase.getOverlappingPairCache()->getNumOverlappingPairs());
}
BENCHMARK(BM_WorldPairsStep_Bullet)->Unit(benchmark::kMillisecond);

#endif

}  // namespace

BENCHMARK_MAIN();
