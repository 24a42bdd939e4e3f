// Simulation speed: the demo cloth (64 x 64 particles, 10 substeps) on the 60-primitive dome
// sphere-mesh, and a pile of 1000 five-primitive sphere-mesh bodies, per 1/60 s step on one
// core; Bullet's rigid bodies on the same pile (compounds of two-sphere btMultiSphereShapes) side
// by side. Each benchmark warms up first (the cloth lands on the dome, the pile starts to
// collide) so the timed steps are in contact. Bullet's soft-body cloth is not here: the
// benchmarks' CMakeLists links BulletDynamics, BulletCollision and LinearMath only.

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "../demos/scenes.h"

#ifdef SPHEREMESH_HAVE_BULLET
#include <btBulletDynamicsCommon.h>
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

void BM_RigidPile(benchmark::State& state) {
  const int n = int(state.range(0));
  sm::PhysicsWorld world;
  auto shape = std::make_shared<const sm::Shape>(starMesh());
  for (int i = 0; i < n; ++i) {
    sm::RigidBodyDef d;
    d.shape = shape;
    d.position = pilePosition(i);
    d.orientation = glm::angleAxis(0.7f * i, glm::normalize(glm::vec3(1, 2, 3)));
    d.density = 500.0f;
    world.createBody(d);
  }
  for (int i = 0; i < 60; ++i) world.step();  // 1 s: the lower layers have landed
  for (auto _ : state) world.step();
  state.counters["contacts"] = world.stats().rigidContacts;
  state.counters["awake"] = world.stats().awakeBodies;
}
BENCHMARK(BM_RigidPile)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(30);

#ifdef SPHEREMESH_HAVE_BULLET
void BM_BulletRigidPile(benchmark::State& state) {
  const int n = int(state.range(0));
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
  for (int i = 0; i < 60; ++i) world.stepSimulation(1.0f / 60.0f, 1, 1.0f / 60.0f);
  for (auto _ : state) world.stepSimulation(1.0f / 60.0f, 1, 1.0f / 60.0f);
  for (auto& b : bodies) world.removeRigidBody(b.get());
  world.removeRigidBody(&groundBody);
}
BENCHMARK(BM_BulletRigidPile)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(30);
#endif

}  // namespace

BENCHMARK_MAIN();
