// Degenerate-geometry and scale stress (issue: reliability): the same sphere-meshes scaled from
// 1e-6 to 1e6 and placed far from the origin, and the degenerate shapes (coincident spheres,
// zero radii, nearly collinear triangles), through every query: signed distance, closest point,
// ray casts, shape-pair distance, boundary sampling, mass properties and the assessment. Every
// answer must be finite (the whole test runs with FP exceptions trapped, gtest_fp_main.cpp) and
// agree with an independent oracle within a stated relative tolerance.
//
// The oracle works in double at unit scale, from the definition of the solid only: the distance
// to a segment's or triangle's swept spheres is min over the interpolation weights of
// |q - c(w)| - r(w), a convex function of w (a norm of an affine map minus an affine map), so a
// golden-section search (nested for triangles) finds its minimum exactly; ray hits are found
// by sphere tracing that distance. Scaled answers are compared after mapping back to unit scale.
//
// Tolerance, stated: |ours - oracle| <= 2e-5 * size + 32 * eps_float * (|offset| + size), where
// size is the model's extent (all answers are float; 32 ulps of the largest coordinate covers
// the few roundings of a query far from the origin, which no float code can do better than).
//
// Degenerate cases named: coincident spheres joined by a segment; a segment and a triangle of
// zero radii (a line, a flat triangle); a nearly collinear triangle (1e-6 out of line); a sphere
// swallowed by a segment; a triangle with two coincident corners; tiny (1e-6) and huge (1e6)
// scales; offsets of 100x and 10^4x the size from the origin.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "procedural_meshes.h"
#include "random_sphere_meshes.h"
#include "spheremesh/assessment.h"
#include "spheremesh/mass_properties.h"
#include "spheremesh/pair_query.h"
#include "spheremesh/raycast.h"
#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"
#include "spheremesh/shape_instance.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh {
namespace {

using glm::dvec3;

// ---- The oracle: double precision, unit scale, from the definition of the swept solid. ----

// Minimum of a convex function on [lo, hi] by golden-section search (to double rounding).
double convexMin(double lo, double hi, const std::function<double(double)>& f) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi, x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 80 && b - a > 1e-15; ++i) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
    }
  }
  return std::min({f(lo), f(hi), f1, f2});
}

struct OracleSphere {
  dvec3 c;
  double r;
};

OracleSphere oracleSphere(const Sphere& s) {
  return {dvec3(s.center), double(s.radius)};
}

// Signed-distance bound of the union from the definition: exact outside the solid (and its sign
// is right everywhere).
double oracleDistance(const SphereMesh& m, dvec3 q) {
  double best = std::numeric_limits<double>::infinity();
  auto at = [&](const OracleSphere& s) { return glm::length(q - s.c) - s.r; };
  for (const Sphere& s : m.spheres) best = std::min(best, at(oracleSphere(s)));
  for (const Segment& e : m.segments) {
    const OracleSphere a = oracleSphere(m.spheres[e.a]), b = oracleSphere(m.spheres[e.b]);
    best = std::min(best, convexMin(0.0, 1.0, [&](double t) {
                      return at({a.c + t * (b.c - a.c), a.r + t * (b.r - a.r)});
                    }));
  }
  for (const Triangle& tri : m.triangles) {
    const OracleSphere a = oracleSphere(m.spheres[tri.a]), b = oracleSphere(m.spheres[tri.b]),
                       c = oracleSphere(m.spheres[tri.c]);
    best = std::min(best, convexMin(0.0, 1.0, [&](double u) {
                      return convexMin(0.0, 1.0 - u, [&](double v) {
                        const double w = 1.0 - u - v;
                        return at({w * a.c + u * b.c + v * c.c, w * a.r + u * b.r + v * c.r});
                      });
                    }));
  }
  return best;
}

// First hit of a ray from outside by sphere tracing the oracle distance; infinity for a miss.
// Also returns the smallest distance met on the way (a ray that passes closer than the
// tolerance is grazing: hit or miss are both right).
double oracleRay(const SphereMesh& m, dvec3 o, dvec3 d, double maxT, double eps,
                 double* closestPass) {
  double t = 0.0;
  *closestPass = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100000 && t <= maxT; ++i) {
    const double dist = oracleDistance(m, o + t * d);
    if (dist < eps) return t;
    *closestPass = std::min(*closestPass, dist);
    t += dist;
  }
  return std::numeric_limits<double>::infinity();
}

// ---- The models and placements under test. ----

SphereMesh scaled(const SphereMesh& m, double scale, dvec3 offset) {
  SphereMesh out = m;
  for (Sphere& s : out.spheres) {
    s.center = glm::vec3(dvec3(s.center) * scale + offset);
    s.radius = float(double(s.radius) * scale);
  }
  return out;
}

double extent(const SphereMesh& m) {
  dvec3 lo(INFINITY), hi(-INFINITY);
  for (const Sphere& s : m.spheres) {
    lo = glm::min(lo, dvec3(s.center) - double(s.radius));
    hi = glm::max(hi, dvec3(s.center) + double(s.radius));
  }
  return glm::length(hi - lo);
}

// The stated tolerance, in units of the unit-scale model (see the file comment).
double tolerance(double size, double offsetOverScale) {
  const double eps = std::numeric_limits<float>::epsilon();
  return 2e-5 * size + 32.0 * eps * (offsetOverScale + size);
}

struct Placement {
  double scale;
  double offsetFactor;  // offset = offsetFactor * size * scale along (1, -0.7, 0.4)
};

std::vector<Placement> placements() {
  std::vector<Placement> out;
  for (double s : {1e-6, 1e-3, 1.0, 1e3, 1e6})
    for (double f : {0.0, 100.0, 1e4}) out.push_back({s, f});
  return out;
}

dvec3 offsetOf(const Placement& p, double size) {
  return p.offsetFactor * size * p.scale * glm::normalize(dvec3(1.0, -0.7, 0.4));
}

// The degenerate models, each named.
struct Named {
  const char* name;
  SphereMesh mesh;
};

std::vector<Named> models() {
  std::vector<Named> out;
  out.push_back({"random 16 spheres", test_support::randomMesh(7, 16)});
  out.push_back({"random 24 spheres", test_support::randomMesh(11, 24)});
  SphereMesh coincident;  // two equal spheres at one place, joined
  coincident.spheres = {{{0.1f, 0.2f, 0.3f}, 0.4f}, {{0.1f, 0.2f, 0.3f}, 0.4f}, {{1, 0, 0}, 0.2f}};
  coincident.segments = {{0, 1}, {1, 2}};
  out.push_back({"coincident spheres", coincident});
  SphereMesh zero;  // a line and a flat triangle
  zero.spheres = {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.0f}, {{0, 1, 0}, 0.0f}, {{2, 0, 0}, 0.0f}};
  zero.segments = {{1, 3}};
  zero.triangles = {{0, 1, 2}};
  out.push_back({"zero radii", zero});
  SphereMesh collinear;  // a triangle 1e-6 out of line
  collinear.spheres = {{{0, 0, 0}, 0.2f}, {{1, 0, 0}, 0.3f}, {{2, 1e-6f, 0}, 0.25f}};
  collinear.triangles = {{0, 1, 2}};
  out.push_back({"nearly collinear triangle", collinear});
  SphereMesh swallowed;  // a sphere inside a segment, and a triangle with two equal corners
  swallowed.spheres = {{{0, 0, 0}, 0.5f}, {{1, 0, 0}, 0.5f}, {{0.5f, 0, 0}, 0.1f},
                       {{0, 1, 0}, 0.3f}, {{0, 1, 0}, 0.3f}, {{0.5f, 1.5f, 0}, 0.2f}};
  swallowed.segments = {{0, 1}};
  swallowed.triangles = {{3, 4, 5}};
  out.push_back({"swallowed sphere, repeated corner", swallowed});
  return out;
}

// Query points around a unit-scale model: near the surface and farther out.
std::vector<dvec3> probes(const SphereMesh& m, std::mt19937& rng, int count) {
  dvec3 lo(INFINITY), hi(-INFINITY);
  for (const Sphere& s : m.spheres) {
    lo = glm::min(lo, dvec3(s.center) - double(s.radius));
    hi = glm::max(hi, dvec3(s.center) + double(s.radius));
  }
  const dvec3 pad = 0.3 * (hi - lo) + 0.05;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<dvec3> out;
  for (int i = 0; i < count; ++i) {
    const dvec3 t(u(rng), u(rng), u(rng));
    out.push_back(lo - pad + t * (hi - lo + 2.0 * pad));
  }
  return out;
}

// ---- The tests. ----

TEST(ScaleStress, SignedDistanceAndClosestPointAgreeWithOracleAtEveryScale) {
  std::mt19937 rng(101);
  for (const Named& model : models()) {
    const SphereMesh unit = canonicalize(model.mesh);
    const double size = extent(unit);
    const std::vector<dvec3> qs = probes(unit, rng, 24);
    for (const Placement& pl : placements()) {
      const dvec3 off = offsetOf(pl, size);
      const double tol = tolerance(size, pl.offsetFactor * size);
      for (bool grid : {false, true}) {
        const Shape shape(scaled(unit, pl.scale, off), {.candidateGrid = grid});
        for (size_t i = 0; i < qs.size(); ++i) {
          const glm::vec3 p(qs[i] * pl.scale + off);
          const dvec3 back = (dvec3(p) - off) / pl.scale;  // the query as float actually asked
          const double exact = oracleDistance(unit, back);
          const float d = shape.signedDistance(p);
          const ShapeClosest c = shape.closest(p);
          SCOPED_TRACE(testing::Message()
                       << model.name << ", scale " << pl.scale << ", offset " << pl.offsetFactor
                       << "x, grid " << grid << ", point " << i);
          ASSERT_TRUE(std::isfinite(d) && std::isfinite(c.distance));
          ASSERT_TRUE(std::isfinite(c.point.x + c.point.y + c.point.z));
          EXPECT_NEAR(glm::length(c.normal), 1.0f, 1e-4f);
          EXPECT_EQ(d, c.distance);
          if (exact > tol) {
            EXPECT_NEAR(d / pl.scale, exact, tol);
            // The closest point is on the boundary and at the reported distance.
            const dvec3 cp = (dvec3(c.point) - off) / pl.scale;
            EXPECT_NEAR(oracleDistance(unit, cp), 0.0, tol);
            EXPECT_NEAR(glm::length(cp - back), exact, tol);
          } else if (exact < -tol) {
            EXPECT_LT(d, 0.0f);
            EXPECT_TRUE(shape.contains(p));
          }
        }
      }
    }
  }
}

TEST(ScaleStress, RayHitsAgreeWithSphereTracingAtEveryScale) {
  std::mt19937 rng(202);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Named& model : models()) {
    const SphereMesh unit = canonicalize(model.mesh);
    const double size = extent(unit);
    // Rays from outside, aimed at random points of the model's box.
    std::vector<std::pair<dvec3, dvec3>> rays;
    for (dvec3 target : probes(unit, rng, 16)) {
      dvec3 from = target + 2.0 * size * glm::normalize(dvec3(u(rng), u(rng), u(rng)));
      if (oracleDistance(unit, from) <= 0.0) continue;
      rays.push_back({from, glm::normalize(target - from)});
    }
    for (const Placement& pl : placements()) {
      const dvec3 off = offsetOf(pl, size);
      const double tol = tolerance(size, pl.offsetFactor * size);
      const Shape shape(scaled(unit, pl.scale, off));
      for (size_t i = 0; i < rays.size(); ++i) {
        const glm::vec3 o(rays[i].first * pl.scale + off);
        const glm::vec3 d(rays[i].second);
        const dvec3 ob = (dvec3(o) - off) / pl.scale;
        double pass = 0.0;
        const double want = oracleRay(unit, ob, glm::normalize(dvec3(d)), 4.0 * size, 1e-9, &pass);
        const auto hit = raycast(shape, Ray{o, d});
        SCOPED_TRACE(testing::Message() << model.name << ", scale " << pl.scale << ", offset "
                                        << pl.offsetFactor << "x, ray " << i);
        if (pass < 4.0 * tol) continue;  // grazing: either answer is right
        ASSERT_EQ(bool(hit), std::isfinite(want));
        if (!hit) continue;
        ASSERT_TRUE(std::isfinite(hit->distance));
        EXPECT_NEAR(hit->distance / pl.scale, want, 4.0 * tol);
        EXPECT_NEAR(glm::length(hit->normal), 1.0f, 1e-4f);
        EXPECT_NEAR(oracleDistance(unit, (dvec3(hit->point) - off) / pl.scale), 0.0, 4.0 * tol);
      }
    }
  }
}

TEST(ScaleStress, ShapePairDistanceScalesAndItsPointsLieOnBothBoundaries) {
  const SphereMesh unit = canonicalize(test_support::randomMesh(5, 16));
  const double size = extent(unit);
  for (const Placement& pl : placements()) {
    const dvec3 off = offsetOf(pl, size);
    const double tol = tolerance(size, pl.offsetFactor * size + 2.0 * size);
    const Shape shape(scaled(unit, pl.scale, off));
    // Two instances of the same scaled shape, the second moved and turned.
    ShapeInstance a{&shape, {}};
    ShapeInstance b{&shape, {}};
    b.transform.rotation = glm::normalize(glm::quat(0.9f, 0.1f, 0.3f, -0.2f));
    const glm::vec3 pivot(off);
    b.transform.translation = pivot - b.transform.rotation * pivot +
                              glm::vec3(1.3 * size * pl.scale * glm::normalize(dvec3(1, 1, 0)));
    const auto dist = distance(a, b);
    SCOPED_TRACE(testing::Message() << "scale " << pl.scale << ", offset " << pl.offsetFactor);
    ASSERT_TRUE(dist);
    const PairDistance& pd = dist->pair;
    ASSERT_TRUE(std::isfinite(pd.distance));
    // Each closest point lies on its own shape's boundary (the oracle, in local unit scale), and
    // their gap is the reported distance.
    const dvec3 pa = (dvec3(pd.pointA) - off) / pl.scale;
    const dvec3 pbLocal = (dvec3(toLocal(b.transform, pd.pointB)) - off) / pl.scale;
    EXPECT_NEAR(oracleDistance(unit, pa), 0.0, tol);
    EXPECT_NEAR(oracleDistance(unit, pbLocal), 0.0, tol);
    if (pd.distance > 0.0f) {
      EXPECT_NEAR(glm::length(dvec3(pd.pointB) - dvec3(pd.pointA)) / pl.scale,
                  double(pd.distance) / pl.scale, tol);
    }
    // No point of A is nearer to B's solid than the reported distance (spot check on A's
    // boundary samples against the oracle of B).
    for (const SurfacePoint& sp : sampleBoundary(shape, 200, 3)) {
      const dvec3 inB = (dvec3(toLocal(b.transform, sp.position)) - off) / pl.scale;
      EXPECT_GE(oracleDistance(unit, inB), double(pd.distance) / pl.scale - tol);
    }
  }
}

TEST(ScaleStress, BoundarySamplesLieOnTheBoundaryAtEveryScale) {
  for (const Named& model : models()) {
    const SphereMesh unit = canonicalize(model.mesh);
    const double size = extent(unit);
    for (const Placement& pl : placements()) {
      const dvec3 off = offsetOf(pl, size);
      const double tol = tolerance(size, pl.offsetFactor * size);
      const Shape shape(scaled(unit, pl.scale, off));
      const BoundarySamples samples = sampleBoundary(shape, {.count = 300, .seed = 9});
      SCOPED_TRACE(testing::Message() << model.name << ", scale " << pl.scale << ", offset "
                                      << pl.offsetFactor << "x");
      EXPECT_FALSE(samples.points.empty());
      for (const SurfacePoint& sp : samples.points) {
        ASSERT_TRUE(std::isfinite(sp.position.x + sp.position.y + sp.position.z));
        EXPECT_NEAR(glm::length(sp.normal), 1.0f, 1e-3f);
        EXPECT_NEAR(oracleDistance(unit, (dvec3(sp.position) - off) / pl.scale), 0.0, 2.0 * tol);
      }
    }
  }
}

TEST(ScaleStress, MassPropertiesScaleAsVolumeAndInertiaShould) {
  const SphereMesh unit = canonicalize(test_support::randomMesh(3, 16));
  const double size = extent(unit);
  const MassProperties ref = computeMassProperties(Shape(unit), 1.0f);
  ASSERT_GT(ref.volume, 0.0f);
  for (double s : {1e-6, 1e-3, 1.0, 1e3, 1e6}) {
    const dvec3 off = 100.0 * size * s * dvec3(0.6, 0.0, -0.8);
    const MassProperties mp = computeMassProperties(Shape(scaled(unit, s, off)), 1.0f);
    SCOPED_TRACE(testing::Message() << "scale " << s);
    ASSERT_TRUE(std::isfinite(mp.volume) && std::isfinite(mp.mass));
    // The grid follows the bounds, so the answers are the reference's scaled, up to float
    // rounding of the sample positions.
    EXPECT_NEAR(double(mp.volume) / (s * s * s), double(ref.volume), 1e-3 * ref.volume);
    const dvec3 com = (dvec3(mp.centerOfMass) - off) / s;
    EXPECT_NEAR(glm::length(com - dvec3(ref.centerOfMass)), 0.0, 1e-3 * size + 1e-4 * 100 * size);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(mp.inertia[c][r]));
        const double want = ref.inertia[c][r], got = mp.inertia[c][r] / std::pow(s, 5.0);
        EXPECT_NEAR(got, want, 1e-2 * std::abs(double(ref.inertia[0][0])));
      }
  }
}

TEST(ScaleStress, AssessmentPercentagesDoNotDependOnScale) {
  const TriangleMesh sphere = procedural::makeUvSphere(1.0f, 24, 12);
  SphereMesh model;
  model.spheres = {{{-0.4f, 0, 0}, 0.7f}, {{0.4f, 0, 0}, 0.7f}};
  model.segments = {{0, 1}};
  const AssessmentSettings settings{.meshSamples = 4000, .boundarySamples = 4000, .seed = 5};
  const AssessmentResult ref = assess(sphere, model, settings);
  for (double s : {1e-6, 1e-3, 1e3, 1e6}) {
    for (double f : {0.0, 100.0}) {
      const dvec3 off = f * 2.0 * s * dvec3(0.0, 1.0, 0.0);
      TriangleMesh mesh = sphere;
      for (glm::vec3& p : mesh.positions) p = glm::vec3(dvec3(p) * s + off);
      const AssessmentResult r = assess(mesh, scaled(model, s, off), settings);
      SCOPED_TRACE(testing::Message() << "scale " << s << ", offset " << f << "x");
      ASSERT_TRUE(std::isfinite(r.meshToSphereMesh.maxPercent) &&
                  std::isfinite(r.sphereMeshToMesh.maxPercent));
      // Percent of the diagonal is scale-free; the allowance is float rounding at the offset.
      const float allow = 0.01f + float(f) * 2e-4f;
      EXPECT_NEAR(r.meshToSphereMesh.maxPercent, ref.meshToSphereMesh.maxPercent, allow);
      EXPECT_NEAR(r.sphereMeshToMesh.maxPercent, ref.sphereMeshToMesh.maxPercent, allow);
    }
  }
}

}  // namespace
}  // namespace spheremesh
