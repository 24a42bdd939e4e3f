// Cloth: constraint construction, hanging with pins, draping over a static sphere-mesh with the
// exact distance, friction, coupling with a light dynamic body, animated (deforming) colliders
// with the contact velocity, far from the origin, bad input, and a soak with bounded energy.

#include <algorithm>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "spheremesh/error.h"
#include "spheremesh/physics_world.h"

namespace sm = spheremesh;

namespace {

std::shared_ptr<const sm::Shape> sphere(glm::vec3 c, float r) {
  sm::SphereMesh m;
  m.spheres = {{c, r}};
  return std::make_shared<const sm::Shape>(m);
}

// A square slab (rectangle in y = 0 swept by r), half size a.
sm::SphereMesh slabMesh(float a, float r, glm::vec3 offset = glm::vec3(0.0f)) {
  sm::SphereMesh m;
  m.spheres = {{offset + glm::vec3(-a, 0, -a), r},
               {offset + glm::vec3(a, 0, -a), r},
               {offset + glm::vec3(a, 0, a), r},
               {offset + glm::vec3(-a, 0, a), r}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

sm::ClothDef square(float size, uint32_t n, float height) {
  return sm::makeGridCloth({-size / 2, height, -size / 2}, {size, 0, 0}, {0, 0, size}, n, n);
}

glm::vec3 centroid(const sm::Cloth& c) {
  glm::vec3 s(0.0f);
  for (glm::vec3 p : c.particles.position) s += p;
  return s / float(c.particles.size());
}

bool allFinite(const sm::Cloth& c) {
  for (glm::vec3 p : c.particles.position)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  return true;
}

}  // namespace

TEST(Cloth, GridConstraintCounts) {
  sm::ClothDef d = sm::makeGridCloth({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 4, 3);
  EXPECT_EQ(d.positions.size(), 12u);
  EXPECT_EQ(d.stretch.size(), 3u * 3 + 4u * 2);  // rows + columns
  EXPECT_EQ(d.shear.size(), 2u * 3 * 2);         // two diagonals per quad
  EXPECT_EQ(d.bend.size(), 2u * 3 + 4u * 1);
  EXPECT_EQ(d.triangles.size(), 12u);
  sm::Cloth c = sm::makeCloth(d);
  float mass = 0.0f;
  for (float m : c.mass) mass += m;
  EXPECT_NEAR(mass, d.areaDensity * 1.0f, 1e-5f);
}

TEST(Cloth, TriangleMeshDerivesStretchAndBending) {
  sm::ClothDef d;
  d.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}};
  sm::Cloth c = sm::makeCloth(d);
  EXPECT_EQ(c.stretch.size(), 5u);
  EXPECT_EQ(c.shear.size(), 0u);
  ASSERT_EQ(c.bend.size(), 1u);
  EXPECT_EQ(std::minmax(c.bend[0].a, c.bend[0].b), std::minmax(1u, 3u));
}

TEST(Cloth, HangsFromPinsWithLittleStretch) {
  sm::PhysicsSettings s;
  s.groundPlane = false;
  sm::PhysicsWorld w(s);
  sm::ClothDef d = sm::makeGridCloth({0, 2, 0}, {1, 0, 0}, {0, 0, 1}, 16, 16);
  d.pinned = {0, 15};
  sm::ClothId id = w.createCloth(d);
  for (int i = 0; i < 240; ++i) w.step();
  const sm::Cloth& c = w.cloth(id);
  ASSERT_TRUE(allFinite(c));
  EXPECT_EQ(c.particles.position[0], d.positions[0]);
  EXPECT_EQ(c.particles.position[15], d.positions[15]);
  float worst = 0.0f;
  for (const sm::DistanceConstraint& k : c.stretch)
    worst = std::max(
        worst,
        glm::length(c.particles.position[k.a] - c.particles.position[k.b]) / k.restLength - 1.0f);
  EXPECT_LT(worst, 0.05f);
  EXPECT_LT(centroid(c).y, 1.7f);  // it fell and hangs
}

TEST(Cloth, DrapesOverAStaticSphereWithoutPenetrating) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef ball;
  ball.type = sm::RigidBodyType::Static;
  ball.shape = sphere({0, 0, 0}, 0.4f);
  ball.position = {0, 0.5f, 0};
  w.createBody(ball);
  sm::ClothDef d = square(1.5f, 24, 1.1f);
  d.thickness = 0.02f;
  sm::ClothId id = w.createCloth(d);
  for (int i = 0; i < 180; ++i) w.step();
  const sm::Cloth& c = w.cloth(id);
  ASSERT_TRUE(allFinite(c));
  float minDistance = 1e9f, topY = -1e9f;
  for (glm::vec3 p : c.particles.position) {
    minDistance = std::min(minDistance, glm::length(p - glm::vec3(0, 0.5f, 0)) - 0.4f);
    if (std::abs(p.x) < 0.05f && std::abs(p.z) < 0.05f) topY = std::max(topY, p.y);
  }
  EXPECT_GT(minDistance, 0.01f - 0.003f);  // the particle radius, less a little slack
  EXPECT_NEAR(topY, 0.9f + 0.01f, 0.01f);  // resting on top of the ball
  EXPECT_GT(w.stats().particleContacts, 0u);
}

TEST(Cloth, FrictionHoldsOrLetsGoOnTheGround) {
  auto slide = [](float mu) {
    sm::PhysicsSettings s;
    s.groundStaticFriction = s.groundDynamicFriction = mu;
    sm::PhysicsWorld w(s);
    sm::ClothDef d = square(0.5f, 8, 0.01f);
    d.staticFriction = d.dynamicFriction = mu;
    sm::ClothId id = w.createCloth(d);
    for (glm::vec3& v : w.cloth(id).particles.velocity) v = {2, 0, 0};
    for (int i = 0; i < 60; ++i) w.step();
    return centroid(w.cloth(id)).x;
  };
  float free = slide(0.0f), held = slide(0.8f);
  EXPECT_GT(free, 1.5f);  // damping 0.2/s only
  EXPECT_LT(held, 0.5f);  // Coulomb: about v^2 / (2 mu g) = 0.25 m
}

// The degenerate case of a cloth far from the origin: 1 km out a float position steps by 6e-5 m,
// and velocities taken as the change of world positions over a 1/600 s substep stepped by 0.037
// m/s; a cloth sliding from 1 m/s on the ground went 2.4 m and moved on at 0.8 m/s, against 0.15 m
// near the origin. Oracle: the same scenes near the origin, on the ground (a fixed plane), over a
// static ball (a fixed plane per particle) and over a kinematic one (a moving body's contact).
TEST(Cloth, FarFromTheOriginMovesAsNearIt) {
  auto run = [](float x0, int scene) {
    sm::PhysicsWorld w;
    if (scene > 0) {
      sm::RigidBodyDef ball;
      ball.type = scene == 1 ? sm::RigidBodyType::Static : sm::RigidBodyType::Kinematic;
      ball.shape = sphere({0, 0, 0}, 0.4f);
      ball.position = {x0, 0.5f, 0};
      w.createBody(ball);
    }
    sm::ClothDef d = scene == 0 ? square(0.5f, 8, 0.01f) : square(1.5f, 16, 1.1f);
    for (glm::vec3& p : d.positions) p.x += x0;
    const sm::ClothId id = w.createCloth(d);
    if (scene == 0)
      for (glm::vec3& v : w.cloth(id).particles.velocity) v = {1, 0, 0};
    for (int i = 0; i < 60; ++i) w.step();
    return centroid(w.cloth(id)) - glm::vec3(x0, 0, 0);
  };
  // After 1 s. The slide agrees within 0.1 mm (it was 848 mm off); a draped cloth's folds
  // amplify the start's rounding (its particles are placed to 6e-5 m out there): 1.1-1.3 mm now,
  // 15-27 mm before, and 0.1-0.2 mm between 0 and 10 m.
  for (int scene = 0; scene < 3; ++scene) {
    const glm::vec3 near = run(0.0f, scene), far = run(1000.0f, scene);
    EXPECT_LT(glm::length(far - near), scene == 0 ? 1e-3f : 3e-3f) << "scene " << scene;
  }
}

TEST(Cloth, PushesALightDynamicBodyBack) {
  sm::PhysicsWorld w;
  sm::ClothDef d = square(1.0f, 16, 1.0f);
  d.pinned = {0, 15, 16 * 15, 16 * 16 - 1};  // a trampoline held at its corners
  d.areaDensity = 0.5f;
  d.stretchCompliance = 1e-5f;
  sm::ClothId cid = w.createCloth(d);
  sm::RigidBodyDef b;
  b.shape = sphere({0, 0, 0}, 0.1f);
  b.density = 50.0f;  // 0.2 kg, about the cloth's mass
  b.position = {0, 1.3f, 0};
  sm::RigidBodyId bid = w.createBody(b);
  // The body keeps bouncing gently on the lightly damped trampoline (about 0.2 m/s at most,
  // period about 0.2 s), so its speed at one instant depends on the phase: over the last second
  // its mean velocity is near zero (it neither falls through nor drifts) and it is never fast.
  glm::vec3 meanVelocity(0.0f);
  float fastest = 0.0f;
  for (int i = 0; i < 240; ++i) {
    w.step();
    if (i < 180) continue;
    meanVelocity += w.body(bid).linearVelocity / 60.0f;
    fastest = std::max(fastest, glm::length(w.body(bid).linearVelocity));
  }
  const sm::RigidBody& body = w.body(bid);
  EXPECT_TRUE(allFinite(w.cloth(cid)));
  EXPECT_GT(body.position.y, 0.6f);  // held up by the cloth, not on the ground
  EXPECT_LT(body.position.y, 1.0f);  // and the cloth gave way under it
  EXPECT_LT(glm::length(meanVelocity), 0.05f);
  EXPECT_LT(fastest, 0.4f);
  // The cloth is under the body.
  glm::vec3 mid = w.cloth(cid).particles.position[16 * 8 + 8];
  EXPECT_LT(mid.y, body.position.y - 0.09f);
}

TEST(Cloth, GrowingAnimatedSphereMeshPushesClothOut) {
  sm::SphereMesh m;
  m.spheres = {{{-0.2f, 0.3f, 0}, 0.1f}, {{0.2f, 0.3f, 0}, 0.1f}};
  m.segments = {{0, 1}};
  std::vector<sm::SphereKeyframe> keys(2);
  keys[0] = {0.0f, m.spheres};
  keys[1] = {1.0f, {{{-0.2f, 0.3f, 0}, 0.25f}, {{0.2f, 0.3f, 0}, 0.25f}}};
  sm::PhysicsWorld w;
  sm::DeformingColliderDef cd;
  cd.animation = std::make_shared<const sm::DeformingShape>(m, keys, false);
  sm::ColliderId col = w.createDeformingCollider(cd);
  sm::ClothDef d = square(1.2f, 20, 0.45f);
  sm::ClothId id = w.createCloth(d);
  for (int i = 0; i < 90; ++i) w.step();
  const sm::Shape& shape = *w.collider(col).shape;
  EXPECT_NEAR(w.collider(col).spheres[0].radius, 0.25f, 1e-5f);
  float minDistance = 1e9f;
  for (glm::vec3 p : w.cloth(id).particles.position)
    minDistance = std::min(minDistance, shape.signedDistance(p));
  EXPECT_GT(minDistance, 0.01f - 0.003f);
  EXPECT_GT(centroid(w.cloth(id)).y, 0.3f);
}

TEST(Cloth, FrictionFollowsAMovingAnimatedSurface) {
  // A slab sliding sideways under a cloth lying on it carries the cloth along when there is
  // friction (the contact velocity counts), and slides out beneath it when there is none.
  auto carried = [](float mu) {
    std::vector<sm::SphereKeyframe> keys(2);
    keys[0] = {0.0f, slabMesh(0.6f, 0.05f, {0, 0.3f, 0}).spheres};
    keys[1] = {2.0f, slabMesh(0.6f, 0.05f, {1.0f, 0.3f, 0}).spheres};
    sm::PhysicsWorld w;
    sm::DeformingColliderDef cd;
    cd.animation = std::make_shared<const sm::DeformingShape>(slabMesh(0.6f, 0.05f), keys, false);
    cd.staticFriction = cd.dynamicFriction = mu;
    w.createDeformingCollider(cd);
    sm::ClothDef d = square(0.4f, 8, 0.36f);
    d.staticFriction = d.dynamicFriction = mu;
    sm::ClothId id = w.createCloth(d);
    for (int i = 0; i < 60; ++i) w.step();  // 1 s: the slab moved 0.5 m
    return centroid(w.cloth(id)).x;
  };
  EXPECT_NEAR(carried(1.0f), 0.5f, 0.05f);
  EXPECT_NEAR(carried(0.0f), 0.0f, 0.05f);
}

TEST(Cloth, BadDefinitionsAreRejected) {
  sm::ClothDef d = square(1.0f, 4, 1.0f);
  d.thickness = 0.0f;
  EXPECT_THROW(sm::makeCloth(d), sm::Error);
  d = square(1.0f, 4, 1.0f);
  d.positions[3].x = NAN;
  EXPECT_THROW(sm::makeCloth(d), sm::Error);
  d = square(1.0f, 4, 1.0f);
  d.pinned = {99};
  EXPECT_THROW(sm::makeCloth(d), sm::Error);
  d = square(1.0f, 4, 1.0f);
  d.bendCompliance = -1.0f;
  EXPECT_THROW(sm::makeCloth(d), sm::Error);
  d = square(1.0f, 4, 1.0f);
  d.positions.push_back({5, 5, 5});  // in no face, not pinned: no mass
  EXPECT_THROW(sm::makeCloth(d), sm::Error);
  EXPECT_THROW(sm::makeGridCloth({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 1, 5), sm::Error);
  sm::SphereMesh m;
  m.spheres = {{{0, 0, 0}, 1.0f}};
  EXPECT_THROW(sm::DeformingShape(m, {}), sm::Error);
  EXPECT_THROW(sm::DeformingShape(m, {{0.0f, {}}}), sm::Error);  // wrong sphere count
  EXPECT_THROW(sm::DeformingShape(m, {{1.0f, m.spheres}, {0.5f, m.spheres}}), sm::Error);
}

TEST(Cloth, SoakOverSphereMeshStaysFiniteWithBoundedEnergy) {
  sm::PhysicsWorld w;
  sm::RigidBodyDef table;
  table.type = sm::RigidBodyType::Static;
  table.shape = std::make_shared<const sm::Shape>(slabMesh(0.4f, 0.05f));
  table.position = {0, 0.6f, 0};
  w.createBody(table);
  sm::ClothId id = w.createCloth(square(1.2f, 16, 1.0f));
  double e0 = w.kineticEnergy() + w.potentialEnergy();
  for (int i = 0; i < 2000; ++i) {
    w.step();
    double e = w.kineticEnergy() + w.potentialEnergy();
    ASSERT_TRUE(std::isfinite(e)) << "step " << i;
    ASSERT_LE(e, e0 + 1e-3) << "step " << i;
  }
  EXPECT_TRUE(allFinite(w.cloth(id)));
  EXPECT_LT(w.kineticEnergy(), 1e-2);
}
