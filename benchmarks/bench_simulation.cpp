// Simulation speed: the demo cloth (64 x 64 particles, 10 substeps) on the 60-primitive dome
// sphere-mesh, and a pile of 1000 five-primitive sphere-mesh bodies, per 1/60 s step on one
// core; Bullet's rigid bodies on the same pile (compounds of two-sphere btMultiSphereShapes) side
// by side. Each benchmark warms up first (the cloth lands on the dome, the pile starts to
// collide) so the timed steps are in contact. Bullet's btSoftBody cloth (same grid, stretch,
// diagonal shear and distance-2 bending links, same mass) falls on the same dome as a compound of
// 60 btMultiSphereShapes, the same solid primitive for primitive, at 10 position iterations per
// 1/60 s step: issue 6 reports that its default of 1 explodes.

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "../demos/scenes.h"
#include "spheremesh/pair_query.h"

#ifdef SPHEREMESH_HAVE_BULLET
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <initializer_list>
#endif

namespace sm = spheremesh;

namespace {

// Hub and five spokes: a star of 5 round cones, each body about 0.5 m across.
sm::SphereMesh starMesh() {
  sm::SphereMesh m;
  m.spheres.push_back({{0, 0, 0}, 0.07f});
  const float pi = std::numbers::pi_v<float>;
  for (int i = 0; i < 5; ++i) {
    float a = 2 * pi * i / 5;
    float y = i % 2 ? 0.06f : -0.06f;
    m.spheres.push_back({{0.22f * std::cos(a), y, 0.22f * std::sin(a)}, 0.04f});
    m.segments.push_back({0, uint32_t(i + 1)});
  }
  return m;
}

glm::vec3 pilePosition(int i) {
  int x = i % 10, z = (i / 10) % 10, y = i / 100;
  return {-2.0f + 0.45f * x + 0.02f * (y % 3), 0.3f + 0.4f * y, -2.0f + 0.45f * z};
}

void BM_ClothOnSphereMesh(benchmark::State& state) {
  sm::demo::SceneSettings s;
  s.clothResolution = uint32_t(state.range(0));
  sm::PhysicsWorld world(sm::demo::worldSettings(s));
  sm::demo::buildScene(world, sm::demo::Scene::Cloth, s);
  for (int i = 0; i < 45; ++i) world.step();  // 0.75 s: on the dome
  for (auto _ : state) world.step();
  float lowest = INFINITY, highest = -INFINITY;
  for (glm::vec3 p : world.cloth({0}).particles.position) {
    lowest = std::min(lowest, p.y);
    highest = std::max(highest, p.y);
  }
  state.counters["lowest_y"] = lowest;
  state.counters["highest_y"] = highest;
  state.counters["particles"] = double(s.clothResolution * s.clothResolution);
  state.counters["contacts"] = world.stats().particleContacts;
  state.SetLabel("10 substeps, 60-primitive dome");
}
BENCHMARK(BM_ClothOnSphereMesh)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->Iterations(60);

void BM_AnimatedClothOnSphereMesh(benchmark::State& state) {
  sm::demo::SceneSettings s;
  sm::PhysicsWorld world(sm::demo::worldSettings(s));
  sm::demo::buildScene(world, sm::demo::Scene::AnimatedCloth, s);
  for (int i = 0; i < 45; ++i) world.step();
  for (auto _ : state) world.step();
  state.counters["contacts"] = world.stats().particleContacts;
}
BENCHMARK(BM_AnimatedClothOnSphereMesh)->Unit(benchmark::kMillisecond)->Iterations(60);

// The pile of BM_RigidPile, built and warmed up the same way, each star with a rolling
// resistance arm of @p rollingResistance (m).
void buildPile(sm::PhysicsWorld& world, int n, const std::shared_ptr<const sm::Shape>& shape,
               int warmUp = 60, float rollingResistance = 0.0f) {
  for (int i = 0; i < n; ++i) {
    sm::RigidBodyDef d;
    d.shape = shape;
    d.position = pilePosition(i);
    d.orientation = glm::angleAxis(0.7f * i, glm::normalize(glm::vec3(1, 2, 3)));
    d.density = 500.0f;
    d.rollingResistance = rollingResistance;
    world.createBody(d);
  }
  for (int i = 0; i < warmUp; ++i) world.step();  // 60: 1 s, the lower layers have landed
}

// Steps a pile of @p n stars (buildPile(): @p warmUp steps first, arms of @p rollingResistance)
// once per iteration, and reports its contacts and awake bodies.
void stepPile(benchmark::State& state, int n, int warmUp, float rollingResistance) {
  sm::PhysicsWorld world;
  auto shape = std::make_shared<const sm::Shape>(starMesh());
  buildPile(world, n, shape, warmUp, rollingResistance);
  for (auto _ : state) world.step();
  state.counters["contacts"] = world.stats().rigidContacts;
  state.counters["awake"] = world.stats().awakeBodies;
}

void BM_RigidPile(benchmark::State& state) {
  stepPile(state, int(state.range(0)), 60, 0.0f);
}
BENCHMARK(BM_RigidPile)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(30);

// BM_RigidPile with a 0.5 mm rolling-resistance arm on every star: what the remedy for piles
// that rock for good costs while the pile is awake (benchmarks/README.md, "Pile, ninth round").
void BM_RigidPileRolling(benchmark::State& state) {
  stepPile(state, int(state.range(0)), 60, 0.0005f);
}
BENCHMARK(BM_RigidPileRolling)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(30);

// The same pile over its life, after @p warm-up steps: 0 (the layers still falling apart from
// each other) and 300 (5 s: landed, and asleep, its one island, since between 4 and 5 s; until
// static friction's references were carried from step to step it crept on at a few mm/s and
// never slept).
void BM_RigidPileAfter(benchmark::State& state) {
  stepPile(state, 1000, int(state.range(0)), 0.0f);
}
BENCHMARK(BM_RigidPileAfter)->Arg(0)->Arg(300)->Unit(benchmark::kMillisecond)->Iterations(30);

// What BM_RigidPile's steps do to the pile, so that speed-ups that change the contacts can be
// checked for penetration: over the same 30 steps, the deepest overlap of any two bodies (exact
// primitive-pair distance, pair_query.h) after each step, its largest and mean value, and the
// deepest overlap of any body with the ground, in mm; the mean height of the centres at the
// end. The time is that of the check, not of the steps.
void BM_RigidPileOverlap(benchmark::State& state) {
  const int n = int(state.range(0));
  sm::PhysicsWorld world;
  auto shape = std::make_shared<const sm::Shape>(starMesh());
  buildPile(world, n, shape);
  std::vector<sm::ShapeInstance> placed(n);
  double deepestPair = 0.0, meanDeepestPair = 0.0, deepestGround = 0.0;
  int steps = 0;
  for (auto _ : state) {
    world.step();
    ++steps;
    double deepest = 0.0;
    for (int i = 0; i < n; ++i) {
      const sm::RigidBody& b = world.body({uint32_t(i)});
      placed[i] = {b.shape.get(), {b.orientation, b.shapeToWorld(glm::vec3(0.0f)), 1.0f}};
      for (const sm::Sphere& s : shape->mesh().spheres)
        deepestGround = std::max(deepestGround, double(s.radius - b.shapeToWorld(s.center).y));
    }
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const sm::RigidBody &a = world.body({uint32_t(i)}), &b = world.body({uint32_t(j)});
        if (glm::length(a.position - b.position) > a.boundingRadius + b.boundingRadius) continue;
        if (auto d = sm::distance(placed[i], placed[j], 0.0f))
          deepest = std::max(deepest, -double(d->pair.distance));
      }
    deepestPair = std::max(deepestPair, deepest);
    meanDeepestPair += deepest;
  }
  double height = 0.0;
  for (int i = 0; i < n; ++i) height += world.body({uint32_t(i)}).position.y / n;
  state.counters["deepest_pair_mm"] = 1e3 * deepestPair;
  state.counters["mean_deepest_pair_mm"] = 1e3 * meanDeepestPair / std::max(steps, 1);
  state.counters["deepest_ground_mm"] = 1e3 * deepestGround;
  state.counters["mean_height_m"] = height;
}
BENCHMARK(BM_RigidPileOverlap)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(30);

#ifdef SPHEREMESH_HAVE_BULLET
// Bullet's pile: @p n bodies, timed after @p warmUp steps.
void bulletRigidPile(benchmark::State& state, int n, int warmUp) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, -9.81f, 0));
  btStaticPlaneShape ground(btVector3(0, 1, 0), 0);
  btRigidBody groundBody(0, nullptr, &ground);
  world.addRigidBody(&groundBody);
  sm::SphereMesh m = starMesh();
  std::vector<std::unique_ptr<btMultiSphereShape>> parts;
  btCompoundShape compound;
  for (const sm::Segment& s : m.segments) {
    btVector3 pos[2] = {
        btVector3(m.spheres[s.a].center.x, m.spheres[s.a].center.y, m.spheres[s.a].center.z),
        btVector3(m.spheres[s.b].center.x, m.spheres[s.b].center.y, m.spheres[s.b].center.z)};
    btScalar radii[2] = {m.spheres[s.a].radius, m.spheres[s.b].radius};
    parts.push_back(std::make_unique<btMultiSphereShape>(pos, radii, 2));
    btTransform t;
    t.setIdentity();
    compound.addChildShape(t, parts.back().get());
  }
  btScalar mass = 1.0f;
  btVector3 inertia;
  compound.calculateLocalInertia(mass, inertia);
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  for (int i = 0; i < n; ++i) {
    glm::vec3 p = pilePosition(i);
    glm::quat q = glm::angleAxis(0.7f * i, glm::normalize(glm::vec3(1, 2, 3)));
    btTransform t(btQuaternion(q.x, q.y, q.z, q.w), btVector3(p.x, p.y, p.z));
    states.push_back(std::make_unique<btDefaultMotionState>(t));
    btRigidBody::btRigidBodyConstructionInfo info(mass, states.back().get(), &compound, inertia);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(bodies.back().get());
  }
  for (int i = 0; i < warmUp; ++i) world.stepSimulation(1.0f / 60.0f, 1, 1.0f / 60.0f);
  for (auto _ : state) world.stepSimulation(1.0f / 60.0f, 1, 1.0f / 60.0f);
  for (auto& b : bodies) world.removeRigidBody(b.get());
  world.removeRigidBody(&groundBody);
}
void BM_BulletRigidPile(benchmark::State& state) {
  bulletRigidPile(state, int(state.range(0)), 60);
}
BENCHMARK(BM_BulletRigidPile)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(30);

void BM_BulletRigidPileAfter(benchmark::State& state) {
  bulletRigidPile(state, 1000, int(state.range(0)));
}
BENCHMARK(BM_BulletRigidPileAfter)->Arg(0)->Arg(300)->Unit(benchmark::kMillisecond)->Iterations(30);

void BM_BulletClothOnCompound(benchmark::State& state) {
  const int n = int(state.range(0));
  const int iterations = int(state.range(1));
  const float voxel = float(state.range(2)) * 1e-3f;  // sparse distance field voxel, mm
  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, -9.81f, 0));
  btSoftBodyWorldInfo& info = world.getWorldInfo();
  info.m_gravity = btVector3(0, -9.81f, 0);
  info.m_sparsesdf.Initialize();
  // Its collision samples the rigid shapes into a sparse distance field; the default 0.25 m
  // voxels are coarser than the 0.13-0.16 m thick dome and let the cloth fall through it
  // (lowest_y and highest_y show where the cloth ends up).
  info.m_sparsesdf.setDefaultVoxelsz(voxel);
  info.m_sparsesdf.Reset();
  btStaticPlaneShape ground(btVector3(0, 1, 0), 0);
  btRigidBody groundBody(0, nullptr, &ground);
  world.addRigidBody(&groundBody);
  // The dome, primitive for primitive: btMultiSphereShape is the convex hull of its spheres,
  // so three spheres make exactly our wedge and two our round cone.
  sm::SphereMesh m = sm::demo::domeMesh();
  std::vector<std::unique_ptr<btMultiSphereShape>> parts;
  btCompoundShape dome;
  auto add = [&](std::initializer_list<uint32_t> corners) {
    btVector3 pos[3];
    btScalar radii[3];
    int k = 0;
    for (uint32_t c : corners) {
      pos[k] = btVector3(m.spheres[c].center.x, m.spheres[c].center.y, m.spheres[c].center.z);
      radii[k++] = m.spheres[c].radius;
    }
    parts.push_back(std::make_unique<btMultiSphereShape>(pos, radii, k));
    btTransform t;
    t.setIdentity();
    dome.addChildShape(t, parts.back().get());
  };
  for (const sm::Triangle& t : m.triangles) add({t.a, t.b, t.c});
  for (const sm::Segment& s : m.segments) add({s.a, s.b});
  btRigidBody domeBody(0, nullptr, &dome);
  world.addRigidBody(&domeBody);
  // The demo cloth: makeGridCloth({-1, 1.4, -1}, {2, 0, 0}, {0, 0.05, 2}, n, n), 0.2 kg/m^2.
  btSoftBody* cloth = btSoftBodyHelpers::CreatePatch(
      info, btVector3(-1, 1.4f, -1), btVector3(1, 1.4f, -1), btVector3(-1, 1.45f, 1),
      btVector3(1, 1.45f, 1), n, n, 0, true);
  cloth->getCollisionShape()->setMargin(0.01f);  // thickness 0.02
  cloth->generateBendingConstraints(2, cloth->appendMaterial());
  cloth->m_cfg.piterations = iterations;
  cloth->m_cfg.kDF = 0.5f;
  cloth->setTotalMass(0.2f * 2.0f * 2.0f);
  world.addSoftBody(cloth);
  for (int i = 0; i < 45; ++i) world.stepSimulation(1.0f / 60.0f, 1, 1.0f / 60.0f);
  for (auto _ : state) world.stepSimulation(1.0f / 60.0f, 1, 1.0f / 60.0f);
  // Sanity of the result: a cloth resting on the dome stays between the ground and 1.5 m.
  float lowest = INFINITY, highest = -INFINITY;
  for (int i = 0; i < cloth->m_nodes.size(); ++i) {
    float y = cloth->m_nodes[i].m_x.y();
    if (!std::isfinite(y)) y = NAN;
    lowest = std::min(lowest, y);
    highest = std::max(highest, y);
  }
  state.counters["lowest_y"] = lowest;
  state.counters["highest_y"] = highest;
  state.counters["links"] = cloth->m_links.size();
  world.removeSoftBody(cloth);
  delete cloth;
  world.removeRigidBody(&domeBody);
  world.removeRigidBody(&groundBody);
}
BENCHMARK(BM_BulletClothOnCompound)
    ->ArgNames({"n", "piterations", "voxel_mm"})
    ->Args({64, 10, 25})
    ->Args({64, 10, 250})
    ->Args({64, 1, 25})
    ->Args({32, 10, 25})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(60);
#endif

}  // namespace

BENCHMARK_MAIN();
