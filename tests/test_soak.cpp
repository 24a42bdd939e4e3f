// Simulation soak (issue: reliability): the demo scenes (demos/scenes.h) stepped 100,000 times
// each (about 28 minutes of simulated time at 60 Hz), with floating-point exceptions trapped
// (gtest_fp_main.cpp). Every 500 steps: every position and velocity finite, nothing below the
// ground or flung away, and the energy bounded:
//  - cloth falling on the static dome and rigid pile: no energy source, so kinetic + potential
//    energy never exceeds its value at the start (plus 1% for the speculative contacts' slop);
//  - cloth heaved by the animated collider: energy comes in through the collider, so it is
//    bounded by a multiple of the largest value seen in the first animation cycles instead.
// Each soak ends by checking that two runs of its first 2,000 steps agree bit for bit.
//
// SPHEREMESH_SOAK_STEPS overrides the step count (scripts/test.sh gives the sanitizer build
// fewer, where every step costs ten times as much).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "../demos/scenes.h"

namespace sm = spheremesh;

namespace {

int soakSteps() {
  if (const char* env = std::getenv("SPHEREMESH_SOAK_STEPS")) return std::max(1000, std::atoi(env));
  return 100000;
}

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Scene sizes: small enough that 100k steps take seconds, big enough to keep contacts busy.
sm::demo::SceneSettings soakScene() {
  sm::demo::SceneSettings s;
  s.clothResolution = 12;
  s.bodyCount = 12;
  s.substeps = 4;
  return s;
}

// Checks the state of @p world: finite, inside a generous box around the scene. Returns false
// (after reporting) on the first problem.
bool stateIsSane(const sm::PhysicsWorld& world, uint64_t step) {
  for (size_t i = 0; i < world.bodyCount(); ++i) {
    const sm::RigidBody& b = world.body(sm::RigidBodyId{uint32_t(i)});
    if (!finite(b.position) || !finite(b.linearVelocity) || !finite(b.angularVelocity)) {
      ADD_FAILURE() << "body " << i << " not finite at step " << step;
      return false;
    }
    if (b.type == sm::RigidBodyType::Dynamic &&
        (b.position.y < -0.5f || glm::length(b.position) > 50.0f)) {
      ADD_FAILURE() << "body " << i << " left the scene at step " << step << ": (" << b.position.x
                    << ", " << b.position.y << ", " << b.position.z << ")";
      return false;
    }
  }
  for (size_t c = 0; c < world.clothCount(); ++c) {
    const sm::Particles& p = world.cloth(sm::ClothId{uint32_t(c)}).particles;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!finite(p.position[i]) || !finite(p.velocity[i])) {
        ADD_FAILURE() << "cloth particle " << i << " not finite at step " << step;
        return false;
      }
      if (p.position[i].y < -0.5f || glm::length(p.position[i]) > 50.0f) {
        ADD_FAILURE() << "cloth particle " << i << " left the scene at step " << step;
        return false;
      }
    }
  }
  return true;
}

uint64_t hashAfter(sm::demo::Scene scene, int steps) {
  const sm::demo::SceneSettings s = soakScene();
  sm::PhysicsWorld world(sm::demo::worldSettings(s));
  sm::demo::buildScene(world, scene, s);
  for (int i = 0; i < steps; ++i) world.step();
  return world.stateHash();
}

// Runs @p scene for soakSteps(); with @p energyCap > 0 the total energy must stay below the
// start's value times (1 + energyCap); with @p energyCap < 0 below -energyCap times the
// largest value of the first 600 steps.
void soak(sm::demo::Scene scene, double energyCap) {
  const sm::demo::SceneSettings s = soakScene();
  sm::PhysicsWorld world(sm::demo::worldSettings(s));
  sm::demo::buildScene(world, scene, s);
  const double e0 = world.kineticEnergy() + world.potentialEnergy();
  // Potential energy is -m g . x (zero at y = 0): energies are compared above the lowest
  // possible value, that of everything resting at y = 0, which is 0.
  ASSERT_GT(e0, 0.0);
  double early = e0, highest = e0, last = e0;
  const int steps = soakSteps();
  for (int i = 1; i <= steps; ++i) {
    world.step();
    if (i % 500 != 0 && i != 600) continue;
    ASSERT_TRUE(stateIsSane(world, uint64_t(i)));
    const double e = world.kineticEnergy() + world.potentialEnergy();
    ASSERT_TRUE(std::isfinite(e)) << "energy not finite at step " << i;
    if (i <= 600) early = std::max(early, e);
    highest = std::max(highest, e);
    last = e;
    const double cap = energyCap > 0.0 ? e0 * (1.0 + energyCap) : -energyCap * early;
    ASSERT_LE(e, cap) << "energy grew at step " << i << " (start " << e0 << " J)";
  }
  std::printf("%d steps: energy start %.4g J, highest %.4g J, end %.4g J\n", steps, e0, highest,
              last);
  EXPECT_EQ(hashAfter(scene, 2000), hashAfter(scene, 2000)) << "not deterministic";
}

TEST(Soak, ClothOnTheDomeStaysFiniteWithEnergyBounded) {
  soak(sm::demo::Scene::Cloth, 0.01);
}

TEST(Soak, ClothOnTheAnimatedColliderStaysFiniteWithEnergyBounded) {
  soak(sm::demo::Scene::AnimatedCloth, -4.0);
}

TEST(Soak, RigidPileStaysFiniteWithEnergyBounded) {
  soak(sm::demo::Scene::Rigid, 0.01);
}

}  // namespace
