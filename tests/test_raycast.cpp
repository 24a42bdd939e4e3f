// Ray casts against oracles: for single primitives, dense sampling of the exact signed distance
// along the line with bisection at the sign changes; for shapes, sphere tracing on the exact
// signed distance (it never overshoots, since |sd| is a lower bound on the distance to the
// boundary). Named cases: starting inside, grazing a cap, parallel to a cone, zero length,
// reversed, through the seam between two primitives, tiny radii, reduced primitives.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fp_traps.h"
#include "random_sphere_meshes.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape.h"

namespace spheremesh {
namespace {

using test_support::randomMesh;

Primitive randomPrimitive(std::mt19937& rng, int corners) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.0f, 0.6f);
  Sphere s[3];
  for (Sphere& x : s) x = {{u(rng), u(rng), u(rng)}, r(rng)};
  if (corners == 1) return makeSphere(s[0]);
  if (corners == 2) return makeRoundCone(s[0], s[1]);
  return makeWedge(s[0], s[1], s[2]);
}

// Oracle for one primitive: the interval where the exact signed distance is negative, by dense
// sampling over [-T, T] and bisection at the first and last sign change. Returns false when
// no sample is inside; @p minDistance gets the smallest sampled distance.
bool oracleInterval(const Primitive& prim, glm::vec3 o, glm::vec3 d, float T, float& enter,
                    float& exit, float& minDistance) {
  const int n = 20000;
  auto f = [&](float t) { return signedDistance(prim, o + t * d); };
  auto bisect = [&](float a, float b) {  // f(a) >= 0 > f(b) or the reverse
    bool aOut = f(a) >= 0.0f;
    for (int k = 0; k < 60; ++k) {
      float m = 0.5f * (a + b);
      if ((f(m) >= 0.0f) == aOut)
        a = m;
      else
        b = m;
    }
    return 0.5f * (a + b);
  };
  minDistance = INFINITY;
  int first = -1, last = -1;
  for (int i = 0; i <= n; ++i) {
    float t = -T + 2.0f * T * float(i) / float(n);
    float v = f(t);
    minDistance = std::min(minDistance, v);
    if (v < 0.0f) {
      if (first < 0) first = i;
      last = i;
    }
  }
  if (first < 0) return false;
  auto at = [&](int i) { return -T + 2.0f * T * float(i) / float(n); };
  enter = first == 0 ? -T : bisect(at(first - 1), at(first));
  exit = last == n ? T : bisect(at(last), at(last + 1));
  return true;
}

TEST(RaycastPrimitive, LineIntervalMatchesDenseSamplingOracle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0, checked = 0;
  for (int corners = 1; corners <= 3; ++corners) {
    for (int k = 0; k < 300; ++k) {
      Primitive prim = randomPrimitive(rng, corners);
      glm::vec3 o(2.0f * u(rng), 2.0f * u(rng), 2.0f * u(rng));
      glm::vec3 d = glm::normalize(0.7f * glm::vec3(u(rng), u(rng), u(rng)) - o);
      float e0, e1, minD;
      bool want = oracleInterval(prim, o, d, 6.0f, e0, e1, minD);
      std::optional<RayInterval> got = intersectLine(prim, o, d);
      if (want) {
        ++hits;
        ASSERT_TRUE(got) << "corners " << corners << " case " << k;
        // The oracle's resolution is 6e-4 before bisection; bisection makes it exact, so the
        // tolerance is float rounding at unit scale.
        EXPECT_NEAR(got->enter, e0, 2e-4f) << "corners " << corners << " case " << k;
        EXPECT_NEAR(got->exit, e1, 2e-4f) << "corners " << corners << " case " << k;
      } else if (minD > 1e-3f) {
        EXPECT_FALSE(got) << "corners " << corners << " case " << k;
      }
      ++checked;
    }
  }
  EXPECT_GT(hits, 200);
  EXPECT_EQ(checked, 900);
}

TEST(RaycastPrimitive, RaysAimedAtPrimitivesMatchOracle) {
  // Rays aimed at a point of the primitive, so nearly all hit (the random test above misses
  // often); every reduction of wedges and cones shows up among these.
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int reducedWedges = 0, planeless = 0;
  for (int corners = 2; corners <= 3; ++corners) {
    for (int k = 0; k < 400; ++k) {
      Primitive prim = randomPrimitive(rng, corners);
      if (corners == 3 && prim.kind != PrimitiveKind::Wedge) ++reducedWedges;
      if (prim.kind == PrimitiveKind::Wedge && !prim.hasTangentPlanes) ++planeless;
      glm::vec3 target = prim.corners[0].center + 0.3f * glm::vec3(u(rng), u(rng), u(rng));
      glm::vec3 o = target + 3.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
      glm::vec3 d = glm::normalize(target - o);
      float e0, e1, minD;
      bool want = oracleInterval(prim, o, d, 6.0f, e0, e1, minD);
      std::optional<RayInterval> got = intersectLine(prim, o, d);
      ASSERT_EQ(bool(got), want || minD < -1e-4f) << corners << " " << k << " minD " << minD;
      if (!want) continue;
      EXPECT_NEAR(got->enter, e0, 2e-4f) << corners << " " << k;
      EXPECT_NEAR(got->exit, e1, 2e-4f) << corners << " " << k;
    }
  }
  EXPECT_GT(reducedWedges, 0);
}

TEST(RaycastPrimitive, StartsInsideReportsExit) {
  Primitive s = makeSphere({{0, 0, 0}, 1.0f});
  auto h = raycast(s, {{0.2f, 0, 0}, {1, 0, 0}});
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->exit);
  EXPECT_NEAR(h->distance, 0.8f, 1e-6f);
  EXPECT_NEAR(h->normal.x, 1.0f, 1e-6f);
}

TEST(RaycastPrimitive, GrazingCapHitsJustInsideAndMissesJustOutside) {
  // The cap of sphere 0 (radius 1 at the origin) of a cone toward +x: rays along +y at x = -0.5
  // graze the cap at height sqrt(1 - 0.25) from the axis (in z).
  Primitive cone = makeRoundCone({{0, 0, 0}, 1.0f}, {{4, 0, 0}, 0.5f});
  const float zc = std::sqrt(1.0f - 0.25f);
  auto in = raycast(cone, {{-0.5f, -5, zc * (1 - 1e-4f)}, {0, 1, 0}});
  auto out = raycast(cone, {{-0.5f, -5, zc * (1 + 1e-4f)}, {0, 1, 0}});
  ASSERT_TRUE(in);
  EXPECT_NEAR(in->distance, 5.0f, 0.02f);
  EXPECT_FALSE(out);
}

TEST(RaycastPrimitive, ParallelToConeSideMatchesOracle) {
  // Rays parallel to a generator of the lateral cone (the quadratic's leading term vanishes),
  // at offsets either side of the surface.
  const float r0 = 1.0f, r1 = 0.5f, L = 4.0f;
  Primitive cone = makeRoundCone({{0, 0, 0}, r0}, {{L, 0, 0}, r1});
  const float s = (r1 - r0) / L, c = std::sqrt(1 - s * s);
  glm::vec3 n(-s, c, 0.0f);     // lateral normal in the xy plane
  glm::vec3 along(c, s, 0.0f);  // generator direction (perpendicular to n)
  for (float off : {-0.3f, -0.01f, 0.01f, 0.3f}) {
    glm::vec3 base = r0 * n + off * n;  // on (or off) the tangent point of sphere 0
    glm::vec3 o = base - 3.0f * along;
    float e0, e1, minD;
    bool want = oracleInterval(cone, o, along, 8.0f, e0, e1, minD);
    auto got = intersectLine(cone, o, along);
    ASSERT_EQ(bool(got), want) << off;
    if (want) {
      EXPECT_NEAR(got->enter, e0, 2e-4f) << off;
      EXPECT_NEAR(got->exit, e1, 2e-4f) << off;
    }
  }
}

TEST(RaycastPrimitive, AlongTheAxisHitsTheCap) {
  Primitive cone = makeRoundCone({{0, 0, 0}, 1.0f}, {{4, 0, 0}, 0.5f});
  auto h = raycast(cone, {{-10, 0, 0}, {1, 0, 0}});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 9.0f, 1e-5f);
  EXPECT_NEAR(h->normal.x, -1.0f, 1e-5f);
  auto back = raycast(cone, {{10, 0, 0}, {-1, 0, 0}});
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->distance, 5.5f, 1e-5f);
}

TEST(RaycastPrimitive, WedgeFaceHitAndNormal) {
  Primitive w = makeWedge({{0, 0, 0}, 0.5f}, {{2, 0, 0}, 0.5f}, {{0, 2, 0}, 0.5f});
  ASSERT_EQ(w.kind, PrimitiveKind::Wedge);
  auto h = raycast(w, {{0.5f, 0.5f, 5}, {0, 0, -2}});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 4.5f, 1e-5f);
  EXPECT_NEAR(h->normal.z, 1.0f, 1e-5f);
  auto below = raycast(w, {{0.5f, 0.5f, -5}, {0, 0, 1}});
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->distance, 4.5f, 1e-5f);
  EXPECT_NEAR(below->normal.z, -1.0f, 1e-5f);
}

TEST(RaycastPrimitive, TinyRadiusCone) {
  Primitive cone = makeRoundCone({{0, 0, 0}, 1e-4f}, {{1, 0, 0}, 2e-4f});
  auto h = raycast(cone, {{0.5f, 0, 1}, {0, 0, -1}});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 1.0f - 1.5e-4f, 2e-6f);
  EXPECT_FALSE(raycast(cone, {{0.5f, 1e-3f, 1}, {0, 0, -1}}));
}

TEST(RaycastPrimitive, ZeroRadiusSphereIsAPoint) {
  Primitive p = makeSphere({{0, 0, 0}, 0.0f});
  auto h = raycast(p, {{0, 0, 3}, {0, 0, -1}});
  ASSERT_TRUE(h);  // exactly through the point: a touch
  EXPECT_NEAR(h->distance, 3.0f, 1e-6f);
  EXPECT_FALSE(raycast(p, {{1e-3f, 0, 3}, {0, 0, -1}}));
}

// ---- shapes ------------------------------------------------------------------------------------

// Sphere tracing oracle on the exact signed distance: from outside, steps of sd never cross the
// boundary; from inside, steps of -sd never cross it either. Returns the crossing parameter or
// infinity; @p minDistance is the smallest distance seen (outside rays).
float sphereTrace(const Shape& shape, glm::vec3 o, glm::vec3 d, float maxT, bool& inside,
                  float& minDistance) {
  float t = 0.0f;
  float sd = shape.signedDistance(o);
  inside = sd < 0.0f;
  minDistance = sd;
  for (int k = 0; k < 200000 && t <= maxT; ++k) {
    float v = shape.signedDistance(o + t * d);
    minDistance = std::min(minDistance, v);
    if (!inside && v < 1e-6f) return t;
    if (inside && v > -1e-6f) return t;
    t += std::max(std::abs(v), 1e-6f);
  }
  return INFINITY;
}

TEST(RaycastShape, FirstHitMatchesSphereTracingOracle) {
  int hits = 0, insides = 0, misses = 0;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    Shape shape(randomMesh(seed));
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int k = 0; k < 300; ++k) {
      glm::vec3 o = k % 4 == 0 ? shape.mesh().spheres[k % shape.mesh().spheres.size()].center
                               : 2.5f * glm::vec3(u(rng), u(rng), u(rng));
      glm::vec3 target = 0.8f * glm::vec3(u(rng), u(rng), u(rng));
      glm::vec3 d = target - o;
      if (glm::length(d) < 1e-3f) d = {0, 0, 1};
      d = glm::normalize(d);
      // Origins on the boundary (zero-radius corners) may go either way: not this test's subject.
      if (std::abs(shape.signedDistance(o)) < 1e-3f) continue;
      bool inside;
      float minD;
      float want = sphereTrace(shape, o, d, 10.0f, inside, minD);
      auto got = raycast(shape, {o, d, 10.0f});
      if (std::isfinite(want)) {
        ASSERT_TRUE(got) << seed << " " << k;
        EXPECT_NEAR(got->distance, want, 2e-4f) << seed << " " << k;
        EXPECT_EQ(got->exit, inside) << seed << " " << k;
        EXPECT_NEAR(shape.signedDistance(got->point), 0.0f, 1e-4f);
        // The normal is the solid's: it points out of the primitive hit, against the ray on
        // entry and along it on exit.
        EXPECT_NEAR(glm::length(got->normal), 1.0f, 1e-5f);
        EXPECT_TRUE(inside ? glm::dot(got->normal, d) >= -1e-3f
                           : glm::dot(got->normal, d) <= 1e-3f);
        ++hits;
        insides += inside;
      } else if (minD > 1e-3f) {
        EXPECT_FALSE(got) << seed << " " << k;
        ++misses;
      }
      // Occlusion agrees with the first hit (inside counts as occluded).
      if (std::isfinite(want) || minD > 1e-3f) {
        EXPECT_EQ(raycastAny(shape, {o, d, 10.0f}), std::isfinite(want) || inside);
      }
    }
  }
  EXPECT_GT(hits, 800);
  EXPECT_GT(insides, 100);
  EXPECT_GT(misses, 50);
}

TEST(RaycastShape, AllHitsAlternateAndMatchMarching) {
  for (uint32_t seed = 11; seed <= 13; ++seed) {
    Shape shape(randomMesh(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int k = 0; k < 100; ++k) {
      glm::vec3 o = 3.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
      glm::vec3 d = glm::normalize(0.5f * glm::vec3(u(rng), u(rng), u(rng)) - o);
      std::vector<RayHit> all;
      raycastAll(shape, {o, d, 8.0f}, all);
      ASSERT_EQ(all.size() % 2, 0u);  // origin outside, end outside: pairs
      for (size_t i = 0; i < all.size(); ++i) {
        EXPECT_EQ(all[i].exit, i % 2 == 1);
        if (i) {
          EXPECT_LE(all[i - 1].distance, all[i].distance);
        }
        // Just past an entry the ray is inside; just past an exit it is outside (unless the
        // next stretch starts right there).
        float sd = shape.signedDistance(o + (all[i].distance + 1e-3f) * d);
        if (!all[i].exit) {
          EXPECT_LT(sd, 1e-3f);
        }
      }
      auto first = raycast(shape, {o, d, 8.0f});
      ASSERT_EQ(bool(first), !all.empty());
      if (first) {
        // From outside the bounds the first hit comes from the boundary pieces
        // (ShapeSettings::rayPieces), the all-hits list from the primitives: the same crossing,
        // up to the rounding of which piece gives it.
        EXPECT_NEAR(first->distance, all[0].distance, 1e-5f);
      }
      // Midpoints between consecutive crossings: inside between entry and exit, else outside.
      for (size_t i = 0; i + 1 < all.size(); ++i) {
        float mid = 0.5f * (all[i].distance + all[i + 1].distance);
        if (all[i + 1].distance - all[i].distance < 1e-3f) continue;
        float sd = shape.signedDistance(o + mid * d);
        if (all[i].exit) {
          EXPECT_GT(sd, 0.0f);
        } else {
          EXPECT_LT(sd, 0.0f);
        }
      }
    }
  }
}

SphereMesh twoConeChain() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.5f}, {{2, 0, 0}, 0.5f}, {{4, 0, 0}, 0.5f}};
  m.segments = {{0, 1}, {1, 2}};
  return m;
}

TEST(RaycastShape, ThroughTheSeamBetweenTwoPrimitives) {
  Shape shape(twoConeChain());
  // Straight down through the shared sphere's centre, the seam of the two cones.
  auto h = raycast(shape, {{2, 0, 3}, {0, 0, -1}});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 2.5f, 1e-5f);
  EXPECT_NEAR(h->normal.z, 1.0f, 1e-5f);
  // Along the axis: one stretch of solid, so two crossings, not four.
  std::vector<RayHit> all;
  raycastAll(shape, {{-2, 0, 0}, {1, 0, 0}}, all);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NEAR(all[0].distance, 1.5f, 1e-5f);
  EXPECT_NEAR(all[1].distance, 6.5f, 1e-5f);
}

TEST(RaycastShape, StartsInsideOverlappingPrimitivesReportsUnionExit) {
  Shape shape(twoConeChain());
  auto h = raycast(shape, {{0.1f, 0, 0}, {1, 0, 0}});
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->exit);
  EXPECT_NEAR(h->distance, 4.4f, 1e-5f);
  EXPECT_NEAR(h->normal.x, 1.0f, 1e-5f);
  // The exit beyond maxDistance: no hit, but occluded.
  EXPECT_FALSE(raycast(shape, {{0.1f, 0, 0}, {1, 0, 0}, 2.0f}));
  EXPECT_TRUE(raycastAny(shape, {{0.1f, 0, 0}, {1, 0, 0}, 2.0f}));
}

TEST(RaycastShape, ZeroLengthAndDegenerateRays) {
  Shape shape(twoConeChain());
  EXPECT_FALSE(raycast(shape, {{2, 0, 3}, {0, 0, 0}}));                // zero direction
  EXPECT_FALSE(raycastAny(shape, {{2, 0, 0}, {0, 0, 0}}));             // even from inside
  EXPECT_FALSE(raycast(shape, {{2, 0, 3}, {0, 0, -1}, 0.0f}));         // zero length, outside
  EXPECT_FALSE(raycast(shape, {{2, 0, 3}, {0, 0, -1}, 2.4f}));         // short of the surface
  EXPECT_TRUE(raycast(shape, {{2, 0, 3}, {0, 0, -1}, 2.5f + 1e-5f}));  // just reaching it
  EXPECT_FALSE(raycast(shape, {{2, 0, 3}, {0, 0, -1}, -1.0f}));        // negative length
  test_support::FpTrapsOff nanOnPurpose;  // a NaN direction raises FE_INVALID by definition
  EXPECT_FALSE(raycast(shape, {{2, 0, 3}, {0, 0, NAN}}));  // NaN direction
}

TEST(RaycastShape, ReversedRayMisses) {
  Shape shape(twoConeChain());
  EXPECT_TRUE(raycast(shape, {{2, 0, 3}, {0, 0, -1}}));
  EXPECT_FALSE(raycast(shape, {{2, 0, 3}, {0, 0, 1}}));
}

TEST(RaycastShape, FarOriginStaysAccurate) {
  Shape shape(twoConeChain());
  auto h = raycast(shape, {{2, 0, 1e4f}, {0, 0, -1}});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 1e4f - 0.5f, 2e-3f);
  EXPECT_NEAR(h->point.z, 0.5f, 2e-3f);
}

// Grazing cases: mesh @p e of 60, one element (a round cone every third, else a wedge) of three
// random spheres.
SphereMesh grazingMesh(std::mt19937& rng, int e) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.05f, 0.6f);
  SphereMesh m;
  for (int i = 0; i < 3; ++i) m.spheres.push_back({{u(rng), u(rng), u(rng)}, r(rng)});
  if (e % 3 == 0)
    m.segments = {{0, 1}};
  else
    m.triangles = {{0, 1, 2}};
  if (e % 3 == 0) m.spheres.pop_back();
  return m;
}

// Grazing ray @p k: tangent to @p prim's boundary at a random point, nudged in or out by
// (k % 5 - 2) * 1e-6 along the normal. False when the random tangent came out too short.
bool grazingRay(std::mt19937& rng, const Primitive& prim, int k, Ray& out) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const ClosestPoint c = closest(prim, 2.0f * glm::vec3(u(rng), u(rng), u(rng)));
  glm::vec3 t = glm::cross(c.normal, glm::vec3(u(rng), u(rng), u(rng)));
  if (glm::length(t) < 1e-3f) return false;
  t = glm::normalize(t);
  const glm::vec3 p = c.point + (float(k % 5) - 2.0f) * 1e-6f * c.normal;
  out = {p - 3.0f * t, t, 6.0f};
  return true;
}

// A shape of one element casts through its BVH and the supporting half-spaces in front of the
// exact test; those must never cut off a hit, grazing ones included: the shape's answer is the
// primitive's, bit for bit. Rays tangent to the boundary, many lying in a wedge's face plane.
TEST(RaycastShape, OneElementShapeMatchesItsPrimitiveOnGrazingRays) {
  std::mt19937 rng(31);
  int grazes = 0;
  for (int e = 0; e < 60; ++e) {
    const SphereMesh m = grazingMesh(rng, e);
    // Both traversals (RayTraversal): each has its own cull in front of the exact test.
    const Shape shape(
        m, {.rayTraversal = e % 2 ? RayTraversal::Binary : RayTraversal::Wide, .rayPieces = false});
    ASSERT_EQ(shape.primitives().size(), 1u);
    ASSERT_EQ(shape.wideNodes().empty(), e % 2 == 1);
    const Primitive& prim = shape.primitives()[0];
    for (int k = 0; k < 200; ++k) {
      Ray ray;
      if (!grazingRay(rng, prim, k, ray)) continue;
      auto want = raycast(prim, ray);
      auto got = raycast(shape, ray);
      ASSERT_EQ(bool(got), bool(want)) << e << " " << k;
      if (want) {
        EXPECT_EQ(got->distance, want->distance) << e << " " << k;
        // The oracle: the point reported lies on the boundary. A ray in a tangent triangle's
        // plane once got a Moeller-Trumbore crossing over a unit away from the wedge.
        EXPECT_LT(std::abs(signedDistance(prim, want->point)), 1e-4f) << e << " " << k;
        ++grazes;
      }
      EXPECT_EQ(raycastAny(shape, ray), bool(want)) << e << " " << k;
    }
  }
  EXPECT_GT(grazes, 2000);
}

// First hits from outside the bounds walk the boundary pieces (ShapeSettings::rayPieces); the
// oracle is the per-primitive walk of the same shape, itself checked against sphere tracing
// above. Random overlapping meshes of 3 to 400 spheres (engulfed pieces, shared edges and corners),
// rays from all around aimed into the box and, half of them, just past a primitive's boundary
// (grazing it). Same hit or miss except where the ray grazes (|n . d| < 1e-3 at the hit, counted
// and bounded), the same distance to rounding, hit points on the boundary, normals alike off the
// creases; any hit agrees.
TEST(RaycastShape, PieceWalkMatchesThePrimitiveWalk) {
  int hits = 0, grazingDisagreements = 0, rays = 0, normalsApart = 0;
  for (uint32_t seed = 61; seed <= 70; ++seed) {
    const int spheres[] = {3, 8, 40, 120, 400};
    const SphereMesh mesh = randomMesh(seed, spheres[seed % 5]);
    const Shape pieces(mesh), walk(mesh, {.rayPieces = false});
    ASSERT_FALSE(pieces.rayPieces().empty());
    const Aabb box = pieces.bounds();
    const float size = glm::length(box.extent());
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.0f, 1.0f);
    for (int k = 0; k < 1000; ++k) {
      glm::vec3 dir(u(rng), u(rng), u(rng));
      if (glm::length(dir) < 1e-2f) continue;
      const glm::vec3 o = box.center() + size * glm::normalize(dir);
      glm::vec3 target = box.min + box.extent() * glm::vec3(w(rng), w(rng), w(rng));
      if (k % 2) {  // just outside a primitive, next to its boundary
        const Primitive& prim = pieces.primitives()[k % pieces.primitives().size()];
        const ClosestPoint c = closest(prim, target);
        target = c.point + 1e-4f * size * c.normal;
      }
      const Ray ray{o, glm::normalize(target - o), 3.0f * size};
      ++rays;
      const auto got = raycast(pieces, ray), want = raycast(walk, ray);
      EXPECT_EQ(raycastAny(pieces, ray), bool(got));
      // Unbounded (maxDistance infinite, the default): the same answer; a piece the ray's box
      // test lets through but the ray misses must not count as a hit at infinity.
      const auto unbounded = raycast(pieces, Ray{ray.origin, ray.direction});
      ASSERT_EQ(bool(unbounded), bool(got)) << seed << " " << k;
      if (got) {
        EXPECT_EQ(unbounded->distance, got->distance);
      }
      if (bool(got) != bool(want)) {
        const RayHit& h = got ? *got : *want;
        EXPECT_LT(std::abs(glm::dot(h.normal, ray.direction)), 1e-3f) << seed << " " << k;
        ++grazingDisagreements;
        continue;
      }
      if (!got) continue;
      ++hits;
      EXPECT_FALSE(got->exit);
      EXPECT_NEAR(got->distance, want->distance, 1e-5f * size) << seed << " " << k;
      // On the boundary as closely as the walk's own hit (near a zero-radius corner neither is
      // within 1e-5 of the size, nor its lateral normal within 1e-5 of unit length).
      EXPECT_LT(std::abs(pieces.signedDistance(got->point)),
                std::abs(walk.signedDistance(want->point)) + 1e-5f * size)
          << seed << " " << k;
      EXPECT_NEAR(glm::length(got->normal), 1.0f, 1e-3f);
      normalsApart += glm::dot(got->normal, want->normal) < 0.999f;
    }
  }
  EXPECT_GT(hits, 4000);
  EXPECT_LE(grazingDisagreements, rays / 1000);
  EXPECT_LE(normalsApart, hits / 200);  // a hit on a crease between two primitives: either normal
}

// The grazing rays of OneElementShapeMatchesItsPrimitiveOnGrazingRays (tangent to a random point
// of a sphere, round cone or wedge, nudged 1e-6 or 2e-6 in or out), cast against shapes with
// their boundary pieces (the origins lie outside the bounds, so every ray takes the piece walk):
// the same hit or miss as the primitive's own cast for every nudged ray (only the exactly tangent
// ones may go either way), and hit points on the boundary.
TEST(RaycastShape, PieceWalkHitsAndMissesGrazingRaysAsThePrimitiveDoes) {
  std::mt19937 rng(31);
  int nudged = 0, tangentApart = 0;
  for (int e = 0; e < 60; ++e) {
    const SphereMesh m = grazingMesh(rng, e);
    const Shape shape(m);
    ASSERT_FALSE(shape.rayPieces().empty());
    const Primitive& prim = shape.primitives()[0];
    for (int k = 0; k < 200; ++k) {
      Ray ray;
      if (!grazingRay(rng, prim, k, ray)) continue;
      const auto want = raycast(prim, ray), got = raycast(shape, ray);
      if (k % 5 == 2) {
        tangentApart += bool(want) != bool(got);
        continue;
      }
      ++nudged;
      ASSERT_EQ(bool(got), bool(want)) << e << " " << k;
      if (got) {
        EXPECT_LT(std::abs(signedDistance(prim, got->point)), 1e-4f) << e << " " << k;
      }
    }
  }
  EXPECT_GT(nudged, 9000);
  EXPECT_LT(tangentApart, 200);  // 58 of about 2400 exactly tangent rays when written
}

// The pieces are listed once however many primitives share them, and pieces strictly inside
// another primitive are left out. Two triangles sharing an edge: 4 corner spheres (not 6), 5 edge
// cones (not 6), 4 tangent triangles; a small sphere deep inside one wedge adds no piece, one
// crossing its boundary adds its sphere.
TEST(RaycastShape, BoundaryPiecesAreSharedAndEngulfedOnesLeftOut) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.3f}, {{2, 0, 0}, 0.35f}, {{1, 1.5f, 0}, 0.3f}, {{1, -1.5f, 0}, 0.4f}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}};
  auto count = [](const Shape& s, RayPieceKind kind) {
    return std::count_if(s.rayPieces().begin(), s.rayPieces().end(),
                         [&](const RayPiece& p) { return p.kind == kind; });
  };
  const Shape two(m);
  EXPECT_EQ(count(two, RayPieceKind::Sphere), 4);
  EXPECT_EQ(count(two, RayPieceKind::Lateral), 5);
  EXPECT_EQ(count(two, RayPieceKind::Face), 4);
  m.spheres.push_back({{1, 0.5f, 0}, 0.05f});     // well inside the first wedge: no piece
  m.spheres.push_back({{1, 0.5f, 0.25f}, 0.1f});  // sticks out of its face: a piece
  const Shape more(m);
  EXPECT_EQ(more.primitives().size(), 4u);
  EXPECT_EQ(count(more, RayPieceKind::Sphere), 5);
  // And the pieces still give the solid's first hits (the primitive walk as the oracle).
  const Shape walk(m, {.rayPieces = false});
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int k = 0; k < 2000; ++k) {
    const glm::vec3 o = 6.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + 1e-3f);
    const glm::vec3 target(1.0f + u(rng), 1.5f * u(rng), 0.4f * u(rng));
    const Ray ray{o, glm::normalize(target - o), 20.0f};
    const auto got = raycast(more, ray), want = raycast(walk, ray);
    ASSERT_EQ(bool(got), bool(want)) << k;
    if (got) {
      EXPECT_NEAR(got->distance, want->distance, 1e-5f) << k;
    }
  }
}

// Degenerate cases of the boundary pieces, each once wrong (a reviewer's reproductions):
// - a cone to a zero-radius sphere at the origin: its lateral surface's key equalled the other
//   sphere's, so the surface was dropped and a ray through it missed;
// - a zero-radius corner at (0, 0, 1): a face's key equalled that sphere's and the face was
// dropped;
// - an edge whose length squares to zero in float: the piece box divided 0 by 0;
// - rays passing 1e-5 to 3e-4 clear of a zero-radius or 1e-3-thick segment, or aimed at a flat
//   triangle (zero-radius corners) just inside an edge: the lateral discriminant B^2 - A C
//   cancelled and gave crossings off the solid (61% of the clear rays hit, up to 4e-4 off the
//   boundary).
TEST(RaycastShape, BoundaryPiecesOfDegenerateElements) {
  auto lateral = [](const Shape& s) {
    return std::count_if(s.rayPieces().begin(), s.rayPieces().end(),
                         [](const RayPiece& p) { return p.kind == RayPieceKind::Lateral; });
  };
  SphereMesh cone;
  cone.spheres = {{{-1, 0, 0}, 0.5f}, {{0, 0, 0}, 0.0f}};
  cone.segments = {{0, 1}};
  const Shape pointed(cone), pointedWalk(cone, {.rayPieces = false});
  EXPECT_EQ(lateral(pointed), 1);
  const Ray down{{-0.3f, 5.0f, 0.0f}, {0, -1, 0}, 100.0f};
  ASSERT_TRUE(raycast(pointed, down));
  EXPECT_NEAR(raycast(pointed, down)->distance, raycast(pointedWalk, down)->distance, 1e-6f);
  EXPECT_TRUE(raycastAny(pointed, down));

  SphereMesh tri;
  tri.spheres = {{{0, 0, 1}, 0.0f}, {{2, 0, 1}, 0.5f}, {{0, 2, 1}, 0.5f}};
  tri.triangles = {{0, 1, 2}};
  const Shape face(tri), faceWalk(tri, {.rayPieces = false});
  EXPECT_EQ(std::count_if(face.rayPieces().begin(), face.rayPieces().end(),
                          [](const RayPiece& p) { return p.kind == RayPieceKind::Face; }),
            2);
  const Primitive& w = face.primitives()[0];
  glm::vec3 c(0.0f);
  for (const Sphere& k : w.corners) c += (k.center + k.radius * w.nPlus) / 3.0f;
  const Ray headOn{c + 5.0f * w.nPlus, -w.nPlus, 100.0f};
  ASSERT_TRUE(raycast(face, headOn));
  EXPECT_NEAR(raycast(face, headOn)->distance, 5.0f, 1e-5f);
  EXPECT_EQ(raycast(face, headOn)->normal, raycast(faceWalk, headOn)->normal);

  SphereMesh tiny;
  tiny.spheres = {{{0, 0, 0}, 1e-3f}, {{1e-24f, 0, 0}, 1e-3f}, {{0, 1, 0}, 0.5f}};
  tiny.segments = {{0, 1}};
  const Shape tinyShape(tiny);  // traps a NaN if the box divides by the zero length
  EXPECT_TRUE(raycast(tinyShape, Ray{{0, 0, 5}, {0, 0, -1}, 10}));

  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), v(0.0f, 1.0f);
  for (float r : {0.0f, 1e-3f}) {
    SphereMesh rod;
    rod.spheres = {{{-1, 0, 0}, r}, {{1, 0, 0}, r}};
    rod.segments = {{0, 1}};
    const Shape shape(rod);
    for (float gap : {1e-5f, 3e-5f, 1e-4f, 3e-4f})
      for (int k = 0; k < 500; ++k) {
        const float angle = 3.14159265f * u(rng);
        const glm::vec3 radial(0.0f, std::cos(angle), std::sin(angle));
        const glm::vec3 p = glm::vec3(0.9f, 0.0f, 0.0f) + (r + gap) * radial;
        const glm::vec3 d = glm::normalize(glm::cross(radial, glm::vec3(1, 0, 0)) +
                                           0.7f * u(rng) * glm::vec3(1, 0, 0));
        EXPECT_FALSE(raycast(shape, Ray{p - 3.0f * d, d, 6.0f})) << r << " " << gap << " " << k;
      }
  }
  SphereMesh flat;
  flat.spheres = {{{0, 0, 0}, 0.0f}, {{2, 0, 0}, 0.0f}, {{0, 2, 0}, 0.0f}};
  flat.triangles = {{0, 1, 2}};
  const Shape flatShape(flat), flatWalk(flat, {.rayPieces = false});
  for (int k = 0; k < 5000; ++k) {
    const glm::vec3 target(0.2f + 1.5f * v(rng), 1e-4f * v(rng), 0.0f);
    const glm::vec3 d = glm::normalize(glm::vec3(u(rng), u(rng), -0.2f - v(rng)));
    const Ray ray{target - 3.0f * d, d, 6.0f};
    const auto got = raycast(flatShape, ray), want = raycast(flatWalk, ray);
    ASSERT_EQ(bool(got), bool(want)) << k;
    if (got) {
      EXPECT_NEAR(got->distance, want->distance, 1e-5f) << k;
    }
  }
}

// A ray along the axis of a pointed cone, into its zero-radius tip (found by a reviewer): the line
// meets the cone in a double root at the apex, which rounding splits across it; the entering
// root fell on the other nappe and the piece walk took the far sphere's entry, 0.16 inside the
// solid (or missed, with maxDistance 3.1). Then over random pointed cones, such rays must hit the
// tip, as often as the per-primitive walk does (which, for rays leaving the body through a tip,
// reports the tip as an entry: a known error of that walk, noted in benchmarks/collision.md).
TEST(RaycastShape, PieceWalkAlongTheAxisIntoAZeroRadiusTip) {
  SphereMesh m;
  m.spheres = {{{-0x1.b4ccep-3f, -0x1.8a906p-4f, -0x1.2276d4p-2f}, 0.0f},
               {{0x1.064ed4p-2f, -0x1.d5194ap-2f, -0x1.7f3758p-2f}, 0x1.c400ecp-2f}};
  m.segments = {{0, 1}};
  const Shape pieces(m), walk(m, {.rayPieces = false});
  for (float maxT : {INFINITY, 3.1f}) {
    const Ray ray{{-0x1.47f7bep+1f, 0x1.b6c252p+0f, 0x1.5b498p-3f},  // the tip - 3 axis
                  {0x1.90e3eap-1f, -0x1.34f23ap-1f, -0x1.3567b8p-3f},
                  maxT};
    for (const Shape* s : {&pieces, &walk}) {
      const auto h = raycast(*s, ray);
      ASSERT_TRUE(h) << maxT;
      EXPECT_NEAR(h->distance, 3.0f, 1e-5f);
      EXPECT_TRUE(raycastAny(*s, ray));
    }
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int wrongPieces = 0, wrongWalk = 0;
  for (int k = 0; k < 2000; ++k) {
    const glm::vec3 tipAt(u(rng), u(rng), u(rng));
    glm::vec3 axis(u(rng), u(rng), u(rng));
    if (glm::length(axis) < 0.2f) continue;
    axis = glm::normalize(axis);
    SphereMesh cone;
    cone.spheres = {{tipAt, 0.0f}, {tipAt + (1.0f + 0.3f * u(rng)) * axis, 0.4f + 0.2f * u(rng)}};
    cone.segments = {{0, 1}};
    const Ray ray{tipAt - 3.0f * axis, axis};
    const auto a = raycast(Shape(cone), ray), b = raycast(Shape(cone, {.rayPieces = false}), ray);
    wrongPieces += !a || std::abs(a->distance - 3.0f) > 1e-5f;
    wrongWalk += !b || std::abs(b->distance - 3.0f) > 1e-5f;
  }
  EXPECT_LE(wrongPieces, wrongWalk);
  EXPECT_LE(wrongPieces, 20);  // of 2000 (rays this close to an apex graze it)
  // The other way (found by a second reviewer): a ray through the body that leaves through the
  // tip, along the axis, enters at the big cap (1.5), not at the tip (3) as the per-primitive walk
  // said when both lateral roots fell on the apex and its caps were skipped.
  SphereMesh out;
  out.spheres = {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.5f}};
  out.segments = {{0, 1}};
  const Ray back{{3, 0, 0}, {-1, 0, 0}};
  for (const Shape& s : {Shape(out), Shape(out, {.rayPieces = false})}) {
    const auto h = raycast(s, back);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->distance, 1.5f, 1e-5f);
  }
  const auto iv = intersectLine(Shape(out).primitives()[0], back.origin, back.direction);
  ASSERT_TRUE(iv);
  EXPECT_NEAR(iv->enter, 1.5f, 1e-5f);
  EXPECT_NEAR(iv->exit, 3.0f, 1e-5f);
  std::printf("pieces wrong on %d, walk on %d of 2000 rays into a tip\n", wrongPieces, wrongWalk);
}

// Two errors of the lateral cone test found in review, in both walks:
// - a zero-radius tip: the band's seam slack let a crossing on the cone's other nappe count as on
//   the round cone, and with two "lateral" crossings the caps were skipped, so a ray entering
//   through the big cap and passing within 8e-6 of the tip reported its exit (3.0067) as its
//   entry (1.5133); rays exactly through the tip remain a degenerate case;
// - an end sphere containing the other but for float rounding (|dr| / L within 3e-8 of 1): the
//   slope formed in float is 1, c^2 = 0, and the lateral cone was a whole plane: a ray was hit
//   where it crossed that plane, 0.17 outside the solid. Such an edge is now the larger sphere.
TEST(RaycastShape, LateralConeAtAZeroRadiusTipAndAtSlopeOne) {
  SphereMesh tip;
  tip.spheres = {{{0, 0, 0}, 0.0f}, {{1, 0, 0}, 0.5f}};
  tip.segments = {{0, 1}};
  const Shape pieces(tip), walk(tip, {.rayPieces = false});
  for (float dy : {2e-6f, 5e-6f, 8e-6f, 1.2e-5f, 3e-5f}) {
    const glm::vec3 o(3.0f, 0.2f, 0.0f);
    const Ray ray{o, glm::vec3(0.0f, dy, 0.0f) - o};
    std::vector<RayHit> all;
    raycastAll(walk, ray, all);
    ASSERT_FALSE(all.empty());
    for (const auto& h : {raycast(pieces, ray), raycast(walk, ray),
                          raycast(walk.primitives()[0], ray), std::optional<RayHit>(all[0])}) {
      ASSERT_TRUE(h) << dy;
      EXPECT_NEAR(h->distance, 1.513319f, 2e-5f) << dy;
    }
  }
  // An edge from a unit sphere to one whose radius is 1 - L (1 - 1e-8): searched for a case
  // where the float slope rounds to 1.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.5f, 1.0f);
  int found = 0;
  for (int it = 0; it < 100000 && found < 5; ++it) {
    const Sphere a{{0, 0, 0}, 1.0f};
    Sphere b{{u(rng), 0.3f * u(rng), 0.0f}, 0.0f};
    const double len = glm::length(glm::dvec3(b.center));
    b.radius = float(1.0 - len * (1.0 - 1e-8));
    const double dr = double(b.radius) - 1.0;
    if (!(std::abs(dr) < len) || b.radius < 0.0f) continue;
    const float s = float(dr) * float(1.0 / len);
    if (1.0f - s * s > 0.0f) continue;
    ++found;
    const Primitive p = makeRoundCone(a, b);
    EXPECT_EQ(p.cones[0].length, 0.0f);  // the larger sphere
    const glm::vec3 axis = glm::normalize(b.center);
    const glm::vec3 side = glm::normalize(glm::cross(axis, glm::vec3(0, 0, 1)));
    // Through a point of the tangent plane 0.17 outside the unit sphere, on into the sphere: the
    // hit must be the sphere's, not the plane's.
    const glm::vec3 target = axis + 0.6f * side;
    const glm::vec3 d = glm::normalize(-axis + 0.3f * glm::vec3(0, 0, 1));
    const Ray ray{target - 5.0f * d, d};
    SphereMesh m;
    m.spheres = {a, b};
    m.segments = {{0, 1}};
    const Shape pieces(m), walk(m, {.rayPieces = false});
    for (const auto& h : {raycast(p, ray), raycast(pieces, ray), raycast(walk, ray)}) {
      ASSERT_TRUE(h);
      EXPECT_LT(std::abs(glm::length(h->point) - 1.0f), 1e-5f);
    }
  }
  EXPECT_GT(found, 0);
}

// A shape's first hit on a wedge solves the three edge cones four-wide (raycast.cpp,
// coneEntries); a single primitive's cast solves them one by one. Both must agree bit for bit, the
// reported piece (hence the normal) included, on the wedges builders make: slender (two corners
// close, or all three nearly collinear), strongly tapered, and ordinary, with rays aimed at
// points near the edges and corners from outside (the path where no tangent triangle is crossed),
// and at random points. The four-wide path is checked to have run by counting rays whose hit is
// on an edge cone or corner sphere rather than a tangent triangle.
TEST(RaycastShape, FourWideEdgeConesMatchTheScalarConeTestBitForBit) {
  std::mt19937 rng(57);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.0f, 1.0f);
  int onCones = 0, hits = 0, wedges = 0;
  for (int e = 0; e < 600; ++e) {
    Sphere s[3];
    for (Sphere& x : s) x = {{u(rng), u(rng), u(rng)}, 0.02f + 0.5f * w(rng) * w(rng)};
    if (e % 3 == 1) s[1].center = s[0].center + 0.1f * glm::vec3(u(rng), u(rng), u(rng));
    if (e % 3 == 2)
      s[2].center = 0.5f * (s[0].center + s[1].center) + 0.03f * glm::vec3(u(rng), u(rng), u(rng));
    SphereMesh m;
    m.spheres = {s[0], s[1], s[2]};
    m.triangles = {{0, 1, 2}};
    const Shape shape(m, {.rayPieces = false});  // the per-primitive walk, four-wide
    if (shape.primitives().size() != 1) continue;
    const Primitive& prim = shape.primitives()[0];
    if (prim.kind != PrimitiveKind::Wedge || !shape.wedgeRays()[0].used) continue;
    ++wedges;
    for (int k = 0; k < 100; ++k) {
      // A target on an edge's axis or at a corner, pushed outward a little, or anywhere nearby.
      const int a = k % 3, b = (a + 1) % 3;
      const float f = w(rng);
      glm::vec3 target = k % 4 == 3 ? glm::vec3(u(rng), u(rng), u(rng))
                                    : (1.0f - f) * s[a].center + f * s[b].center +
                                          0.6f * glm::vec3(u(rng), u(rng), u(rng));
      glm::vec3 dir = glm::vec3(u(rng), u(rng), u(rng));
      if (glm::length(dir) < 1e-2f) continue;
      dir = glm::normalize(dir);
      const Ray ray{target - 4.0f * dir, dir, 8.0f};
      auto want = raycast(prim, ray);
      auto got = raycast(shape, ray);
      ASSERT_EQ(bool(got), bool(want)) << e << " " << k;
      if (!want) continue;
      ++hits;
      EXPECT_EQ(got->distance, want->distance) << e << " " << k;
      EXPECT_EQ(got->normal, want->normal) << e << " " << k;
      EXPECT_EQ(got->exit, want->exit) << e << " " << k;
      if (glm::dot(want->normal, prim.nPlus) < 0.9999f &&
          glm::dot(want->normal, prim.nMinus) < 0.9999f)
        ++onCones;
    }
  }
  EXPECT_GT(wedges, 250);
  EXPECT_GT(hits, 7000);
  EXPECT_GT(onCones, hits / 3);
}

// The eight-wide BVH walk (SIMD) and the binary one find the same answers bit for bit: first hit
// (distance, primitive, normal, exit), any hit and all hits. Shapes from 1 to about 300
// primitives; rays from outside, from inside, grazing a primitive's bounding sphere and from far
// away (10^4 x the shape's size); unlimited and short ones.
TEST(RaycastShape, WideAndBinaryTraversalsAgreeBitForBit) {
  int hits = 0, exits = 0;
  for (uint32_t seed = 41; seed <= 48; ++seed) {
    const int spheres[] = {3, 8, 40, 120, 400};
    const SphereMesh mesh = randomMesh(seed, spheres[seed % 5]);
    const Shape wide(mesh, {.rayTraversal = RayTraversal::Wide, .rayPieces = false});
    const Shape binary(mesh, {.rayTraversal = RayTraversal::Binary, .rayPieces = false});
    ASSERT_FALSE(wide.wideNodes().empty());
    ASSERT_TRUE(binary.wideNodes().empty());
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int k = 0; k < 1500; ++k) {
      glm::vec3 o = 2.5f * glm::vec3(u(rng), u(rng), u(rng));
      glm::vec3 target = 0.8f * glm::vec3(u(rng), u(rng), u(rng));
      if (k % 5 == 1) o = wide.mesh().spheres[k % wide.mesh().spheres.size()].center;
      if (k % 5 == 2) {  // tangent to a primitive's bounding sphere
        const Sphere& b = wide.primitives()[k % wide.primitives().size()].boundingSphere;
        glm::vec3 t = glm::normalize(glm::cross(target - b.center, glm::vec3(0.3f, 1, 0.2f)));
        target = b.center + b.radius * glm::normalize(glm::cross(t, target - b.center));
        o = target - 3.0f * t;
      }
      if (k % 5 == 3) o = target + 1e4f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
      const glm::vec3 d = target - o;
      if (glm::length(d) < 1e-3f) continue;
      const Ray ray{o, d, k % 7 ? 2e4f : 1.5f};
      const auto a = raycast(wide, ray), b = raycast(binary, ray);
      ASSERT_EQ(bool(a), bool(b)) << seed << " " << k;
      if (a) {
        EXPECT_EQ(a->distance, b->distance) << seed << " " << k;
        EXPECT_EQ(a->primitive, b->primitive) << seed << " " << k;
        EXPECT_EQ(a->normal, b->normal) << seed << " " << k;
        EXPECT_EQ(a->exit, b->exit) << seed << " " << k;
        ++hits;
        exits += a->exit;
      }
      EXPECT_EQ(raycastAny(wide, ray), raycastAny(binary, ray)) << seed << " " << k;
      std::vector<RayHit> allA, allB;
      raycastAll(wide, ray, allA);
      raycastAll(binary, ray, allB);
      ASSERT_EQ(allA.size(), allB.size()) << seed << " " << k;
      for (size_t i = 0; i < allA.size(); ++i) EXPECT_EQ(allA[i].distance, allB[i].distance);
    }
  }
  EXPECT_GT(hits, 3000);
  EXPECT_GT(exits, 500);
}

// Checks that every item of @p tree (items() of them) sits in exactly one lane, and every node
// but the root is exactly one lane's child; @p lane(node, lane, item) checks an item's lane.
template <class LaneCheck>
void expectEachItemOnce(const std::vector<WideNode>& tree, size_t items, LaneCheck&& lane) {
  std::vector<int> seen(items, 0), parents(tree.size(), 0);
  for (const WideNode& n : tree) {
    ASSERT_GE(n.count, 1u);
    ASSERT_LE(n.count, 8u);
    for (uint32_t l = 0; l < n.count; ++l) {
      if (n.child[l] & kWidePrimitive) {
        const uint32_t p = n.child[l] & ~kWidePrimitive;
        ASSERT_LT(p, seen.size());
        ++seen[p];
        lane(n, l, p);
      } else {
        ASSERT_LT(n.child[l], tree.size());
        ++parents[n.child[l]];
      }
    }
  }
  for (int c : seen) EXPECT_EQ(c, 1);
  for (size_t i = 1; i < tree.size(); ++i) EXPECT_EQ(parents[i], 1);
}

// Every primitive sits in exactly one lane of the wide BVH, inside its lane's box, and every
// node but the root is some lane's child.
TEST(RaycastShape, WideBvhHoldsEveryPrimitiveOnce) {
  for (int spheres : {1, 5, 40, 400}) {
    const Shape shape(randomMesh(60 + spheres, spheres));
    expectEachItemOnce(shape.wideNodes(), shape.primitives().size(),
                       [&](const WideNode& n, uint32_t l, uint32_t p) {
                         const Aabb b = bounds(shape.primitives()[p]);
                         for (int a = 0; a < 3; ++a) {
                           EXPECT_LE(n.lo[a][l], b.min[a]);
                           EXPECT_GE(n.hi[a][l], b.max[a]);
                         }
                       });
    // The boundary pieces' tree likewise (the least-area test sees only the node lanes).
    expectEachItemOnce(shape.pieceNodes(), shape.rayPieces().size(),
                       [](const WideNode&, uint32_t, uint32_t) {});
  }
}

// Every layout of a binary subtree in at most @p limit lanes of its parent, as (lanes, summed area
// of the wide nodes it makes), listed one by one (the brute-force oracle of the collapse): the
// subtree as one lane holding its own node, or (a leaf) its items, or (an inner node) any layout
// of its left child beside any of its right child.
std::vector<std::pair<int, double>> allLayouts(const Bvh& bvh, uint32_t b, int limit) {
  const Bvh::Node& n = bvh.nodes()[b];
  std::vector<std::pair<int, double>> out;
  double inside = INFINITY;  // the node's own contents in eight lanes, the cheapest way
  if (n.leaf()) {
    if (int(n.count) <= limit) out.push_back({int(n.count), 0.0});
    inside = 0.0;
  } else {
    const auto left = allLayouts(bvh, b + 1, 7), right = allLayouts(bvh, n.offset, 7);
    for (const auto& [cl, al] : left)
      for (const auto& [cr, ar] : right) {
        if (cl + cr <= limit) out.push_back({cl + cr, al + ar});
        if (cl + cr <= 8) inside = std::min(inside, al + ar);
      }
  }
  out.push_back({1, double(n.box.surfaceArea()) + inside});  // last: the node of its own
  return out;
}

// The wide BVH is a collapse of the binary one (each lane's box is a binary node's or an item's)
// whose wide nodes have the least summed surface area of all collapses, so that a ray enters the
// fewest; the oracle lists every collapse (small trees: 3-60 spheres, leaves of up to four).
TEST(RaycastShape, WideBvhIsTheCollapseOfLeastNodeArea) {
  for (int spheres : {3, 8, 14, 20, 30, 45, 60}) {
    const Shape shape(randomMesh(90 + spheres, spheres));
    const Bvh& bvh = shape.bvh();
    const auto& nodes = shape.wideNodes();
    double area = 0.0;
    for (const WideNode& n : nodes)
      for (uint32_t l = 0; l < n.count; ++l) {
        if (n.child[l] & kWidePrimitive) continue;
        const Aabb box{{n.lo[0][l], n.lo[1][l], n.lo[2][l]}, {n.hi[0][l], n.hi[1][l], n.hi[2][l]}};
        const bool binaryBox = std::any_of(
            bvh.nodes().begin(), bvh.nodes().end(),
            [&](const auto& b) { return b.box.min == box.min && b.box.max == box.max; });
        EXPECT_TRUE(binaryBox) << spheres;
        area += box.surfaceArea();
      }
    area += bvh.nodes()[0].box.surfaceArea();  // the root, which every ray that meets it enters
    const double least = allLayouts(bvh, 0, 1).back().second;  // the root: always a node
    EXPECT_NEAR(area, least, 1e-5 * least) << spheres << " spheres, " << nodes.size() << " nodes";
  }
}

TEST(RaycastShape, BatchMatchesSingle) {
  Shape shape(randomMesh(21));
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Ray> rays;
  for (int k = 0; k < 500; ++k) {
    glm::vec3 o = 2.5f * glm::vec3(u(rng), u(rng), u(rng));
    rays.push_back({o, 0.5f * glm::vec3(u(rng), u(rng), u(rng)) - o, 6.0f});
  }
  std::vector<RayHit> hits(rays.size());
  std::vector<uint8_t> occ(rays.size());
  raycast(shape, rays, hits);
  raycastAny(shape, rays, occ);
  for (size_t i = 0; i < rays.size(); ++i) {
    auto h = raycast(shape, rays[i]);
    ASSERT_EQ(hits[i].hit(), bool(h));
    if (h) {
      EXPECT_EQ(hits[i].distance, h->distance);
      EXPECT_EQ(hits[i].primitive, h->primitive);
    }
    EXPECT_EQ(occ[i] != 0, raycastAny(shape, rays[i]));
  }
}

}  // namespace
}  // namespace spheremesh
