// PhysicsWorld::shiftOrigin(): the same world in coordinates moved by a shift. Oracles: the same
// scene stepped without the shift (every position then differs by the shift, up to the rounding
// of the subtraction), and the exact motion of a coasting body.
// Degenerate cases: a non-finite shift (rejected, nothing moved); a shift with a component along
// the ground normal (the ground moves with it); a sleeping body (stays asleep where it was).

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/deforming_shape.h"
#include "spheremesh/error.h"
#include "spheremesh/physics_world.h"

#include "body_shapes.h"

namespace sm = spheremesh;

namespace {

using sm::test::slabMesh;
using sm::test::sphere;

// A dynamic ball of radius 0.1 m at @p position.
sm::RigidBodyId ball(sm::PhysicsWorld& w, glm::vec3 position) {
  sm::RigidBodyDef d;
  d.shape = sphere(0.1f);
  d.position = position;
  return w.createBody(d);
}

// The ground tilted 15 degrees, rising towards -x (below the friction angle, atan 0.6 = 31
// degrees), with a slab at rest on it and another on a static slab tilted the same way (both
// held by static friction, their references carried from step to step), a ball rolling down
// it, a ball pushed along +z by a deforming slab sweeping into it, and a cloth falling onto a
// static ball.
const glm::quat kTilt = glm::angleAxis(glm::radians(-15.0f), glm::vec3(0, 0, 1));

sm::PhysicsSettings tiltedGround() {
  sm::PhysicsSettings s;
  s.groundNormal = kTilt * glm::vec3(0, 1, 0);
  return s;
}

// The point of the tilted ground above or below (x, 0, z), raised by @p up along its normal.
glm::vec3 onGround(float x, float z, float up) {
  const glm::vec3 n = kTilt * glm::vec3(0, 1, 0);
  return glm::vec3(x, -x * n.x / n.y, z) + up * n;
}

struct Scene {
  sm::RigidBodyId incline, slabOnIncline, slabOnGround, rolling, pushed, post;
  sm::ClothId cloth;
  sm::ColliderId sweeper;
};

Scene build(sm::PhysicsWorld& w) {
  Scene s;
  sm::RigidBodyDef d;
  d.type = sm::RigidBodyType::Static;
  d.shape = std::make_shared<const sm::Shape>(slabMesh(1.2f, 0.8f, 0.05f));
  d.position = {0.0f, 0.8f, -1.5f};
  d.orientation = kTilt;
  s.incline = w.createBody(d);
  d.type = sm::RigidBodyType::Dynamic;
  d.shape = std::make_shared<const sm::Shape>(slabMesh(0.4f, 0.3f, 0.05f));
  d.position += kTilt * glm::vec3(0.0f, 0.105f, 0.0f);
  d.allowSleep = false;
  s.slabOnIncline = w.createBody(d);
  d.position = onGround(0.8f, -0.5f, 0.0505f);
  s.slabOnGround = w.createBody(d);
  d.orientation = glm::quat(1, 0, 0, 0);
  d.shape = sphere(0.1f);
  d.position = onGround(-0.5f, 1.2f, 0.101f);
  s.rolling = w.createBody(d);
  d.position = onGround(0.0f, 0.4f, 0.101f);
  s.pushed = w.createBody(d);
  d.type = sm::RigidBodyType::Static;
  d.shape = sphere(0.3f);
  d.position = {-1.5f, 0.9f, 0.0f};
  s.post = w.createBody(d);
  sm::ClothDef cloth = sm::makeGridCloth({-1.9f, 1.5f, -0.4f}, {0.8f, 0, 0}, {0, 0, 0.8f}, 12, 12);
  cloth.thickness = 0.02f;
  s.cloth = w.createCloth(cloth);
  // A low slab sweeping from z = 0 to z = 2 over 2 s: its leading edge (z = 0.28 at the start)
  // meets the ball within the first steps and pushes it on from behind.
  sm::SphereMesh sweep = slabMesh(0.6f, 0.4f, 0.08f);
  for (sm::Sphere& sp : sweep.spheres) sp.center += onGround(0.1f, 0.0f, 0.08f);
  std::vector<sm::SphereKeyframe> keys{{0.0f, sweep.spheres}, {2.0f, sweep.spheres}};
  for (sm::Sphere& sp : keys[1].spheres) sp.center.z += 2.0f;
  sm::DeformingColliderDef c;
  c.animation = std::make_shared<const sm::DeformingShape>(sweep, std::move(keys), false);
  s.sweeper = w.createDeformingCollider(c);
  return s;
}

}  // namespace

// The scene stepped 30 steps, shifted by (2.5, -0.75, 1.25) (the tilted ground moves with it),
// then 45 more, against the same scene stepped 75 steps unshifted: each body, particle and
// collider sphere is where the unshifted one is, minus the shift, within 1e-4 m for the bodies
// (3e-5 measured), 5 mm for the cloth (0.55 mm: its folds amplify the shift's rounding) and 1e-5
// m for the collider (1.1e-7), and the velocities within 3e-4 m/s (5.2e-5) and orientations
// within 1e-3 (1.7e-4, quaternion difference) agree. The slabs at rest move less
// than 2e-6 m (about 1.5e-7): with the friction references left behind, the one on the ground
// read its carried reference as a slide and slipped 8e-6 m.
TEST(OriginShift, ShiftedWorldMovesAsTheUnshiftedOne) {
  const glm::vec3 shift(2.5f, -0.75f, 1.25f);
  sm::PhysicsWorld plain(tiltedGround()), shifted(tiltedGround());
  const Scene a = build(plain), b = build(shifted);
  for (int i = 0; i < 30; ++i) {
    plain.step();
    shifted.step();
  }
  const glm::vec3 inclineSlabBefore = shifted.body(b.slabOnIncline).position;
  const glm::vec3 groundSlabBefore = shifted.body(b.slabOnGround).position;
  const glm::vec3 previousBefore = shifted.body(b.rolling).previousPosition;
  const glm::vec3 particlePreviousBefore = shifted.cloth(b.cloth).particles.previous[7];
  shifted.shiftOrigin(shift);
  // (The next step overwrites these before reading them; shifted all the same.)
  EXPECT_EQ(shifted.body(b.rolling).previousPosition, previousBefore - shift);
  EXPECT_EQ(shifted.cloth(b.cloth).particles.previous[7], particlePreviousBefore - shift);
  EXPECT_FLOAT_EQ(shifted.settings().groundHeight, -glm::dot(tiltedGround().groundNormal, shift));
  for (int i = 0; i < 45; ++i) {
    plain.step();
    shifted.step();
  }
  for (auto [ia, ib] : {std::pair{a.slabOnIncline, b.slabOnIncline},
                        std::pair{a.slabOnGround, b.slabOnGround}, std::pair{a.rolling, b.rolling},
                        std::pair{a.pushed, b.pushed}, std::pair{a.post, b.post}}) {
    const sm::RigidBody &pa = plain.body(ia), &pb = shifted.body(ib);
    EXPECT_LT(glm::distance(pb.position + shift, pa.position), 1e-4f) << "body " << ia.index;
    EXPECT_LT(glm::distance(pb.linearVelocity, pa.linearVelocity), 3e-4f) << "body " << ia.index;
    EXPECT_LT(glm::length(pb.orientation - pa.orientation), 1e-3f) << "body " << ia.index;
  }
  EXPECT_LT(glm::distance(shifted.body(b.slabOnIncline).position + shift, inclineSlabBefore),
            2e-6f);
  EXPECT_LT(glm::distance(shifted.body(b.slabOnGround).position + shift, groundSlabBefore), 2e-6f);
  // The ball rolled down the slope and the sweeper pushed the other one along +z.
  EXPECT_GT(plain.body(a.rolling).position.x, 0.3f);
  EXPECT_GT(plain.body(a.pushed).position.z, 0.6f);
  const auto &ca = plain.cloth(a.cloth).particles, &cb = shifted.cloth(b.cloth).particles;
  float worst = 0.0f;
  for (size_t i = 0; i < ca.size(); ++i)
    worst = std::max(worst, glm::distance(cb.position[i] + shift, ca.position[i]));
  EXPECT_LT(worst, 5e-3f);
  // The cloth lies on the post (its top at 1.2 m; the ground below it at 0.4 m).
  EXPECT_GT(ca.position[ca.size() / 2 + 6].y, 1.0f);
  const auto &sa = plain.collider(a.sweeper).spheres, &sb = shifted.collider(b.sweeper).spheres;
  for (size_t i = 0; i < sa.size(); ++i)
    EXPECT_LT(glm::distance(sb[i].center + shift, sa[i].center), 1e-5f);
}

// A body coasting at 0.01 m/s 1 km from the origin (no gravity, no ground): a float position
// there steps by 6e-5 m, more than its 1.7e-5 m a substep, so it only moves once the origin is
// brought to it. Oracle: x = v t.
TEST(OriginShift, BodyFarOutMovesExactlyOnceTheOriginIsNearIt) {
  sm::PhysicsSettings settings;
  settings.gravity = glm::vec3(0.0f);
  settings.groundPlane = false;
  sm::PhysicsWorld w(settings);
  sm::RigidBodyDef d;
  d.shape = sphere(0.1f);
  d.position = {1000.0f, 0.0f, 0.0f};
  d.linearVelocity = {0.01f, 0.0f, 0.0f};
  d.allowSleep = false;  // (slower than the sleep threshold)
  const sm::RigidBodyId id = w.createBody(d);
  const glm::vec3 start = w.body(id).position;
  w.shiftOrigin({1000.0f, 0.0f, 0.0f});
  const float x0 = w.body(id).position.x;
  EXPECT_NEAR(x0, start.x - 1000.0f, 1e-4f);
  for (int i = 0; i < 120; ++i) w.step();
  EXPECT_NEAR(w.body(id).position.x - x0, 0.02f, 1e-6f);
  EXPECT_FLOAT_EQ(w.body(id).linearVelocity.x, 0.01f);
}

// A ball asleep on the ground stays asleep through a shift with a vertical part, and stays on
// the ground: the plane moved with it.
TEST(OriginShift, SleepingBodyStaysAsleepOnTheShiftedGround) {
  sm::PhysicsWorld w;
  const sm::RigidBodyId id = ball(w, {0.0f, 0.1f, 0.0f});
  for (int i = 0; i < 120 && w.body(id).awake; ++i) w.step();
  ASSERT_FALSE(w.body(id).awake);
  const glm::vec3 before = w.body(id).position;
  w.shiftOrigin({3.0f, 2.0f, -1.0f});
  for (int i = 0; i < 60; ++i) w.step();
  EXPECT_FALSE(w.body(id).awake);
  EXPECT_EQ(w.body(id).position, before - glm::vec3(3.0f, 2.0f, -1.0f));
  // Woken, it rests where it is: had the plane stayed at y = 0, 2 m above it now, it would be
  // pushed up onto it.
  w.setBodyVelocity(id, glm::vec3(0.0f), glm::vec3(0.0f));
  for (int i = 0; i < 60; ++i) w.step();
  EXPECT_NEAR(w.body(id).position.y, before.y - 2.0f, 1e-3f);
}

// NaN and infinite shifts are rejected with a message naming the call; nothing moves.
TEST(OriginShift, NonFiniteShiftIsRejected) {
  sm::PhysicsWorld w;
  const sm::RigidBodyId id = ball(w, {0.0f, 1.0f, 0.0f});
  const glm::vec3 before = w.body(id).position;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (glm::vec3 bad : {glm::vec3(nan, 0, 0), glm::vec3(0, inf, 0), glm::vec3(0, 0, -inf)}) {
    try {
      w.shiftOrigin(bad);
      ADD_FAILURE() << "accepted a non-finite shift";
    } catch (const sm::Error& e) {
      EXPECT_NE(std::string(e.what()).find("shiftOrigin"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(w.body(id).position, before);
  EXPECT_EQ(w.settings().groundHeight, 0.0f);
}
