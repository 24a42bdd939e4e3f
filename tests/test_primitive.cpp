// Exact primitive geometry against a slow, obviously-correct oracle: the primitive as a dense
// union of interpolated spheres (2000 along a cone's axis, a barycentric grid over a wedge). The
// exact distance is the minimum over the continuous family, so it must never exceed any oracle
// sphere's distance and must be within the sampling resolution of the oracle's minimum.

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/primitive.h"

namespace spheremesh {
namespace {

struct Oracle {
  std::vector<Sphere> corners;  // the element's corner spheres, for the tight oracle
  std::vector<Sphere> spheres;
  float resolution = 0.0f;  // bound on (oracle minimum - exact minimum)

  float distance(glm::vec3 p) const {
    float best = INFINITY;
    for (const Sphere& s : spheres) best = std::min(best, glm::length(p - s.center) - s.radius);
    return best;
  }
};

Sphere lerp(const Sphere& a, const Sphere& b, float t) {
  return {a.center + t * (b.center - a.center), a.radius + t * (b.radius - a.radius)};
}

Oracle coneOracle(const Sphere& a, const Sphere& b, int samples = 2000) {
  Oracle o;
  o.corners = {a, b};
  for (int k = 0; k < samples; ++k) o.spheres.push_back(lerp(a, b, float(k) / (samples - 1)));
  // f(t) is Lipschitz with constant L + |dr|; the minimiser is within half a step of a sample.
  float lip = glm::length(b.center - a.center) + std::abs(b.radius - a.radius);
  o.resolution = 0.5f * lip / (samples - 1);
  return o;
}

Oracle wedgeOracle(const Sphere& a, const Sphere& b, const Sphere& c, int n = 160) {
  Oracle o;
  o.corners = {a, b, c};
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      float w1 = float(i) / n, w2 = float(j) / n, w0 = 1.0f - w1 - w2;
      o.spheres.push_back({w0 * a.center + w1 * b.center + w2 * c.center,
                           w0 * a.radius + w1 * b.radius + w2 * c.radius});
    }
  float lip = 0.0f;
  for (auto [x, y] : {std::pair{a, b}, {b, c}, {c, a}})
    lip = std::max(lip, glm::length(x.center - y.center) + std::abs(x.radius - y.radius));
  // The nearest grid point is within 1/n in each barycentric coordinate of the minimiser.
  o.resolution = 2.0f * lip / n;
  return o;
}

// A second, tight oracle: f(w) = |p - c(w)| - r(w) is convex over the simplex of interpolation
// weights, and so is its partial minimum over one weight, so nested ternary searches (in double)
// converge to the exact minimum.
double interpolatedDistance(std::span<const Sphere> s, double w1, double w2, glm::dvec3 p) {
  glm::dvec3 c = glm::dvec3(s[0].center);
  double r = s[0].radius;
  if (s.size() >= 2) {
    c += w1 * (glm::dvec3(s[1].center) - glm::dvec3(s[0].center));
    r += w1 * (double(s[1].radius) - double(s[0].radius));
  }
  if (s.size() >= 3) {
    c += w2 * (glm::dvec3(s[2].center) - glm::dvec3(s[0].center));
    r += w2 * (double(s[2].radius) - double(s[0].radius));
  }
  return glm::length(p - c) - r;
}

template <class F>
double ternaryMin(double lo, double hi, F&& f) {
  for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
    double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
    if (f(a) <= f(b))
      hi = b;
    else
      lo = a;
  }
  return f(0.5 * (lo + hi));
}

double ternaryOracle(std::span<const Sphere> s, glm::vec3 pf) {
  glm::dvec3 p(pf);
  if (s.size() == 1) return interpolatedDistance(s, 0, 0, p);
  if (s.size() == 2)
    return ternaryMin(0, 1, [&](double t) { return interpolatedDistance(s, t, 0, p); });
  return ternaryMin(0, 1, [&](double w1) {
    return ternaryMin(0, 1 - w1, [&](double w2) { return interpolatedDistance(s, w1, w2, p); });
  });
}

// Float tolerance at the scale of the test shapes (coordinates of order 1).
constexpr float kTol = 2e-5f;

// Random points far from, near and inside a shape whose corners are @p corners.
std::vector<glm::vec3> probePoints(std::mt19937& rng, std::span<const Sphere> corners, int count) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const Sphere& s : corners) {
    lo = glm::min(lo, s.center - glm::vec3(s.radius));
    hi = glm::max(hi, s.center + glm::vec3(s.radius));
  }
  glm::vec3 mid = 0.5f * (lo + hi), half = 0.5f * (hi - lo) + glm::vec3(1e-3f);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.0f, 1.0f);
  std::vector<glm::vec3> points;
  for (int k = 0; k < count; ++k) {
    float spread = k % 3 == 0 ? 3.0f : (k % 3 == 1 ? 1.2f : 0.6f);  // far, near, mostly inside
    if (k % 5 == 4) {
      // Near a random interpolated sphere's surface, inside or out.
      float w1 = w(rng), w2 = w(rng);
      if (w1 + w2 > 1.0f) w1 = 1.0f - w1, w2 = 1.0f - w2;
      if (corners.size() < 3) w2 = 0.0f;
      if (corners.size() < 2) w1 = 0.0f;
      Sphere s = corners[0];
      glm::vec3 c = corners[0].center;
      float r = corners[0].radius;
      if (corners.size() >= 2) {
        c += w1 * (corners[1].center - s.center);
        r += w1 * (corners[1].radius - s.radius);
      }
      if (corners.size() >= 3) {
        c += w2 * (corners[2].center - s.center);
        r += w2 * (corners[2].radius - s.radius);
      }
      glm::vec3 d(u(rng), u(rng), u(rng));
      if (glm::length(d) < 1e-3f) d = glm::vec3(1, 0, 0);
      points.push_back(c + (r * (0.8f + 0.4f * w(rng))) * glm::normalize(d));
    } else {
      points.push_back(mid + spread * half * glm::vec3(u(rng), u(rng), u(rng)));
    }
  }
  return points;
}

// The closest point lies on the boundary and p - point is distance * normal.
void expectClosestConsistent(const Primitive& prim, glm::vec3 p, float tol = kTol) {
  ClosestPoint c = closest(prim, p);
  EXPECT_NEAR(c.distance, signedDistance(prim, p), tol);
  EXPECT_NEAR(glm::length(c.normal), 1.0f, 1e-5f);
  EXPECT_NEAR(signedDistance(prim, c.point), 0.0f, tol) << "closest point off the boundary";
  glm::vec3 err = (p - c.point) - c.distance * c.normal;
  EXPECT_LT(glm::length(err), tol) << "p - point not along the normal";
  EXPECT_TRUE(std::isfinite(c.point.x) && std::isfinite(c.point.y) && std::isfinite(c.point.z));
}

// Exact <= every oracle sphere (so <= the oracle minimum) and >= minimum - resolution.
void expectMatchesOracle(const Primitive& prim, const Oracle& o, glm::vec3 p) {
  float exact = signedDistance(prim, p), oracle = o.distance(p);
  EXPECT_LE(exact, oracle + kTol) << "p = " << p.x << " " << p.y << " " << p.z;
  EXPECT_GE(exact, oracle - o.resolution - kTol) << "p = " << p.x << " " << p.y << " " << p.z;
  EXPECT_NEAR(exact, ternaryOracle(o.corners, p), kTol)
      << "p = " << p.x << " " << p.y << " " << p.z;
}

void checkAgainstOracle(const Primitive& prim, const Oracle& o, std::mt19937& rng, int count) {
  for (glm::vec3 p : probePoints(rng, cornerSpheres(prim), count)) {
    expectMatchesOracle(prim, o, p);
    expectClosestConsistent(prim, p);
  }
}

Sphere randomSphere(std::mt19937& rng, float maxRadius = 0.6f) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.0f, maxRadius);
  return {{u(rng), u(rng), u(rng)}, r(rng)};
}

// ---- sphere ----------------------------------------------------------------------------------

TEST(PrimitiveSphere, DistanceClosestAndBounds) {
  Primitive s = makeSphere({{1, 2, 3}, 0.5f});
  EXPECT_EQ(s.kind, PrimitiveKind::Sphere);
  EXPECT_NEAR(signedDistance(s, {1, 2, 5}), 1.5f, 1e-6f);
  EXPECT_NEAR(signedDistance(s, {1, 2, 3.25f}), -0.25f, 1e-6f);
  EXPECT_TRUE(contains(s, {1, 2, 3.25f}));
  EXPECT_FALSE(contains(s, {1, 2, 3.5001f}));
  Aabb b = bounds(s);
  EXPECT_EQ(b.min, glm::vec3(0.5f, 1.5f, 2.5f));
  EXPECT_EQ(b.max, glm::vec3(1.5f, 2.5f, 3.5f));
  expectClosestConsistent(s, {4, -1, 0});
}

TEST(PrimitiveSphere, PointAtCentreHasDeterministicNormal) {
  Primitive s = makeSphere({{1, 2, 3}, 0.5f});
  ClosestPoint c = closest(s, {1, 2, 3});
  EXPECT_FLOAT_EQ(c.distance, -0.5f);
  EXPECT_NEAR(glm::length(c.normal), 1.0f, 1e-6f);
  EXPECT_NEAR(signedDistance(s, c.point), 0.0f, 1e-6f);
  ClosestPoint again = closest(s, {1, 2, 3});
  EXPECT_EQ(c.normal, again.normal);
}

TEST(PrimitiveSphere, ZeroRadiusIsAPoint) {
  Primitive s = makeSphere({{0, 0, 0}, 0.0f});
  EXPECT_NEAR(signedDistance(s, {3, 4, 0}), 5.0f, 1e-6f);
  EXPECT_FALSE(contains(s, {0, 0, 0}));
  expectClosestConsistent(s, {0, 0, 0});
}

// ---- round cone ------------------------------------------------------------------------------

TEST(RoundCone, RandomConesMatchOracle) {
  std::mt19937 rng(1234);
  int cones = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Sphere a = randomSphere(rng), b = randomSphere(rng);
    Primitive prim = makeRoundCone(a, b);
    if (prim.kind == PrimitiveKind::RoundCone) ++cones;
    checkAgainstOracle(prim, coneOracle(a, b), rng, 60);
  }
  EXPECT_GT(cones, 20);
}

TEST(RoundCone, ShortcutTEqualsClampXOverLIsNotTheDistance) {
  // A strongly tapered cone: the shortcut overestimates the distance of a point beside the
  // thin end; the exact formula agrees with the oracle.
  Sphere a{{0, 0, 0}, 0.1f}, b{{1, 0, 0}, 0.8f};
  Primitive prim = makeRoundCone(a, b);
  Oracle o = coneOracle(a, b);
  glm::vec3 p(0.2f, 1.0f, 0.0f);
  float x = 0.2f, t = std::clamp(x / 1.0f, 0.0f, 1.0f);
  float shortcut = glm::length(p - lerp(a, b, t).center) - lerp(a, b, t).radius;
  float exact = signedDistance(prim, p);
  EXPECT_LT(exact, shortcut - 0.01f);
  expectMatchesOracle(prim, o, p);
}

TEST(RoundCone, EqualRadiiCylinderCapsule) {
  Sphere a{{0, 0, 0}, 0.3f}, b{{2, 0, 0}, 0.3f};
  Primitive prim = makeRoundCone(a, b);
  ASSERT_EQ(prim.kind, PrimitiveKind::RoundCone);
  EXPECT_NEAR(signedDistance(prim, {1, 1, 0}), 0.7f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, {1, 0.1f, 0}), -0.2f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, {3, 0, 0}), 0.7f, 1e-6f);
  std::mt19937 rng(7);
  checkAgainstOracle(prim, coneOracle(a, b), rng, 200);
}

TEST(RoundCone, ZeroRadiusCorners) {
  std::mt19937 rng(8);
  Sphere a{{0, 0, 0}, 0.0f}, b{{1, 1, 0}, 0.5f};
  checkAgainstOracle(makeRoundCone(a, b), coneOracle(a, b), rng, 200);
  // Both radii zero: the distance to a segment.
  Sphere c{{0, 0, 0}, 0.0f}, d{{2, 0, 0}, 0.0f};
  Primitive seg = makeRoundCone(c, d);
  EXPECT_NEAR(signedDistance(seg, {1, 3, 4}), 5.0f, 1e-6f);
  EXPECT_NEAR(signedDistance(seg, {-3, 4, 0}), 5.0f, 1e-6f);
  checkAgainstOracle(seg, coneOracle(c, d), rng, 100);
}

TEST(RoundCone, OneEndSphereContainingTheOtherIsASphere) {
  Sphere big{{0, 0, 0}, 1.0f}, small{{0.5f, 0, 0}, 0.4f};
  for (Primitive prim : {makeRoundCone(big, small), makeRoundCone(small, big)}) {
    EXPECT_EQ(prim.kind, PrimitiveKind::Sphere);
    EXPECT_EQ(prim.elementKind, PrimitiveKind::RoundCone);
    EXPECT_EQ(prim.cornerCount, 1);
    EXPECT_EQ(prim.corners[0].radius, 1.0f);
    std::mt19937 rng(9);
    checkAgainstOracle(prim, coneOracle(big, small), rng, 100);
  }
  // Internally tangent (|dr| == L) counts as contained.
  EXPECT_EQ(makeRoundCone({{0, 0, 0}, 1.0f}, {{0.5f, 0, 0}, 0.5f}).kind, PrimitiveKind::Sphere);
  // Coincident centres.
  EXPECT_EQ(makeRoundCone({{1, 1, 1}, 0.2f}, {{1, 1, 1}, 0.3f}).kind, PrimitiveKind::Sphere);
  EXPECT_EQ(makeRoundCone({{1, 1, 1}, 0.2f}, {{1, 1, 1}, 0.2f}).kind, PrimitiveKind::Sphere);
}

TEST(RoundCone, NearlyContainedEndStaysFinite) {
  Sphere a{{0, 0, 0}, 1.0f}, b{{0.5f, 0, 0}, 0.5001f};
  Primitive prim = makeRoundCone(a, b);
  ASSERT_EQ(prim.kind, PrimitiveKind::RoundCone);
  EXPECT_TRUE(std::isfinite(prim.cones[0].slope));
  std::mt19937 rng(10);
  checkAgainstOracle(prim, coneOracle(a, b), rng, 100);
}

TEST(RoundCone, PointExactlyOnTheAxis) {
  Sphere a{{0, 0, 0}, 0.2f}, b{{0, 0, 2}, 0.6f};
  Primitive prim = makeRoundCone(a, b);
  Oracle o = coneOracle(a, b);
  for (float z : {-1.0f, -0.2f, 0.0f, 0.5f, 1.0f, 1.7f, 2.0f, 3.0f}) {
    glm::vec3 p(0, 0, z);
    expectMatchesOracle(prim, o, p);
    expectClosestConsistent(prim, p);
  }
  // Inside on the axis the distance is minus r(x / L): every interpolated sphere touches the
  // lateral surface (it is their envelope), and the one centred at p is the deepest.
  EXPECT_NEAR(signedDistance(prim, {0, 0, 1}), -0.4f, 1e-6f);
  ClosestPoint c = closest(prim, {0, 0, 1});
  EXPECT_NEAR(glm::dot(c.normal, glm::vec3(0, 0, 1)), -0.2f, 1e-6f);  // -dr / L
}

TEST(RoundCone, PointAtACentre) {
  Sphere a{{0, 0, 0}, 0.2f}, b{{1, 0.5f, 0}, 0.6f};
  Primitive prim = makeRoundCone(a, b);
  Oracle o = coneOracle(a, b);
  for (glm::vec3 p : {a.center, b.center}) {
    expectMatchesOracle(prim, o, p);
    expectClosestConsistent(prim, p);
  }
}

TEST(RoundCone, PointsInsideHaveNegativeDistance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> w(0.0f, 1.0f);
  Sphere a{{0, 0, 0}, 0.3f}, b{{1, 1, 1}, 0.5f};
  Primitive prim = makeRoundCone(a, b);
  Oracle o = coneOracle(a, b);
  for (int k = 0; k < 200; ++k) {
    Sphere s = lerp(a, b, w(rng));
    glm::vec3 p =
        s.center +
        0.9f * s.radius * glm::normalize(glm::vec3(w(rng) - 0.5f, w(rng) - 0.5f, w(rng) - 0.5f));
    EXPECT_LT(signedDistance(prim, p), 0.0f);
    EXPECT_TRUE(contains(prim, p));
    expectMatchesOracle(prim, o, p);
    expectClosestConsistent(prim, p);
  }
}

TEST(RoundCone, BoundsHoldTheSolid) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    Sphere a = randomSphere(rng), b = randomSphere(rng);
    Primitive prim = makeRoundCone(a, b);
    Aabb box = bounds(prim);
    for (glm::vec3 p : probePoints(rng, cornerSpheres(prim), 50)) {
      ClosestPoint c = closest(prim, p);
      glm::vec3 q = glm::clamp(c.point, box.min, box.max);
      EXPECT_LT(glm::length(q - c.point), kTol);
      EXPECT_GE(signedDistance(prim, p), signedDistance(box, p) - kTol);
    }
  }
}

// ---- wedge -----------------------------------------------------------------------------------

TEST(Wedge, RandomWedgesMatchOracle) {
  std::mt19937 rng(4321);
  int withPlanes = 0, without = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Sphere a = randomSphere(rng, 0.4f), b = randomSphere(rng, 0.4f), c = randomSphere(rng, 0.4f);
    Primitive prim = makeWedge(a, b, c);
    if (prim.kind == PrimitiveKind::Wedge) (prim.hasTangentPlanes ? withPlanes : without)++;
    checkAgainstOracle(prim, wedgeOracle(a, b, c), rng, 40);
  }
  EXPECT_GT(withPlanes, 10);
}

TEST(Wedge, EqualRadiiSlab) {
  Sphere a{{0, 0, 0}, 0.2f}, b{{1, 0, 0}, 0.2f}, c{{0, 1, 0}, 0.2f};
  Primitive prim = makeWedge(a, b, c);
  ASSERT_EQ(prim.kind, PrimitiveKind::Wedge);
  ASSERT_TRUE(prim.hasTangentPlanes);
  EXPECT_NEAR(signedDistance(prim, {0.25f, 0.25f, 1.0f}), 0.8f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, {0.25f, 0.25f, -1.0f}), 0.8f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, {0.25f, 0.25f, 0.05f}), -0.15f, 1e-6f);
  std::mt19937 rng(13);
  checkAgainstOracle(prim, wedgeOracle(a, b, c), rng, 200);
}

TEST(Wedge, ZeroRadiusCornersIsATriangle) {
  Sphere a{{0, 0, 0}, 0.0f}, b{{1, 0, 0}, 0.0f}, c{{0, 1, 0}, 0.0f};
  Primitive prim = makeWedge(a, b, c);
  EXPECT_NEAR(signedDistance(prim, {0.2f, 0.2f, 0.5f}), 0.5f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, {-1.0f, 0.5f, 0.0f}), 1.0f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, {0.2f, 0.2f, 0.0f}), 0.0f, 1e-6f);
  std::mt19937 rng(14);
  checkAgainstOracle(prim, wedgeOracle(a, b, c), rng, 100);
  // One zero-radius corner among positive ones.
  Sphere d{{0, 0, 0}, 0.0f}, e{{1, 0, 0}, 0.3f}, f{{0, 1, 0.2f}, 0.5f};
  checkAgainstOracle(makeWedge(d, e, f), wedgeOracle(d, e, f), rng, 150);
}

TEST(Wedge, NoTangentPlaneIsTheUnionOfEdgeCones) {
  // |n_par| = 0.9 / cos(30 deg) > 1, and no corner or edge cone holds the rest.
  Sphere a{{0, 0, 0}, 0.9f}, b{{1, 0, 0}, 0.0f}, c{{0.5f, std::sqrt(3.0f) / 2, 0}, 0.0f};
  Primitive prim = makeWedge(a, b, c);
  ASSERT_EQ(prim.kind, PrimitiveKind::Wedge);
  EXPECT_FALSE(prim.hasTangentPlanes);
  EXPECT_FALSE(tangentTriangles(prim).has_value());
  std::mt19937 rng(15);
  checkAgainstOracle(prim, wedgeOracle(a, b, c, 200), rng, 200);
}

TEST(Wedge, OneCornerContainingTheRestIsASphere) {
  Sphere big{{0, 0, 0}, 1.0f}, b{{0.3f, 0, 0}, 0.5f}, c{{0, 0.4f, 0}, 0.2f};
  Primitive prim = makeWedge(b, big, c);
  EXPECT_EQ(prim.kind, PrimitiveKind::Sphere);
  EXPECT_EQ(prim.elementKind, PrimitiveKind::Wedge);
  EXPECT_EQ(prim.corners[0].radius, 1.0f);
  std::mt19937 rng(16);
  checkAgainstOracle(prim, wedgeOracle(b, big, c), rng, 100);
}

TEST(Wedge, OneEdgeConeContainingTheRestIsARoundCone) {
  Sphere a{{0, 0, 0}, 1.0f}, b{{4, 0, 0}, 1.0f}, c{{2, 0.2f, 0}, 0.3f};
  Primitive prim = makeWedge(a, c, b);
  EXPECT_EQ(prim.kind, PrimitiveKind::RoundCone);
  EXPECT_EQ(prim.elementKind, PrimitiveKind::Wedge);
  EXPECT_EQ(prim.cornerCount, 2);
  std::mt19937 rng(17);
  checkAgainstOracle(prim, wedgeOracle(a, c, b), rng, 100);
}

TEST(Wedge, CollinearCentres) {
  Sphere a{{0, 0, 0}, 0.1f}, b{{1, 1, 0}, 0.5f}, c{{2, 2, 0}, 0.1f};
  Primitive prim = makeWedge(a, b, c);
  ASSERT_EQ(prim.kind, PrimitiveKind::Wedge);
  EXPECT_FALSE(prim.hasTangentPlanes);
  std::mt19937 rng(18);
  checkAgainstOracle(prim, wedgeOracle(a, b, c), rng, 150);
  // Collinear and equal radii: the outer cone holds the middle sphere.
  EXPECT_EQ(makeWedge({{0, 0, 0}, 0.2f}, {{1, 0, 0}, 0.2f}, {{2, 0, 0}, 0.2f}).kind,
            PrimitiveKind::RoundCone);
}

TEST(Wedge, CoincidentCentres) {
  std::mt19937 rng(19);
  // Two coincident centres: the larger sphere's cone to the third corner holds everything.
  Sphere a{{0, 0, 0}, 0.5f}, b{{0, 0, 0}, 0.3f}, c{{1, 0, 0}, 0.2f};
  Primitive two = makeWedge(a, b, c);
  EXPECT_EQ(two.kind, PrimitiveKind::RoundCone);
  checkAgainstOracle(two, wedgeOracle(a, b, c), rng, 100);
  // Three coincident centres: the largest sphere.
  Primitive three = makeWedge({{1, 2, 3}, 0.1f}, {{1, 2, 3}, 0.4f}, {{1, 2, 3}, 0.2f});
  EXPECT_EQ(three.kind, PrimitiveKind::Sphere);
  EXPECT_EQ(three.corners[0].radius, 0.4f);
  // Coincident with equal radii.
  Sphere s{{0, 0, 0}, 0.3f};
  Primitive same = makeWedge(s, s, {{1, 0, 0}, 0.3f});
  EXPECT_EQ(same.kind, PrimitiveKind::RoundCone);
  checkAgainstOracle(same, wedgeOracle(s, s, {{1, 0, 0}, 0.3f}), rng, 100);
}

TEST(Wedge, PointOnTheTangentPlane) {
  Sphere a{{0, 0, 0}, 0.2f}, b{{1, 0, 0.1f}, 0.35f}, c{{0.2f, 1, 0}, 0.3f};
  Primitive prim = makeWedge(a, b, c);
  ASSERT_TRUE(prim.hasTangentPlanes);
  auto tri = tangentTriangles(prim);
  ASSERT_TRUE(tri.has_value());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(signedDistance(prim, tri->plus[i]), 0.0f, kTol);
    EXPECT_NEAR(signedDistance(prim, tri->minus[i]), 0.0f, kTol);
  }
  glm::vec3 onPlus = (tri->plus[0] + tri->plus[1] + tri->plus[2]) / 3.0f;
  glm::vec3 onMinus = (tri->minus[0] + tri->minus[1] + tri->minus[2]) / 3.0f;
  EXPECT_NEAR(signedDistance(prim, onPlus), 0.0f, kTol);
  EXPECT_NEAR(signedDistance(prim, onMinus), 0.0f, kTol);
  EXPECT_NEAR(signedDistance(prim, onPlus + 0.25f * prim.nPlus), 0.25f, kTol);
  EXPECT_NEAR(signedDistance(prim, onMinus - 0.1f * prim.nMinus), -0.1f, kTol);
  ClosestPoint cp = closest(prim, onPlus + 0.25f * prim.nPlus);
  EXPECT_LT(glm::length(cp.normal - prim.nPlus), 1e-5f);
  EXPECT_LT(glm::length(cp.point - onPlus), kTol);
  // Tangent normals: unit, and tangent to every corner sphere.
  EXPECT_NEAR(glm::length(prim.nPlus), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(prim.nPlus, b.center - a.center), a.radius - b.radius, 1e-5f);
  EXPECT_NEAR(glm::dot(prim.nMinus, c.center - a.center), a.radius - c.radius, 1e-5f);
}

TEST(Wedge, PointAtACentre) {
  Sphere a{{0, 0, 0}, 0.2f}, b{{1, 0, 0.1f}, 0.35f}, c{{0.2f, 1, 0}, 0.3f};
  Primitive prim = makeWedge(a, b, c);
  Oracle o = wedgeOracle(a, b, c);
  glm::vec3 centroid = (a.center + b.center + c.center) / 3.0f;
  for (glm::vec3 p : {a.center, b.center, c.center, centroid}) {
    expectMatchesOracle(prim, o, p);
    expectClosestConsistent(prim, p);
    EXPECT_LT(signedDistance(prim, p), 0.0f);
  }
  // On the centre plane the distance is minus the interpolated radius.
  EXPECT_NEAR(signedDistance(prim, centroid), -(0.2f + 0.35f + 0.3f) / 3.0f, 1e-5f);
}

TEST(Wedge, PointsInsideHaveNegativeDistance) {
  std::mt19937 rng(20);
  std::uniform_real_distribution<float> w(0.0f, 1.0f);
  Sphere a{{0, 0, 0}, 0.3f}, b{{1, 0.2f, 0}, 0.1f}, c{{0.3f, 1, 0.4f}, 0.25f};
  Primitive prim = makeWedge(a, b, c);
  Oracle o = wedgeOracle(a, b, c);
  for (int k = 0; k < 200; ++k) {
    float w1 = w(rng), w2 = w(rng);
    if (w1 + w2 > 1.0f) w1 = 1.0f - w1, w2 = 1.0f - w2;
    float w0 = 1.0f - w1 - w2;
    glm::vec3 centre = w0 * a.center + w1 * b.center + w2 * c.center;
    float r = w0 * a.radius + w1 * b.radius + w2 * c.radius;
    glm::vec3 d = glm::normalize(glm::vec3(w(rng) - 0.5f, w(rng) - 0.5f, w(rng) - 0.5f));
    glm::vec3 p = centre + 0.9f * r * d;
    EXPECT_LT(signedDistance(prim, p), 0.0f);
    EXPECT_TRUE(contains(prim, p));
    expectMatchesOracle(prim, o, p);
    expectClosestConsistent(prim, p);
  }
}

TEST(Wedge, SupportIsTheFarthestCornerPoint) {
  Sphere a{{0, 0, 0}, 0.2f}, b{{1, 0, 0}, 0.5f}, c{{0, 1, 0}, 0.3f};
  Primitive prim = makeWedge(a, b, c);
  glm::vec3 s = support(prim, {1, 0, 0});
  EXPECT_NEAR(s.x, 1.5f, 1e-6f);
  EXPECT_NEAR(signedDistance(prim, s), 0.0f, kTol);
}

}  // namespace
}  // namespace spheremesh
