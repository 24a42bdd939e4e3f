// Rigid bodies with sphere-mesh shapes in a PhysicsWorld: resting on the ground and on static
// sphere-mesh scenery, bounce, friction (sliding, and a star's spin braked on the ground), rolling
// (free, and held or slowed by rolling resistance), stacking
// that settles and sleeps, kinematic pushing, deforming (animated) colliders that lift and push
// bodies (thin ones too, which must not sink into them), nearly parallel capsules at the edge of
// the contact margin, tunnelling at speed, bad input, and a soak with bounded energy.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/deforming_shape.h"
#include "spheremesh/error.h"
#include "spheremesh/pair_query.h"
#include "spheremesh/physics_world.h"

#include "body_shapes.h"

namespace sm = spheremesh;

namespace {

using sm::test::slab;
using sm::test::slabMesh;
using sm::test::sphere;

std::shared_ptr<const sm::Shape> capsule(float length, float r) {
  sm::SphereMesh m;
  m.spheres = {{{-0.5f * length, 0, 0}, r}, {{0.5f * length, 0, 0}, r}};
  m.segments = {{0, 1}};
  return std::make_shared<const sm::Shape>(m);
}

// A deforming collider whose spheres are @p mesh's translated linearly by @p keys (time,
// offset), held at the ends.
sm::ColliderId deformingCollider(sm::PhysicsWorld& w, const sm::SphereMesh& mesh,
                                 std::initializer_list<std::pair<float, glm::vec3>> keys) {
  std::vector<sm::SphereKeyframe> frames;
  for (auto [t, offset] : keys) {
    sm::SphereKeyframe k{t, mesh.spheres};
    for (sm::Sphere& s : k.spheres) s.center += offset;
    frames.push_back(std::move(k));
  }
  sm::DeformingColliderDef def;
  def.animation = std::make_shared<const sm::DeformingShape>(mesh, std::move(frames), false);
  return w.createDeformingCollider(def);
}

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Settings whose ground is a slope of @p degrees, down towards -x: gravity tilted instead.
sm::PhysicsSettings slope(float degrees) {
  const float th = glm::radians(degrees);
  sm::PhysicsSettings s;
  s.gravity = 9.81f * glm::vec3(-std::sin(th), -std::cos(th), 0.0f);
  return s;
}

sm::RigidBodyId drop(sm::PhysicsWorld& w, std::shared_ptr<const sm::Shape> s, glm::vec3 p,
                     float restitution = 0.0f) {
  sm::RigidBodyDef d;
  d.shape = std::move(s);
  d.position = p;
  d.restitution = restitution;
  return w.createBody(d);
}

}  // namespace

TEST(RigidBody, SphereComesToRestOnTheGroundAndSleeps) {
  sm::PhysicsWorld w;
  sm::RigidBodyId b = drop(w, sphere(0.25f), {0, 1, 0});
  for (int i = 0; i < 180; ++i) w.step();
  EXPECT_NEAR(w.body(b).position.y, 0.25f, 0.005f);
  EXPECT_LT(glm::length(w.body(b).linearVelocity), 0.05f);
  EXPECT_FALSE(w.body(b).awake);
}

TEST(RigidBody, RestitutionBouncesToAboutESquaredTheHeight) {
  auto peakAfterFirstBounce = [](float e) {
    sm::PhysicsWorld w;
    sm::RigidBodyId b = drop(w, sphere(0.1f), {0, 1.1f, 0}, e);
    bool bounced = false;
    float peak = 0.0f;
    for (int i = 0; i < 120; ++i) {
      w.step();
      if (w.body(b).linearVelocity.y > 0.1f) bounced = true;
      if (bounced) peak = std::max(peak, w.body(b).position.y - 0.1f);
    }
    return peak;
  };
  EXPECT_NEAR(peakAfterFirstBounce(0.8f), 0.64f, 0.06f);
  EXPECT_LT(peakAfterFirstBounce(0.0f), 0.01f);
}

TEST(RigidBody, FrictionStopsASlidingSlabAtTheCoulombDistance) {
  sm::PhysicsSettings s;
  s.groundDynamicFriction = 0.4f;
  sm::PhysicsWorld w(s);
  sm::RigidBodyDef d;
  d.shape = slab(0.4f, 0.4f, 0.05f);
  d.position = {0, 0.05f, 0};
  d.dynamicFriction = 0.4f;
  d.linearVelocity = {3, 0, 0};
  sm::RigidBodyId b = w.createBody(d);
  for (int i = 0; i < 180; ++i) w.step();
  float mu = 0.4f;  // sqrt(0.4 * 0.4)
  float expected = 3.0f * 3.0f / (2.0f * mu * 9.81f);
  EXPECT_NEAR(w.body(b).position.x, expected, 0.1f * expected);
  EXPECT_LT(std::abs(w.body(b).linearVelocity.x), 0.05f);

  // From 1 m/s on flat ground and up and down a 15-degree slope (mu 0.4): the distance to rest
  // within 3% of Coulomb's v^2 / (2 (mu g cos + g sin)) (down: 0.400 m, the difference of two
  // nearly equal decelerations, so 1% weaker friction is 3% farther). Capped on the position
  // solve's multipliers alone (0.95 of the weight), the slab went 5.7%, 3.2% and 18% too far.
  for (float degrees : {0.0f, 15.0f, -15.0f}) {
    const float th = glm::radians(degrees);
    sm::PhysicsWorld ws(slope(degrees));
    sm::RigidBodyDef e;
    e.shape = slab(0.4f, 0.3f, 0.05f);
    e.position = {0, 0.05f, 0};
    e.density = 500.0f;
    e.allowSleep = false;
    e.linearVelocity = {1, 0, 0};  // up the slope for positive angles
    const sm::RigidBodyId id = ws.createBody(e);
    for (int i = 0; i < 180; ++i) ws.step();
    const float coulomb = 1.0f / (2.0f * 9.81f * (0.4f * std::cos(th) + std::sin(th)));
    EXPECT_NEAR(ws.body(id).position.x, coulomb, 0.03f * coulomb) << degrees << " degrees";
    EXPECT_LT(std::abs(ws.body(id).linearVelocity.x), 0.01f) << degrees << " degrees";
  }

  sm::PhysicsWorld slippery([] {
    sm::PhysicsSettings s0;
    s0.groundDynamicFriction = 0.0f;
    s0.groundStaticFriction = 0.0f;
    return s0;
  }());
  sm::RigidBodyId c = slippery.createBody(d);
  for (int i = 0; i < 60; ++i) slippery.step();
  EXPECT_NEAR(slippery.body(c).linearVelocity.x, 3.0f, 0.05f);
}

// The degenerate case of a body far from the origin: 1 km out a float position steps by 6e-5 m,
// and a velocity taken as the change of position over a 1/600 s substep steps by 0.037 m/s, more
// than friction takes off a 1 m/s slide in a substep (0.0065 m/s): the slab never stopped (2.97 m
// in 3 s and still at 0.98 m/s, against 0.128 m near the origin; 43% too far at 100 m). Oracle:
// the slide near the origin and Coulomb's v^2 / (2 mu g).
TEST(RigidBody, BodyFarFromTheOriginMovesAsNearIt) {
  std::vector<float> slid;
  for (float x0 : {0.0f, 100.0f, 1000.0f}) {
    sm::PhysicsWorld w;
    sm::RigidBodyDef d;
    d.shape = slab(0.4f, 0.3f, 0.05f);
    d.position = {x0, 0.05f, 0};
    d.density = 500.0f;
    d.allowSleep = false;
    d.linearVelocity = {1, 0, 0};
    const sm::RigidBodyId id = w.createBody(d);
    for (int i = 0; i < 180; ++i) w.step();
    slid.push_back(w.body(id).position.x - x0);
    EXPECT_LT(std::abs(w.body(id).linearVelocity.x), 0.01f) << "from x = " << x0;
  }
  const float coulomb = 1.0f / (2.0f * 0.4f * 9.81f);
  EXPECT_NEAR(slid[0], coulomb, 0.03f * coulomb);
  EXPECT_NEAR(slid[1], slid[0], 0.01f * slid[0]);  // 100 m: positions step by 8e-6 m
  EXPECT_NEAR(slid[2], slid[0], 0.01f * slid[0]);
}

// A solid ball (R 0.1 m) rolling, its moment of inertia 2/5 m R^2 taken from the solid. Oracles:
// without rolling resistance (the baseline, BallRollsDownASlopeAtFiveSeventhsOfGSine) it rolls
// down a slope at a = 5/7 g sin(theta) (no slip, no loss);
// with a lever arm b it holds on a slope while tan(theta) <= b / R, rolls down a steeper one at
// 5/7 g (sin(theta) - b / R cos(theta)), and on flat ground stops from v0 after v0^2 / (2 a),
// a = 5/7 g b / R (the resisting torque b N about the contact).
sm::RigidBodyId rollingBall(sm::PhysicsWorld& w, float arm, glm::vec3 velocity = {}) {
  sm::RigidBodyDef d;
  d.shape = sphere(0.1f);
  d.position = {0, 0.1f, 0};
  d.linearVelocity = velocity;
  d.angularVelocity = glm::vec3(0, 0, -velocity.x / 0.1f);  // rolling, not sliding
  d.angularDamping = 0.0f;
  d.allowSleep = false;
  d.rollingResistance = arm;
  return w.createBody(d);
}

TEST(RigidBody, BallRollsDownASlopeAtFiveSeventhsOfGSine) {
  for (float degrees : {5.0f, 15.0f}) {
    sm::PhysicsWorld w(slope(degrees));
    const sm::RigidBodyId id = rollingBall(w, 0.0f);
    for (int i = 0; i < 60; ++i) w.step();
    const float expected = 0.5f * 5.0f / 7.0f * 9.81f * std::sin(glm::radians(degrees));  // 1 s
    EXPECT_NEAR(-w.body(id).position.x, expected, 0.02f * expected) << degrees << " degrees";
  }
}

// The holding degenerate case: 2.5 degrees is 13% under the 2.86-degree limit of a 5 mm arm on a
// 0.1 m ball. Applied at the velocity level, the resistance let the ball creep there at 1.8 mm/s
// (the turn that static friction makes of each substep's slip stayed); the two steeper slopes
// fail without the resistance (the ball rolls at 5/7 g sin).
TEST(RigidBody, RollingResistanceHoldsABallBelowItsAngleAndSlowsItAbove) {
  const float arm = 0.005f;
  {
    sm::PhysicsWorld w(slope(2.5f));
    const sm::RigidBodyId id = rollingBall(w, arm);
    for (int i = 0; i < 180; ++i) w.step();
    EXPECT_LT(std::abs(w.body(id).position.x), 1e-4f);
  }
  for (float degrees : {4.0f, 8.0f}) {
    const float th = glm::radians(degrees);
    sm::PhysicsWorld w(slope(degrees));
    const sm::RigidBodyId id = rollingBall(w, arm);
    for (int i = 0; i < 120; ++i) w.step();
    const float a = 5.0f / 7.0f * 9.81f * (std::sin(th) - arm / 0.1f * std::cos(th));
    const float expected = 0.5f * a * 4.0f;  // 2 s
    EXPECT_NEAR(-w.body(id).position.x, expected, 0.03f * expected) << degrees << " degrees";
  }
}

// From 1 m/s on the ground (the arm all the body's, or split with the ground's: the arms add) and
// on a static slab (body against body), to rest within 3% of the torque's distance.
TEST(RigidBody, RollingResistanceStopsABallWhereItsTorqueSays) {
  const float arm = 0.005f, a = 5.0f / 7.0f * 9.81f * arm / 0.1f, expected = 1.0f / (2.0f * a);
  for (int scene = 0; scene < 3; ++scene) {
    sm::PhysicsSettings s;
    s.groundPlane = scene != 2;
    if (scene == 1) s.groundRollingResistance = 0.003f;
    sm::PhysicsWorld w(s);
    if (scene == 2) {
      sm::RigidBodyDef floor;
      floor.type = sm::RigidBodyType::Static;
      floor.shape = slab(6.0f, 1.0f, 0.05f);
      floor.position = {2.5f, -0.05f, 0};
      w.createBody(floor);
    }
    const sm::RigidBodyId id = rollingBall(w, scene == 1 ? arm - 0.003f : arm, {1, 0, 0});
    for (int i = 0; i < 240; ++i) w.step();  // 4 s; it stops after 2.85 s
    EXPECT_NEAR(w.body(id).position.x, expected, 0.03f * expected) << "scene " << scene;
    EXPECT_LT(glm::length(w.body(id).linearVelocity), 1e-3f) << "scene " << scene;
  }
}

// Hub and five spokes, alternately 6 cm up and down: the pile benchmark's star of round cones.
std::shared_ptr<const sm::Shape> star() {
  sm::SphereMesh m;
  m.spheres.push_back({{0, 0, 0}, 0.07f});
  for (int i = 0; i < 5; ++i) {
    const float a = 2.0f * 3.14159265f * float(i) / 5.0f;
    m.spheres.push_back(
        {{0.22f * std::cos(a), i % 2 ? 0.06f : -0.06f, 0.22f * std::sin(a)}, 0.04f});
    m.segments.push_back({0, uint32_t(i + 1)});
  }
  return std::make_shared<const sm::Shape>(m);
}

// A star spinning about the vertical as it lands on its spokes: the friction at the corners
// touching the ground brakes the spin to rest. Oracle: Coulomb friction on a load carried at
// least at the spoke ends, 0.22 m out, stops a spin of w0 within w0 I / (mu m g 0.22) at most
// twice over (the hub carries part of it, nearer the axis). With the contacts of the ground
// solved one after the other and static friction per substep, the first lifted the star off the
// others and carried it alone, and the star turned freely about it: it never stopped (0.01 rad/s
// for good after landing).
TEST(RigidBody, FrictionBrakesAStarSpinningOnTheGround) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef d;
  d.shape = star();
  d.position = {0, 0.12f, 0};
  d.angularVelocity = {0, 2.0f, 0};
  d.allowSleep = false;
  sm::RigidBodyId b = w.createBody(d);
  const sm::RigidBody& body = w.body(b);
  const float mu = 0.4f;  // sqrt(0.4 * 0.4): the default dynamic coefficients
  const glm::mat3 inertia = glm::inverse(body.inverseInertiaLocal);
  const float iy =
      glm::dot(glm::vec3(0, 1, 0), glm::mat3_cast(body.orientation) * inertia *
                                       glm::transpose(glm::mat3_cast(body.orientation)) *
                                       glm::vec3(0, 1, 0));
  const float stop = 2.0f * iy * body.inverseMass / (mu * 9.81f * 0.22f);
  for (int i = 0; i < int(std::ceil(2.0f * stop * 60.0f)) + 30; ++i) w.step();
  EXPECT_LT(glm::length(w.body(b).angularVelocity), 0.01f);
  for (int i = 0; i < 300; ++i) w.step();
  EXPECT_LT(glm::length(w.body(b).angularVelocity), 1e-3f);
  EXPECT_LT(glm::length(w.body(b).linearVelocity), 1e-3f);
  EXPECT_LT(glm::length(glm::vec2(w.body(b).position.x, w.body(b).position.z)), 0.05f);
}

// Bodies at rest on an incline below the friction angle stay put (Coulomb: static friction holds
// while tan(slope) < mu_s; the default 0.6 on both sides holds to 31 degrees). Degenerate for a
// Gauss-Seidel solver: several contacts share one patch, and the normal correction falls mostly
// on the first. Oracle: the body does not move.
// - A slab made resting flat on the ground, gravity tilted by 10, 20 and 25 degrees: it moves
//   less than 2 mm in 5 s; tilted by 35 degrees (beyond the friction angle) it slides away. With
//   each contact's own share of the cone it crept 39 mm at 20 degrees and slid away at 25.
// - A star dropped in 20 orientations on a static slab tilted by 16 degrees: between 2 s and 7 s
//   it moves less than 3 mm (before: 6 of 20 crept, up to 42 mm).
TEST(RigidBody, BodiesOnAnInclineBelowTheFrictionAngleStayPut) {
  const float r = 0.05f;
  for (float degrees : {10.0f, 20.0f, 25.0f, 35.0f}) {
    sm::PhysicsWorld w(slope(degrees));
    sm::RigidBodyDef d;
    d.shape = slab(0.4f, 0.3f, r);
    d.position = {0, r, 0};
    d.density = 500.0f;
    d.allowSleep = false;
    const sm::RigidBodyId id = w.createBody(d);
    for (int i = 0; i < 300; ++i) w.step();
    const glm::vec3 p = w.body(id).position;
    const float moved = glm::length(glm::vec2(p.x, p.z));
    if (degrees < 31.0f)
      EXPECT_LT(moved, 0.002f) << degrees << " degrees";
    else
      EXPECT_GT(moved, 1.0f) << degrees << " degrees";
  }
  for (int k = 0; k < 20; ++k) {
    sm::PhysicsSettings s;
    s.groundPlane = false;
    sm::PhysicsWorld w(s);
    sm::RigidBodyDef g;
    g.type = sm::RigidBodyType::Static;
    g.shape = slab(3.0f, 3.0f, r);
    g.orientation = glm::angleAxis(glm::radians(16.0f), glm::vec3(0, 0, 1));
    w.createBody(g);
    sm::RigidBodyDef d;
    d.shape = star();
    d.density = 500.0f;
    d.allowSleep = false;
    d.position = {0, 0.4f, 0};
    d.orientation =
        glm::angleAxis(0.3f * float(k), glm::normalize(glm::vec3(0.1f * float(k % 5), 1.0f, 0.2f)));
    const sm::RigidBodyId id = w.createBody(d);
    for (int i = 0; i < 120; ++i) w.step();
    const glm::vec3 landed = w.body(id).position;
    for (int i = 0; i < 300; ++i) w.step();
    EXPECT_LT(glm::length(w.body(id).position - landed), 0.003f) << "orientation " << k;
  }
}

// Three stars dropped on one another, in 60 starts that differ by a few millimetres and
// hundredths of a radian (where the stars land differs: on the ground, across one another):
// once landed they stay put. Oracle: a resting stack does not move; between 5 s and 10 s no body
// moves more than 3 mm. A single start is no test of it (the pile is chaotic: a change of
// rounding alone decides whether the second star lands across the first). With static friction
// measured per substep and the velocity solve pulling separating contacts back to rest, 37 of the
// 60 drops moved on (stars crept down and slid off one another at 1-10 mm/s); then 9. Most of
// those had not crept: the lowest star is made 15 cm up, less than its 26 cm reach, so some
// starts bury an arm in the ground, and correcting that at once threw the star spinning (see
// BodiesCreatedOverlappingAreEasedApartNotThrown); with the overlap released at
// maxDepenetrationSpeed, 1 of 60 moved (8 of 120; at most 3.2 mm, 19.7 before); with the
// friction cone shared over each contact group (BodiesOnAnInclineBelowTheFrictionAngleStayPut),
// 4 of 60 (14 of 120; 29 against 27 in the next 120 starts); with static friction's reference
// carried from step to step (carryFrictionReferences), 0 of 60 (0 of 120, and 0 of the next 120).
// The count is itself chaotic (any change of rounding moves it), hence a bound above it.
TEST(RigidBody, DroppedStarsComeToRest) {
  int moving = 0;
  for (int k = 0; k < 60; ++k) {
    sm::PhysicsWorld w;
    std::vector<sm::RigidBodyId> ids;
    for (int i = 0; i < 3; ++i) {
      sm::RigidBodyDef d;
      d.shape = star();
      d.position = {0.05f * float(i) + (i == 1 ? 1e-3f * float(k) : 0.0f), 0.15f + 0.25f * float(i),
                    0.03f * float(i)};
      d.orientation = glm::angleAxis(0.9f * float(i) + 0.01f * float(k),
                                     glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)));
      d.density = 500.0f;
      d.allowSleep = false;
      ids.push_back(w.createBody(d));
    }
    for (int i = 0; i < 300; ++i) w.step();
    std::vector<glm::vec3> landed;
    for (sm::RigidBodyId id : ids) landed.push_back(w.body(id).position);
    for (int i = 0; i < 300; ++i) w.step();
    float moved = 0.0f;
    for (size_t i = 0; i < ids.size(); ++i)
      moved = std::max(moved, glm::length(w.body(ids[i]).position - landed[i]));
    if (moved > 0.003f) ++moving;
  }
  EXPECT_LE(moving, 3);
}

// Six layers of 6 x 6 stars, dropped from up to 2.3 m (the benchmark's pile is 1000), each
// turned by @p turn times its index about one axis, with @p rollingResistance (m) each. Steps
// until all sleep or 480 steps (8 s) pass; returns the steps taken.
int dropPileOfStars(float turn, float rollingResistance, sm::PhysicsWorld& w) {
  const auto shape = star();
  int n = 0;
  for (int y = 0; y < 6; ++y)
    for (int z = 0; z < 6; ++z)
      for (int x = 0; x < 6; ++x, ++n) {
        sm::RigidBodyDef d;
        d.shape = shape;
        d.density = 500.0f;
        d.rollingResistance = rollingResistance;
        d.position = {0.45f * float(x) + 0.02f * float(y % 3), 0.3f + 0.4f * float(y),
                      0.45f * float(z)};
        d.orientation = glm::angleAxis(turn * float(n), glm::normalize(glm::vec3(1, 2, 3)));
        w.createBody(d);
      }
  int step = 0;
  do {  // (the counts are of the last step: none before the first)
    w.step();
    ++step;
  } while (step < 480 && w.stats().awakeBodies > 0);
  return step;
}

// The pile of 216 stars comes to rest and falls asleep as one island, in two starts that differ
// in the stars' orientations. Oracle: a heap of bodies with friction stops. With a new friction
// reference in every step the slip each step left added up: the heap slumped on for seconds
// (the 1000-body pile at about 3 mm/s 15 s after the drop, never asleep); this pile fell asleep
// after 9.3 s in one start and not within 15 s in the other. Now after 3.5-3.6 s; the bound is
// 8 s.
TEST(RigidBody, PileOfStarsFallsAsleep) {
  for (float turn : {0.70f, 0.71f}) {
    sm::PhysicsWorld w;
    const int steps = dropPileOfStars(turn, 0.0f, w);
    EXPECT_EQ(w.stats().awakeBodies, 0u) << "turn " << turn;
    EXPECT_LT(steps, 480) << "turn " << turn;
    for (uint32_t i = 0; i < w.bodyCount(); ++i) EXPECT_TRUE(finite(w.body({i}).position));
  }
}

// Piles that rock: in these four starts of the pile above (of 48 turns 0.600 + 0.013 k), one
// star ends up rolling to and fro on a neighbour's spoke (the closest approach of two crossed
// round cones runs along both as it turns: a rocking chair) and keeps its island awake for good.
// Rolling without slip loses nothing, the position solve gives a little back in each swing and
// the impact at its end takes it out again; without static friction the star slides and stops.
// Rolling resistance is the loss that stops it: with a 0.5 mm arm on each star all 48 starts
// sleep (these four after 3.3-4.2 s), against 44 without (these four never, in 10 s). Oracle:
// the rocking star's turn is undone up to arm x load, so the rocking must die out and the pile
// sleep.
TEST(RigidBody, RollingResistanceLetsARockingPileSleep) {
  for (float turn : {0.678f, 0.743f, 0.808f, 1.12f}) {
    sm::PhysicsWorld w;
    const int steps = dropPileOfStars(turn, 0.0005f, w);
    EXPECT_EQ(w.stats().awakeBodies, 0u) << "turn " << turn;
    EXPECT_LT(steps, 480) << "turn " << turn;
  }
}

// Stars created overlapping (degenerate: deep overlap at creation, as a game spawning into the
// scenery or into another body does; maxDepenetrationSpeed is 1 m/s). Oracle: an overlap is taken
// out, not turned into motion.
// - A star tilted with an arm up to 10 cm into the ground, in 9 orientations: it rises at most
//   15 cm above where it was made, moves at most 1.5 m/s and turns at most 10 rad/s. Corrected at
//   once, every one turned about its buried corner (56-98 rad/s) and flew 2.4-6 m high at 10-18
//   m/s; now at most 1.2 m/s, 6.1 rad/s and 12 cm.
// - Two stars created into each other in the air, their arms crossed, in 8 orientations, for 20
//   steps (apart before they land): neither rises above where it was made by 5 cm, and their
//   spin averages under 20 rad/s (before: 64 rad/s and up to 1.1 m; now 12.5 rad/s, 5-30, and
//   3 cm). Crossed arms are pushed apart sideways, and that still turns them: the pair's bound is
//   looser than the ground's.
TEST(RigidBody, BodiesCreatedOverlappingAreEasedApartNotThrown) {
  struct Motion {
    float rise = 0.0f, speed = 0.0f, spin = 0.0f;
  };
  auto run = [](sm::PhysicsWorld& w, const std::vector<sm::RigidBodyId>& ids, int steps,
                bool relativeToFreeFall) {
    std::vector<float> start;
    for (sm::RigidBodyId id : ids) start.push_back(w.body(id).position.y);
    Motion m;
    for (int i = 0; i < steps; ++i) {
      w.step();
      const glm::vec3 freeFall =
          relativeToFreeFall ? w.settings().gravity * (float(i + 1) / 60.0f) : glm::vec3(0.0f);
      for (size_t j = 0; j < ids.size(); ++j) {
        const sm::RigidBody& b = w.body(ids[j]);
        m.rise = std::max(m.rise, b.position.y - start[j]);
        m.speed = std::max(m.speed, glm::length(b.linearVelocity - freeFall));
        m.spin = std::max(m.spin, glm::length(b.angularVelocity));
      }
    }
    return m;
  };
  auto tilted = [](int k) {
    return glm::angleAxis(0.6f + 0.1f * float(k),
                          glm::normalize(glm::vec3(1.0f, 0.1f * float(k), 0.3f)));
  };
  sm::RigidBodyDef d;
  d.shape = star();
  d.density = 500.0f;
  d.allowSleep = false;
  for (int k = 0; k < 9; ++k) {
    sm::PhysicsWorld w;
    d.orientation = k == 8 ? glm::angleAxis(1.0f, glm::vec3(1, 0, 0)) : tilted(k);
    d.position = {0, 0.1f, 0};
    const Motion m = run(w, {w.createBody(d)}, 120, false);
    EXPECT_LT(m.rise, 0.15f) << "orientation " << k;
    EXPECT_LT(m.speed, 1.5f) << "orientation " << k;
    EXPECT_LT(m.spin, 10.0f) << "orientation " << k;
  }
  float spins = 0.0f;
  for (int k = 0; k < 8; ++k) {
    sm::PhysicsWorld w;
    d.orientation = tilted(k);
    d.position = {0, 1.0f, 0};
    const sm::RigidBodyId first = w.createBody(d);
    d.orientation = glm::angleAxis(0.4f * float(k), glm::vec3(0, 1, 0));
    d.position = {0.05f, 1.05f, 0.02f * float(k)};
    const Motion m = run(w, {first, w.createBody(d)}, 20, true);
    EXPECT_LT(m.rise, 0.05f) << "orientation " << k;
    spins += m.spin;
  }
  EXPECT_LT(spins / 8.0f, 20.0f);
  // A ball made 0.8 m into the ground, with sleeping on and a separation speed limit under the
  // sleep threshold: the velocity solve holds its speed at 0.02 m/s while the overlap is eased
  // out at 1 m/s, so by its velocity it is asleep; it is kept awake until it is out and rests on
  // the ground (it fell asleep buried at 0.2 m, found in review), at the default separation
  // limit and with a higher sleep threshold too.
  for (int k = 0; k < 2; ++k) {
    sm::PhysicsSettings s;
    if (k == 0) s.maxSeparationSpeed = 0.02f;
    if (k == 1) s.sleepLinearSpeed = 0.1f;
    sm::PhysicsWorld w(s);
    const sm::RigidBodyId id = drop(w, sphere(0.5f), {0, -0.3f, 0});
    for (int i = 0; i < 300; ++i) w.step();
    EXPECT_NEAR(w.body(id).position.y, 0.5f, 0.005f) << "case " << k;
    EXPECT_FALSE(w.body(id).awake) << "case " << k;  // and then it sleeps
  }
}

// A slab landing flat while sliding forward at 0.5 m/s, from 20 heights a fraction of a substep's
// fall apart, with static friction high enough to hold it at the impact and no kinetic friction:
// friction can only brake it. Oracle: Coulomb friction on fixed ground never adds horizontal
// kinetic energy; and it never reverses the motion, here to within 0.15 m/s (the position-level
// undo of the last substep's slip overshoots: -0.04 m/s at worst with friction per substep,
// -0.11 m/s now). With static friction measured from the start of the step for a contact that
// first touched late in it, the flight before counted as slip and undoing it threw the slab back
// (-2.5 m/s, 25x the energy, at static friction 5; found in review).
TEST(RigidBody, LandingSlabIsBrakedNotThrownBack) {
  for (float mu : {1.0f, 2.0f, 5.0f}) {
    float lowest = INFINITY, energy = 0.0f;
    for (int k = 0; k < 20; ++k) {
      sm::PhysicsSettings s;
      s.groundStaticFriction = mu;
      s.groundDynamicFriction = 0.0f;
      sm::PhysicsWorld w(s);
      sm::RigidBodyDef d;
      d.shape = slab(0.4f, 0.4f, 0.05f);
      d.position = {0, 0.3f + 0.0013f * float(k), 0};
      d.linearVelocity = {0.5f, -3.0f, 0};
      d.staticFriction = mu;
      d.dynamicFriction = 0.0f;
      d.allowSleep = false;
      sm::RigidBodyId id = w.createBody(d);
      for (int i = 0; i < 90; ++i) {
        w.step();
        const glm::vec3 v = w.body(id).linearVelocity;
        lowest = std::min(lowest, v.x);
        energy = std::max(energy, v.x * v.x + v.z * v.z);
      }
    }
    EXPECT_GT(lowest, -0.15f) << "static friction " << mu;
    EXPECT_LE(energy, 0.5f * 0.5f * 1.001f) << "static friction " << mu;
  }
}

// Two balls falling together, 3 cm apart, one above the other, from 2 m: the lower one stops on
// the ground within a step while the upper one still moves at about 6.3 m/s (10 cm a step). The
// pair's speculative margin must cover that although their relative velocity is zero. From
// eight heights, so that the lower one lands early in a step in some of them. Oracle: the exact
// distance of the two (balls) after every step never goes below -5 mm, half of what the upper
// one travels in a substep (the sum of the two speeds as the margin gives 3.3 mm at worst; the
// relative velocity alone gave 16-41 mm).
TEST(RigidBody, BodiesFallingTogetherDoNotSinkIntoEachOtherWhenOneStops) {
  for (int k = 0; k < 8; ++k) {
    sm::PhysicsWorld w;
    const float y = 2.0f + 0.0125f * float(k);
    const sm::RigidBodyId lower = drop(w, sphere(0.1f), {0, y, 0});
    const sm::RigidBodyId upper = drop(w, sphere(0.1f), {0, y + 0.23f, 0});
    float deepest = 0.0f;
    for (int i = 0; i < 120; ++i) {
      w.step();
      const float gap = glm::length(w.body(upper).position - w.body(lower).position) - 0.2f;
      deepest = std::min(deepest, gap);
    }
    EXPECT_GT(deepest, -0.005f) << "from " << y << " m";
    EXPECT_NEAR(w.body(upper).position.y, 0.3f, 0.005f) << "from " << y << " m";
  }
}

TEST(RigidBody, StackOfSlabsSettlesAndSleeps) {
  sm::PhysicsWorld w;
  auto s = slab(0.6f, 0.6f, 0.05f);
  sm::RigidBodyId ids[4];
  for (int i = 0; i < 4; ++i) ids[i] = drop(w, s, {0.01f * i, 0.06f + 0.12f * i, 0});
  for (int i = 0; i < 300; ++i) w.step();
  for (int i = 0; i < 4; ++i) {
    const sm::RigidBody& b = w.body(ids[i]);
    EXPECT_NEAR(b.position.y, 0.05f + 0.1f * i, 0.01f) << "slab " << i;
    EXPECT_LT(glm::length(b.linearVelocity), 0.05f) << "slab " << i;
    EXPECT_FALSE(b.awake) << "slab " << i;
  }
}

TEST(RigidBody, CapsuleRestsOnStaticSphereMeshScenery) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef table;
  table.type = sm::RigidBodyType::Static;
  table.shape = slab(2.0f, 2.0f, 0.1f);
  table.position = {0, 0.5f, 0};
  w.createBody(table);
  sm::RigidBodyId b = drop(w, capsule(0.5f, 0.1f), {0.2f, 1.2f, 0.1f});
  for (int i = 0; i < 240; ++i) w.step();
  EXPECT_NEAR(w.body(b).position.y, 0.5f + 0.1f + 0.1f, 0.01f);
  EXPECT_LT(glm::length(w.body(b).linearVelocity), 0.05f);
}

TEST(RigidBody, SleepingBodyWakesWhenHit) {
  sm::PhysicsWorld w;
  sm::RigidBodyId a = drop(w, sphere(0.2f), {0, 0.2f, 0});
  for (int i = 0; i < 60; ++i) w.step();
  ASSERT_FALSE(w.body(a).awake);
  sm::RigidBodyDef d;
  d.shape = sphere(0.2f);
  d.position = {-1.0f, 0.2f, 0};
  d.linearVelocity = {4, 0, 0};
  w.createBody(d);
  for (int i = 0; i < 30; ++i) w.step();
  EXPECT_GT(w.body(a).position.x, 0.05f);
}

TEST(RigidBody, KinematicBodyPushesADynamicOne) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef k;
  k.type = sm::RigidBodyType::Kinematic;
  k.shape = sphere(0.3f);
  k.position = {-1.0f, 0.3f, 0};
  k.linearVelocity = {1, 0, 0};
  sm::RigidBodyId kid = w.createBody(k);
  sm::RigidBodyId b = drop(w, sphere(0.2f), {0, 0.2f, 0});
  for (int i = 0; i < 90; ++i) w.step();
  EXPECT_NEAR(w.body(kid).position.x, 0.5f, 1e-3f);
  EXPECT_GT(w.body(b).position.x, w.body(kid).position.x + 0.45f);
}

// A 2 m platform (a slab 0.2 m thick, top at y = 0.6) holds still for 1 s, then rises at
// 0.5 m/s for 2 s. The oracle: a slab dropped on it falls asleep while the platform holds, is
// woken when it starts to move, then rises with it at the platform's speed, its bottom face never
// more than 5 mm into the platform's top (the contact is a tangent plane moved by the surface
// velocity in every substep, so only the first substep of a change of speed lags).
TEST(RigidBody, BodyRidesARisingDeformingCollider) {
  sm::PhysicsWorld w;
  sm::SphereMesh platform = slabMesh(2.0f, 2.0f, 0.1f, {0, 0.5f, 0});
  sm::ColliderId cid =
      deformingCollider(w, platform, {{0.0f, {0, 0, 0}}, {1.0f, {0, 0, 0}}, {3.0f, {0, 1, 0}}});
  sm::RigidBodyId b = drop(w, slab(0.3f, 0.3f, 0.05f), {0.1f, 0.7f, -0.2f});
  auto top = [&] { return w.collider(cid).spheres[0].center.y + 0.1f; };
  float deepest = 0.0f;
  bool slept = false;
  for (int i = 0; i < 170; ++i) {  // to t = 2.83 s, before the platform stops
    w.step();
    const sm::RigidBody& body = w.body(b);
    if (i >= 20) deepest = std::max(deepest, top() - (body.position.y - 0.05f));
    if (i == 58) slept = !body.awake;  // t = 0.98 s
    if (i >= 75) {                     // t >= 1.27 s: riding up
      EXPECT_NEAR(body.linearVelocity.y, 0.5f, 0.02f) << "step " << i;
      EXPECT_LT(std::abs(body.linearVelocity.x) + std::abs(body.linearVelocity.z), 0.02f);
    }
  }
  EXPECT_TRUE(slept);
  EXPECT_LT(deepest, 0.005f);
  EXPECT_NEAR(w.body(b).position.y - 0.05f, top(), 0.005f);
  EXPECT_NEAR(w.body(b).position.x, 0.1f, 0.01f);  // carried straight up, not slid
}

// A 4 m platform (top at y = 0.6) holds still for 1 s, then slides along +x at 0.4 m/s for
// 3 s (a step change of speed: the slab on it must slip first). The friction reference of a
// contact with a deforming surface moves with the surface velocity (static friction undoes the
// slip relative to it). Oracle: Coulomb. Slipping at mu_d = 0.4 the slab gains the platform's
// speed in v / (mu_d g) = 0.10 s, after v^2 / (2 mu_d g) = 20 mm of slip; then static friction
// (mu_s 0.6, no force needed at constant speed) carries it: its speed is the platform's and its
// place on the platform does not change. Checked: the slip within 10% of Coulomb's (20.6 mm; 22
// mm while dynamic friction ignored the velocity solve's normal push); the speed within 0.01 m/s of
// 0.4 and the place within 1 mm from 0.5 s after the start on (with the surface's motion left out
// of the reference, static friction holds the slab back and both fail).
TEST(RigidBody, BodyIsCarriedByASlidingDeformingColliderAfterSlippingAsCoulombSays) {
  sm::PhysicsWorld w;
  sm::SphereMesh platform = slabMesh(4.0f, 2.0f, 0.1f, {0, 0.5f, 0});
  sm::ColliderId cid =
      deformingCollider(w, platform, {{0.0f, {0, 0, 0}}, {1.0f, {0, 0, 0}}, {4.0f, {1.2f, 0, 0}}});
  sm::RigidBodyId b = drop(w, slab(0.3f, 0.3f, 0.05f), {-1.0f, 0.66f, 0.1f});
  auto platformX = [&] { return w.collider(cid).spheres[0].center.x + 2.0f; };
  for (int i = 0; i < 60; ++i) w.step();  // t = 1 s: at rest on it, the platform starts
  const float start = w.body(b).position.x - platformX();
  float carried = 0.0f;
  for (int i = 60; i < 220; ++i) {  // to t = 3.67 s, before the platform stops
    w.step();
    const sm::RigidBody& body = w.body(b);
    const float place = body.position.x - platformX();
    if (i == 90) carried = place;  // t = 1.5 s
    if (i > 90) {
      EXPECT_NEAR(body.linearVelocity.x, 0.4f, 0.01f) << "step " << i;
      EXPECT_NEAR(place, carried, 0.001f) << "step " << i;
    }
  }
  const float slip = start - carried;
  const float coulomb = 0.4f * 0.4f / (2.0f * 0.4f * 9.81f);
  EXPECT_NEAR(slip, coulomb, 0.1f * coulomb);
  EXPECT_LT(std::abs(w.body(b).position.z - 0.1f), 0.002f);  // carried straight, not turned
}

// A 0.3 m ball collider sweeps along +x at 2 m/s, 0.3 m above the ground, into a 0.2 m ball
// at rest on the ground. The oracle: the ball is pushed along +x (the surface velocity's
// direction), at least as fast as the collider while it is pushed, and never overlaps it by
// more than 1 cm.
TEST(RigidBody, DeformingColliderPushesABodyAlongItsMotion) {
  sm::PhysicsWorld w;
  sm::SphereMesh ball;
  ball.spheres = {{{0, 0.3f, 0}, 0.3f}};
  sm::ColliderId cid = deformingCollider(w, ball, {{0.0f, {-1, 0, 0}}, {2.0f, {3, 0, 0}}});
  sm::RigidBodyId b = drop(w, sphere(0.2f), {0, 0.2f, 0.02f});
  float deepest = 0.0f;
  for (int i = 0; i < 60; ++i) {  // 1 s: contact from about 0.25 s on
    w.step();
    glm::vec3 c = w.collider(cid).spheres[0].center;
    deepest = std::max(deepest, 0.5f - glm::length(w.body(b).position - c));
  }
  const sm::RigidBody& body = w.body(b);
  EXPECT_LT(deepest, 0.01f);
  EXPECT_GE(body.linearVelocity.x, 1.9f);
  // Along the line of centres: the ball sits 2 cm off the collider's path in z and y.
  EXPECT_LT(std::abs(body.linearVelocity.z), 0.1f * body.linearVelocity.x);
  EXPECT_GT(body.linearVelocity.z, 0.0f);
  EXPECT_GT(body.position.x, w.collider(cid).spheres[0].center.x + 0.45f);
}

// Five thin vertical rods (1 cm radius, at irregular z) in one deforming collider sweep along
// +x at 1 m/s into the side of a 1 m slab (5 cm radius) lying on the ground. The body's own
// collision spheres alone leave dips between them along the slab's rounded edge that a rod
// thinner than their spacing slides into; the collider's shape is also tested against the
// body's exact solid. Oracle: the exact distance between the two shapes (pair_query.h) after
// every step; the rods never sink more than 5 mm into the slab, which is pushed along +x.
TEST(RigidBody, ThinDeformingColliderDoesNotSinkIntoABody) {
  sm::PhysicsWorld w;
  sm::SphereMesh rods;
  for (float z : {-0.31f, -0.17f, -0.04f, 0.09f, 0.23f}) {
    const uint32_t first = uint32_t(rods.spheres.size());
    rods.spheres.push_back({{-0.7f, 0.0f, z}, 0.01f});
    rods.spheres.push_back({{-0.7f, 0.4f, z}, 0.01f});
    rods.segments.push_back({first, first + 1});
  }
  sm::ColliderId cid = deformingCollider(w, rods, {{0.0f, {0, 0, 0}}, {2.0f, {2, 0, 0}}});
  sm::RigidBodyId b = drop(w, slab(1.0f, 1.0f, 0.05f), {0.0f, 0.05f, 0.0f});
  float deepest = 0.0f;
  for (int i = 0; i < 60; ++i) {  // 1 s: contact from about 0.15 s on
    w.step();
    const sm::RigidBody& body = w.body(b);
    const sm::ShapeInstance placed{body.shape.get(),
                                   {body.orientation, body.shapeToWorld(glm::vec3(0.0f)), 1.0f}};
    const sm::ShapeInstance collider{w.collider(cid).shape.get(), {}};
    if (auto d = sm::distance(placed, collider, 0.0f))
      deepest = std::max(deepest, -d->pair.distance);
  }
  EXPECT_LT(deepest, 0.005f);
  EXPECT_GT(w.body(b).position.x, 0.2f);
  EXPECT_TRUE(finite(w.body(b).position));
}

// Nearly parallel capsules (0.5-1 m axes 1e-4 to 1e-3 rad apart, overlapping along their
// length) whose true gap is 0.2 mm inside the 10 mm contact margin must get contacts: the
// primitive-pair cull may not drop them. The cases are those where Ericson's segment distance
// in float (a e - b^2 loses its digits) overestimates the double one by over 0.2 mm: the ones
// a float cull dropped. Oracle: pair_query's exact capsule distance sets the radii. Seeded.
TEST(RigidBody, NearlyParallelCapsulesWithinTheMarginGetContacts) {
  // Ericson 5.1.9 in T (float: the adversary that picks the cases; double: their reference).
  auto segment2 = []<typename T>(T, glm::vec3 p1f, glm::vec3 q1f, glm::vec3 p2f, glm::vec3 q2f) {
    using V = glm::vec<3, T>;
    const V p1(p1f), q1(q1f), p2(p2f), q2(q2f);
    const V d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const T a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r), c = glm::dot(d1, r);
    const T b = glm::dot(d1, d2), den = a * e - b * b;
    T s = den > T(0) ? std::clamp((b * f - c * e) / den, T(0), T(1)) : T(0);
    T t = (b * s + f) / e;
    if (t < T(0)) t = T(0), s = std::clamp(-c / a, T(0), T(1));
    if (t > T(1)) t = T(1), s = std::clamp((b - c) / a, T(0), T(1));
    const V w = (p1 + s * d1) - (p2 + t * d2);
    return std::sqrt(glm::dot(w, w));
  };
  auto capsuleAt = [](glm::vec3 p, glm::vec3 q, float r) {
    sm::SphereMesh m;
    m.spheres = {{p, r}, {q, r}};
    m.segments = {{0, 1}};
    return std::make_shared<const sm::Shape>(m);
  };
  uint32_t state = 3u;
  auto u = [&] {  // in [-1, 1)
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / float(1u << 23) - 1.0f;
  };
  const float margin = 0.01f;
  int tried = 0, missed = 0;
  for (int it = 0; it < 4000000 && tried < 20; ++it) {
    const float length = 0.75f + 0.25f * u();
    const glm::vec3 dir = glm::normalize(glm::vec3(u(), u(), u()));
    const glm::vec3 perp = glm::normalize(glm::cross(dir, glm::vec3(u(), u(), u())));
    const float angle = 1e-4f + 4.5e-4f * (u() + 1.0f);
    const glm::vec3 p1(0.2f * u(), 0.2f * u(), 0.2f * u()), q1 = p1 + length * dir;
    const glm::vec3 p2 = p1 + 0.02f * glm::vec3(u(), u(), u()) + dir * (length * u());
    const glm::vec3 q2 = p2 + length * (0.75f + 0.25f * u()) * glm::normalize(dir + angle * perp);
    if (segment2(0.0f, p1, q1, p2, q2) - segment2(0.0, p1, q1, p2, q2) < 2e-4) continue;
    const auto thin0 = capsuleAt(p1, q1, 0.001f), thin1 = capsuleAt(p2, q2, 0.001f);
    const float axes =
        sm::distance(sm::ShapeInstance{thin0.get(), {}}, sm::ShapeInstance{thin1.get(), {}})
            ->pair.distance +
        0.002f;
    const float r = 0.5f * (axes - (margin - 2e-4f));
    if (r < 0.002f) continue;
    ++tried;
    sm::PhysicsSettings s;
    s.groundPlane = false;
    s.gravity = {0, 0, 0};
    s.contactMargin = margin;
    sm::PhysicsWorld w(s);
    sm::RigidBodyDef d;
    d.shape = capsuleAt(p1, q1, r);
    w.createBody(d);
    d.shape = capsuleAt(p2, q2, r);
    w.createBody(d);
    w.step();
    if (w.stats().rigidContacts == 0) ++missed;
  }
  EXPECT_EQ(tried, 20);
  EXPECT_EQ(missed, 0);
}

TEST(RigidBody, FastBodyDoesNotTunnelThroughAThinSlabAtTheSpeedCap) {
  sm::PhysicsSettings s;
  s.groundPlane = false;
  s.gravity = {0, 0, 0};
  sm::PhysicsWorld w(s);
  sm::RigidBodyDef wall;
  wall.type = sm::RigidBodyType::Static;
  wall.shape = slab(2.0f, 2.0f, 0.01f);  // 2 cm thick
  w.createBody(wall);
  sm::RigidBodyDef d;
  d.shape = sphere(0.05f);
  d.position = {0.1f, 1.0f, 0.0f};
  d.linearVelocity = {0, -s.maxLinearSpeed, 0};
  sm::RigidBodyId b = w.createBody(d);
  for (int i = 0; i < 30; ++i) w.step();
  EXPECT_GT(w.body(b).position.y, 0.0f);
  EXPECT_TRUE(finite(w.body(b).position));
}

TEST(RigidBody, BadDefinitionsAreRejected) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef d;
  EXPECT_THROW(w.createBody(d), sm::Error);  // no shape
  d.shape = sphere(0.1f);
  d.density = 0.0f;
  EXPECT_THROW(w.createBody(d), sm::Error);
  d.density = -5.0f;
  EXPECT_THROW(w.createBody(d), sm::Error);
  d.density = 1000.0f;
  d.position = {NAN, 0, 0};
  EXPECT_THROW(w.createBody(d), sm::Error);
  d.position = {0, 0, 0};
  d.restitution = 2.0f;
  EXPECT_THROW(w.createBody(d), sm::Error);
  d.restitution = 0.0f;
  for (float bad : {-0.001f, NAN, INFINITY}) {
    d.rollingResistance = bad;
    EXPECT_THROW(w.createBody(d), sm::Error) << bad;
  }
  d.rollingResistance = 0.0f;
  d.shape = sphere(0.0f);  // a point: zero volume, zero mass
  EXPECT_THROW(w.createBody(d), sm::Error);
  d.type = sm::RigidBodyType::Static;  // static bodies need no mass
  EXPECT_NO_THROW(w.createBody(d));
  EXPECT_THROW(sm::Shape(sm::SphereMesh{}), sm::Error);  // an empty sphere-mesh
  sm::DeformingColliderDef c;
  const sm::SphereMesh still = slab(1.0f, 1.0f, 0.05f)->mesh();
  c.animation = std::make_shared<const sm::DeformingShape>(
      still, std::vector<sm::SphereKeyframe>{{0.0f, still.spheres}}, false);
  for (float bad : {-0.001f, NAN, INFINITY}) {
    c.rollingResistance = bad;
    EXPECT_THROW(w.createDeformingCollider(c), sm::Error) << bad;
  }
  c.rollingResistance = 0.001f;
  EXPECT_NO_THROW(w.createDeformingCollider(c));
}

TEST(RigidBody, BadTimeStepsAreRejectedOrCapped) {
  sm::PhysicsSettings s;
  s.timeStep = 0.0f;
  EXPECT_THROW(sm::PhysicsWorld{s}, sm::Error);
  s.timeStep = NAN;
  EXPECT_THROW(sm::PhysicsWorld{s}, sm::Error);
  s = {};
  s.substeps = 0;
  EXPECT_THROW(sm::PhysicsWorld{s}, sm::Error);
  for (float bad : {-0.01f, NAN, INFINITY}) {
    s = {};
    s.maxSeparationSpeed = bad;
    EXPECT_THROW(sm::PhysicsWorld{s}, sm::Error);
  }
  for (float bad : {0.0f, -1.0f, NAN, -INFINITY}) {
    s = {};
    s.maxDepenetrationSpeed = bad;
    EXPECT_THROW(sm::PhysicsWorld{s}, sm::Error);
  }
  for (float bad : {-0.001f, NAN, INFINITY}) {
    s = {};
    s.groundRollingResistance = bad;
    EXPECT_THROW(sm::PhysicsWorld{s}, sm::Error);
  }
  s = {};
  s.maxDepenetrationSpeed = INFINITY;  // overlaps corrected at once
  EXPECT_NO_THROW(sm::PhysicsWorld{s});
  sm::PhysicsWorld w;
  sm::RigidBodyId b = drop(w, sphere(0.2f), {0, 1, 0});
  EXPECT_THROW(w.update(NAN), sm::Error);
  EXPECT_THROW(w.update(-1.0f), sm::Error);
  EXPECT_EQ(w.update(1e9f), w.settings().maxStepsPerUpdate);
  EXPECT_EQ(w.update(0.5f / 60.0f), 0);
  EXPECT_EQ(w.update(0.5f / 60.0f), 1);
  EXPECT_TRUE(finite(w.body(b).position));
}

TEST(RigidBody, SoakOfTumblingBodiesStaysFiniteWithBoundedEnergy) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef scenery;
  scenery.type = sm::RigidBodyType::Static;
  scenery.shape = capsule(3.0f, 0.3f);
  scenery.position = {0, 0.3f, 0};
  w.createBody(scenery);
  std::shared_ptr<const sm::Shape> shapes[3] = {sphere(0.15f), capsule(0.4f, 0.1f),
                                                slab(0.3f, 0.2f, 0.05f)};
  for (int i = 0; i < 24; ++i) {
    sm::RigidBodyDef d;
    d.shape = shapes[i % 3];
    d.position = {-1.0f + 0.09f * i, 1.0f + 0.35f * i, 0.07f * (i % 5) - 0.14f};
    d.orientation = glm::angleAxis(0.7f * i, glm::normalize(glm::vec3(1, 2, 3)));
    d.angularVelocity = {0.3f * (i % 4), 1.0f, 0.0f};
    d.restitution = 0.2f;
    w.createBody(d);
  }
  double e0 = w.kineticEnergy() + w.potentialEnergy();
  double lowest = 1e30;
  for (int i = 0; i < 3000; ++i) {
    w.step();
    double e = w.kineticEnergy() + w.potentialEnergy();
    ASSERT_TRUE(std::isfinite(e)) << "step " << i;
    ASSERT_LE(e, e0 + 1.0) << "energy grew at step " << i;
    lowest = std::min(lowest, e);
  }
  for (size_t i = 0; i < w.bodyCount(); ++i) {
    const sm::RigidBody& b = w.body({uint32_t(i)});
    EXPECT_TRUE(finite(b.position));
    EXPECT_GT(b.position.y, 0.0f);
  }
  // Spheres and capsules may still roll (there is no rolling resistance); slabs cannot.
  for (size_t i = 1; i < w.bodyCount(); i += 3) {
    const sm::RigidBody& b = w.body({uint32_t(i + 2)});
    EXPECT_LT(glm::length(b.linearVelocity), 0.05f) << "slab " << i + 2;
  }
}
