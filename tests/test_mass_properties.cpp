// Mass properties from the exact signed distance against closed forms: sphere, capsule, and a
// rounded slab (a rectangle swept by a ball: box + half-cylinders + quarter balls).

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "spheremesh/error.h"
#include "spheremesh/mass_properties.h"

namespace sm = spheremesh;
constexpr double kPi = std::numbers::pi;

namespace {

sm::Shape sphereShape(glm::vec3 c, float r) {
  sm::SphereMesh m;
  m.spheres = {{c, r}};
  return sm::Shape(m);
}

sm::Shape capsuleShape(float length, float r) {
  sm::SphereMesh m;
  m.spheres = {{{-0.5f * length, 0, 0}, r}, {{0.5f * length, 0, 0}, r}};
  m.segments = {{0, 1}};
  return sm::Shape(m);
}

// Rectangle [-a/2, a/2] x [-b/2, b/2] in the plane z = 0, swept by a ball of radius r.
sm::Shape slabShape(float a, float b, float r) {
  sm::SphereMesh m;
  m.spheres = {{{-a / 2, -b / 2, 0}, r},
               {{a / 2, -b / 2, 0}, r},
               {{a / 2, b / 2, 0}, r},
               {{-a / 2, b / 2, 0}, r}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return sm::Shape(m);
}

struct Moments {
  double volume, sxx, syy, szz;  // integrals of 1, x^2, y^2, z^2 over the solid
};

Moments slabMoments(double a, double b, double r) {
  Moments m{};
  // Box a x b x 2r.
  m.volume += a * b * 2 * r;
  m.sxx += a * a * a / 12 * b * 2 * r;
  m.syy += b * b * b / 12 * a * 2 * r;
  m.szz += 8 * r * r * r / 12 * a * b;
  // Half-cylinders: over a half disc (u > 0), int 1 = pi r^2 / 2, int u = 2 r^3 / 3,
  // int u^2 = int z^2 = pi r^4 / 8.
  double hd = kPi * r * r / 2, hu = 2 * r * r * r / 3, hu2 = kPi * r * r * r * r / 8;
  // Two along y at x = +-a/2 (length b), two along x at y = +-b/2 (length a).
  m.volume += 2 * b * hd + 2 * a * hd;
  m.sxx += 2 * b * (a * a / 4 * hd + a * hu + hu2) + 2 * (a * a * a / 12) * hd;
  m.syy += 2 * a * (b * b / 4 * hd + b * hu + hu2) + 2 * (b * b * b / 12) * hd;
  m.szz += 2 * b * hu2 + 2 * a * hu2;
  // Four quarter balls (u, v > 0): int 1 = pi r^3 / 3, int u = pi r^4 / 8, int u^2 = pi r^5 / 15.
  double qv = kPi * r * r * r / 3, qu = kPi * std::pow(r, 4) / 8, qu2 = kPi * std::pow(r, 5) / 15;
  m.volume += 4 * qv;
  m.sxx += 4 * (a * a / 4 * qv + a * qu + qu2);
  m.syy += 4 * (b * b / 4 * qv + b * qu + qu2);
  m.szz += 4 * qu2;
  return m;
}

void expectNear(double got, double want, double relTol, const char* what) {
  EXPECT_NEAR(got, want, relTol * std::abs(want)) << what;
}

}  // namespace

TEST(MassProperties, SphereMatchesClosedForm) {
  const float r = 0.5f, density = 1000.0f;
  sm::MassProperties mp = sm::computeMassProperties(sphereShape({1, 2, 3}, r), density);
  double v = 4.0 / 3.0 * kPi * r * r * r, m = v * density;
  expectNear(mp.volume, v, 0.005, "volume");
  expectNear(mp.mass, m, 0.005, "mass");
  EXPECT_NEAR(mp.centerOfMass.x, 1.0f, 1e-3f);
  EXPECT_NEAR(mp.centerOfMass.y, 2.0f, 1e-3f);
  EXPECT_NEAR(mp.centerOfMass.z, 3.0f, 1e-3f);
  for (int i = 0; i < 3; ++i) {
    expectNear(mp.inertia[i][i], 0.4 * m * r * r, 0.01, "inertia diagonal");
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      EXPECT_NEAR(mp.inertia[i][j], 0.0, 1e-4 * m * r * r);
    }
  }
}

TEST(MassProperties, CapsuleMatchesClosedForm) {
  const float length = 1.2f, r = 0.3f, density = 500.0f;
  sm::MassProperties mp = sm::computeMassProperties(capsuleShape(length, r), density);
  double mc = density * kPi * r * r * length, mh = density * 2.0 / 3.0 * kPi * r * r * r;
  double axis = mc * r * r / 2 + 2 * mh * 0.4 * r * r;
  double perp = mc * (length * length / 12 + r * r / 4) +
                2 * mh * (0.4 * r * r + length * length / 4 + 3 * length * r / 8);
  expectNear(mp.mass, mc + 2 * mh, 0.005, "mass");
  expectNear(mp.inertia[0][0], axis, 0.01, "axial inertia");
  expectNear(mp.inertia[1][1], perp, 0.01, "perpendicular inertia (y)");
  expectNear(mp.inertia[2][2], perp, 0.01, "perpendicular inertia (z)");
  EXPECT_NEAR(glm::length(mp.centerOfMass), 0.0f, 1e-3f);
}

TEST(MassProperties, RoundedSlabMatchesClosedForm) {
  const float a = 1.0f, b = 0.6f, r = 0.1f, density = 800.0f;
  sm::MassProperties mp =
      sm::computeMassProperties(slabShape(a, b, r), density, sm::MassSettings{96});
  Moments s = slabMoments(a, b, r);
  expectNear(mp.volume, s.volume, 0.01, "volume");
  expectNear(mp.inertia[0][0], density * (s.syy + s.szz), 0.01, "Ixx");
  expectNear(mp.inertia[1][1], density * (s.szz + s.sxx), 0.01, "Iyy");
  expectNear(mp.inertia[2][2], density * (s.sxx + s.syy), 0.01, "Izz");
  EXPECT_NEAR(glm::length(mp.centerOfMass), 0.0f, 1e-3f);
}

TEST(MassProperties, TaperedConeCentreLeansToTheBigEnd) {
  sm::SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.1f}, {{1, 0, 0}, 0.4f}};
  m.segments = {{0, 1}};
  sm::MassProperties mp = sm::computeMassProperties(sm::Shape(m), 1.0f);
  EXPECT_GT(mp.centerOfMass.x, 0.6f);
  EXPECT_NEAR(mp.centerOfMass.y, 0.0f, 1e-3f);
}

TEST(MassProperties, ConvergesWithResolution) {
  sm::Shape s = sphereShape({0, 0, 0}, 1.0f);
  double exact = 4.0 / 3.0 * kPi;
  double e16 = std::abs(sm::computeMassProperties(s, 1, {16}).volume - exact);
  double e64 = std::abs(sm::computeMassProperties(s, 1, {64}).volume - exact);
  EXPECT_LT(e64, e16);
  EXPECT_LT(e64 / exact, 0.002);
}

TEST(MassProperties, DeterministicBits) {
  sm::Shape s = capsuleShape(1.0f, 0.25f);
  sm::MassProperties a = sm::computeMassProperties(s, 1000.0f);
  sm::MassProperties b = sm::computeMassProperties(s, 1000.0f);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.centerOfMass, b.centerOfMass);
}

TEST(MassProperties, BadInputThrows) {
  sm::Shape s = sphereShape({0, 0, 0}, 1.0f);
  EXPECT_THROW(sm::computeMassProperties(s, 0.0f), sm::Error);
  EXPECT_THROW(sm::computeMassProperties(s, -1.0f), sm::Error);
  EXPECT_THROW(sm::computeMassProperties(s, NAN), sm::Error);
  EXPECT_THROW(sm::computeMassProperties(s, 1.0f, {2}), sm::Error);
}

TEST(MassProperties, ZeroVolumeDegenerateShapeThrows) {
  EXPECT_THROW(sm::computeMassProperties(sphereShape({0, 0, 0}, 0.0f), 1.0f), sm::Error);
  sm::SphereMesh m;  // a segment of points: a line, no volume
  m.spheres = {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.0f}};
  m.segments = {{0, 1}};
  EXPECT_THROW(sm::computeMassProperties(sm::Shape(m), 1.0f), sm::Error);
}
