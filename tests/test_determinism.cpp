// Determinism: the demo scenes (demos/scenes.h, GL-free) give bit-identical states on every run;
// the hash of the state after N steps is pinned, so any change to the simulation's arithmetic or
// order shows up here (update the constants deliberately when it is meant to change).

#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "../demos/scenes.h"

namespace sm = spheremesh;

namespace {

uint64_t run(sm::demo::Scene scene, int steps) {
  sm::demo::SceneSettings s;
  s.clothResolution = 16;
  s.bodyCount = 20;
  sm::PhysicsWorld world(sm::demo::worldSettings(s));
  sm::demo::buildScene(world, scene, s);
  for (int i = 0; i < steps; ++i) world.step();
  return world.stateHash();
}

}  // namespace

TEST(Determinism, ClothSceneHashIsPinned) {
  uint64_t a = run(sm::demo::Scene::Cloth, 90), b = run(sm::demo::Scene::Cloth, 90);
  std::printf("cloth hash %016llx\n", (unsigned long long)a);
  EXPECT_EQ(a, b);
  // Re-pinned: the cloth's solver positions relative to a particle of it (Cloth::scratchOrigin).
  EXPECT_EQ(a, 0xd5b4468bff988bb4ull);
}

TEST(Determinism, AnimatedClothSceneHashIsPinned) {
  uint64_t a = run(sm::demo::Scene::AnimatedCloth, 90);
  uint64_t b = run(sm::demo::Scene::AnimatedCloth, 90);
  std::printf("animated cloth hash %016llx\n", (unsigned long long)a);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, 0xa4ed9a3298ace8ffull);  // re-pinned likewise
}

TEST(Determinism, RigidSceneHashIsPinned) {
  uint64_t a = run(sm::demo::Scene::Rigid, 120), b = run(sm::demo::Scene::Rigid, 120);
  std::printf("rigid hash %016llx\n", (unsigned long long)a);
  EXPECT_EQ(a, b);
  // Re-pinned: a body's velocity from its summed moves in the substep instead of the change of
  // its position (which lost a small move's digits far from the origin).
  EXPECT_EQ(a, 0x55f8f49de22a4ea9ull);
}

TEST(Determinism, DifferentInputGivesADifferentHash) {
  EXPECT_NE(run(sm::demo::Scene::Cloth, 10), run(sm::demo::Scene::Cloth, 11));
}
