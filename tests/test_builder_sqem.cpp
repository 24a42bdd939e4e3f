// Spherical quadric (TGB13 section 4) known answers: the cube's six planes, planes tangent to a
// sphere, the radius bounds and the fallbacks.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "spheremesh/sqem.h"

namespace spheremesh {
namespace {

Sqem cubeQuadric(double half, glm::dvec3 centre, double normalSign = 1.0) {
  Sqem q;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      glm::dvec3 n(0.0);
      n[axis] = side;
      q += Sqem::fromPlane(centre + half * n, normalSign * n);
    }
  return q;
}

TEST(Sqem, PlaneQuadricMatchesDefinition) {
  const glm::dvec3 p(0.3, -1.0, 2.0);
  const glm::dvec3 n = glm::normalize(glm::dvec3(1.0, 2.0, -0.5));
  const Sqem q = Sqem::fromPlane(p, n, 2.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const glm::dvec3 c(u(rng), u(rng), u(rng));
    const double r = std::abs(u(rng));
    const double e = glm::dot(n, c - p) + r;
    EXPECT_NEAR(q.evaluate(c, r), 2.5 * e * e, 1e-9);
  }
  EXPECT_DOUBLE_EQ(q.weight(), 2.5);
}

TEST(Sqem, SumAndScaleAreLinear) {
  const Sqem a = Sqem::fromPlane({0, 0, 1}, {0, 0, 1});
  const Sqem b = Sqem::fromPlane({1, 0, 0}, {1, 0, 0}, 3.0);
  Sqem scaled = b;
  scaled *= 2.0;
  const glm::dvec3 c(0.2, 0.4, -0.1);
  EXPECT_NEAR((a + b).evaluate(c, 0.5), a.evaluate(c, 0.5) + b.evaluate(c, 0.5), 1e-12);
  EXPECT_NEAR(scaled.evaluate(c, 0.5), 2.0 * b.evaluate(c, 0.5), 1e-12);
  EXPECT_DOUBLE_EQ(Sqem{}.evaluate(c, 1.0), 0.0);
}

TEST(Sqem, CubeFacePlanesGiveInscribedSphere) {
  const SqemMinimum m = sqemMinimize(cubeQuadric(1.0, glm::dvec3(0.0)));
  EXPECT_EQ(m.solution, SqemSolution::Free);
  EXPECT_NEAR(m.center.x, 0.0, 1e-9);
  EXPECT_NEAR(m.center.y, 0.0, 1e-9);
  EXPECT_NEAR(m.center.z, 0.0, 1e-9);
  EXPECT_NEAR(m.radius, 1.0, 1e-5);  // the regulariser (1e-6) pulls very slightly toward r = 0
  EXPECT_NEAR(m.error, 0.0, 1e-9);
}

TEST(Sqem, CubeOffCentreAndUnregularised) {
  SqemMinimizeOptions o;
  o.regularization = 0.0;
  const SqemMinimum m = sqemMinimize(cubeQuadric(2.5, glm::dvec3(1, -2, 3)), o);
  EXPECT_EQ(m.solution, SqemSolution::Free);
  EXPECT_NEAR(glm::length(m.center - glm::dvec3(1, -2, 3)), 0.0, 1e-9);
  EXPECT_NEAR(m.radius, 2.5, 1e-9);
}

TEST(Sqem, TangentPlanesOfSphereGiveThatSphere) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  const glm::dvec3 c(1.0, 2.0, -3.0);
  const double r = 0.75;
  Sqem q;
  for (int i = 0; i < 40; ++i) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    q += Sqem::fromPlane(c + r * n, n, 0.1 + std::abs(g(rng)));
  }
  SqemMinimizeOptions o;
  o.regularization = 0.0;
  const SqemMinimum m = sqemMinimize(q, o);
  EXPECT_NEAR(glm::length(m.center - c), 0.0, 1e-8);
  EXPECT_NEAR(m.radius, r, 1e-8);
  EXPECT_NEAR(m.error, 0.0, 1e-9);
}

TEST(Sqem, RadiusAboveBoundIsClampedAndCentreResolved) {
  SqemMinimizeOptions o;
  o.maxRadius = 0.5;
  const SqemMinimum m = sqemMinimize(cubeQuadric(1.0, glm::dvec3(0.0)), o);
  EXPECT_EQ(m.solution, SqemSolution::RadiusAtBound);
  EXPECT_DOUBLE_EQ(m.radius, 0.5);
  EXPECT_NEAR(glm::length(m.center), 0.0, 1e-9);
  EXPECT_NEAR(m.error, 6 * 0.25, 1e-6);  // each plane misses by 0.5
}

TEST(Sqem, NegativeRadiusIsClampedToZero) {
  // Inward normals: the free optimum has r = -1; the constrained one is the point r = 0.
  const SqemMinimum m = sqemMinimize(cubeQuadric(1.0, glm::dvec3(0.0), -1.0));
  EXPECT_EQ(m.solution, SqemSolution::RadiusAtBound);
  EXPECT_DOUBLE_EQ(m.radius, 0.0);
  EXPECT_NEAR(glm::length(m.center), 0.0, 1e-6);
  EXPECT_NEAR(m.error, 6.0, 1e-5);
}

TEST(Sqem, SingularWithoutRegulariserFallsBackToSegment) {
  // One plane z = 0, outward +z: any sphere with c.z = -r touches it from inside, so A is rank 1.
  SqemMinimizeOptions o;
  o.regularization = 0.0;
  o.haveSegment = true;
  o.segmentA = {0.0, 0.0, -1.0};
  o.segmentB = {2.0, 0.0, -1.0};
  const SqemMinimum m = sqemMinimize(Sqem::fromPlane({0, 0, 0}, {0, 0, 1}), o);
  EXPECT_EQ(m.solution, SqemSolution::Segment);
  EXPECT_NEAR(m.center.z, -1.0, 1e-12);
  EXPECT_NEAR(m.center.y, 0.0, 1e-12);
  EXPECT_GE(m.center.x, 0.0);
  EXPECT_LE(m.center.x, 2.0);
  EXPECT_NEAR(m.radius, 1.0, 1e-9);
  EXPECT_NEAR(m.error, 0.0, 1e-12);
}

TEST(Sqem, SegmentFallbackRespectsRadiusBound) {
  SqemMinimizeOptions o;
  o.regularization = 0.0;
  o.maxRadius = 0.25;
  o.haveSegment = true;
  o.segmentA = {0.0, 0.0, -1.0};
  o.segmentB = {0.0, 0.0, 1.0};
  // Best on the segment with r <= 0.25: the centre at z = -0.25 (t = 0.375), touching z = 0.
  const SqemMinimum m = sqemMinimize(Sqem::fromPlane({0, 0, 0}, {0, 0, 1}), o);
  EXPECT_EQ(m.solution, SqemSolution::Segment);
  EXPECT_LE(m.radius, 0.25);
  EXPECT_NEAR(m.center.z + m.radius, 0.0, 1e-9);
  EXPECT_NEAR(m.error, 0.0, 1e-12);
}

TEST(Sqem, ZeroQuadricWithoutFallbackGivesReference) {
  SqemMinimizeOptions o;
  o.regularization = 0.0;
  o.referenceCenter = {1, 2, 3};
  o.referenceRadius = 0.5;
  const SqemMinimum m = sqemMinimize(Sqem{}, o);
  EXPECT_EQ(m.solution, SqemSolution::Reference);
  EXPECT_EQ(m.center, glm::dvec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(m.radius, 0.5);
}

TEST(Sqem, RegulariserMakesSinglePlaneSolvable) {
  SqemMinimizeOptions o;
  o.referenceCenter = {0.3, 0.4, -0.2};
  const SqemMinimum m = sqemMinimize(Sqem::fromPlane({0, 0, 0}, {0, 0, 1}), o);
  EXPECT_NE(m.solution, SqemSolution::Reference);
  EXPECT_TRUE(std::isfinite(m.center.x) && std::isfinite(m.radius));
  EXPECT_NEAR(m.center.x, 0.3, 1e-6);
  EXPECT_NEAR(m.center.y, 0.4, 1e-6);
  EXPECT_NEAR(m.center.z + m.radius, 0.0, 1e-5);
}

TEST(Sqem, MinimumIsNoWorseThanRandomFeasibleSpheres) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Sqem q;
    for (int i = 0; i < 5; ++i) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      q += Sqem::fromPlane({g(rng), g(rng), g(rng)}, n, u(rng) + 0.1);
    }
    SqemMinimizeOptions o;
    o.regularization = 0.0;
    o.maxRadius = 0.3 + u(rng);
    const SqemMinimum m = sqemMinimize(q, o);
    ASSERT_GE(m.radius, 0.0);
    ASSERT_LE(m.radius, o.maxRadius);
    for (int k = 0; k < 200; ++k) {
      const glm::dvec3 c = m.center + 0.2 * glm::dvec3(g(rng), g(rng), g(rng));
      const double r = o.maxRadius * u(rng);
      ASSERT_LE(m.error, q.evaluate(c, r) + 1e-9) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace spheremesh
