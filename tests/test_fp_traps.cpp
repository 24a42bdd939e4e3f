// The floating-point traps themselves (tests/fp_traps.h): the library computes no invalid
// operation even where its registers or stack hold leftovers that are signalling NaNs.
//
// Found by a CI failure (EditorFigures under ThreadSanitizer, once in many runs): GCC 12 computes
// a vec3's x and y as two lanes of a four-lane register (its V2SF operations) and, after a spill,
// reloaded the value with a 16-byte load whose upper lanes were stack leftovers; the `w / len`
// of closest(RoundConeData) then divided those lanes too, and a leftover that was a signalling
// NaN raised FE_INVALID (GCC bug 110762). The build turns that vectorisation off for GCC < 14
// (CMakeLists.txt). The tests put signalling NaNs where such lanes come from: the stack before
// each query (without the flag the ThreadSanitizer build traps there every time, instead of once
// in many runs), and the undefined upper half of a vec3 argument's register (the Release build
// traps there).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(_WIN32)
#include <immintrin.h>
#endif

#include <glm/geometric.hpp>

#include "spheremesh/primitive.h"
#include "spheremesh/raycast.h"
#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"

namespace spheremesh {
namespace {

// A signalling NaN: exponent all ones, quiet bit clear, payload non-zero.
constexpr uint32_t kSignallingNaN = 0x7fa00001u;

// Leaves 32 KiB of the stack below the caller full of signalling NaNs, as an earlier call's
// leftovers might be; the next call's frame lies on them.
[[gnu::noinline]] void dirtyTheStack() {
  volatile uint32_t junk[8192];
  for (volatile uint32_t& x : junk) x = kSignallingNaN;
}

SphereMesh mixed() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.3f}, {{1, 0, 0}, 0.2f},       {{0, 1, 0}, 0.25f},   {{0, 2, 0}, 0.1f},
               {{3, 0, 0}, 0.4f}, {{-2, -1, 0.5f}, 0.15f}, {{-2, 1, 0.5f}, 0.3f}};
  m.triangles = {{0, 1, 2}};
  m.segments = {{2, 3}, {5, 6}};
  return m;
}

// A sphere, two round cones and a wedge of mixed(): every kind of primitive.
std::vector<Primitive> mixedPrimitives() {
  const SphereMesh m = mixed();
  const Sphere* s = m.spheres.data();
  return {makeSphere(s[4]), makeRoundCone(s[2], s[3]), makeRoundCone(s[5], s[6]),
          makeWedge(s[0], s[1], s[2])};
}

// Points all around the shapes: beyond the cone ends (the `w / len` path of the CI failure),
// on the lateral surfaces, inside, on the axes.
std::vector<glm::vec3> queryPoints() {
  std::vector<glm::vec3> p;
  Rng rng(11);
  for (int i = 0; i < 400; ++i)
    p.push_back({float(rng.uniform() * 8.0 - 4.0), float(rng.uniform() * 6.0 - 3.0),
                 float(rng.uniform() * 4.0 - 2.0)});
  p.push_back({0, 3, 0});     // beyond the segment's thin end, on its axis
  p.push_back({0, -1, 0});    // beyond the thick end of the triangle's edge
  p.push_back({0, 1.5f, 0});  // on the segment's axis, inside
  return p;
}

TEST(FpTraps, SignallingNaNLeftoversOnTheStackNeverTrapPrimitiveQueries) {
  const std::vector<Primitive> prims = mixedPrimitives();
  float sum = 0.0f;
  for (const glm::vec3& p : queryPoints()) {
    for (const Primitive& prim : prims) {
      dirtyTheStack();
      const ClosestPoint c = closest(prim, p);
      dirtyTheStack();
      sum += c.distance + signedDistance(prim, p) + glm::dot(c.normal, c.point);
    }
  }
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(FpTraps, SignallingNaNLeftoversOnTheStackNeverTrapShapeQueries) {
  const SphereMesh m = mixed();
  const Shape shape(m);
  ShapeSettings gridded;
  gridded.candidateGrid = true;
  const Shape grid(m, gridded);
  float sum = 0.0f;
  for (const glm::vec3& p : queryPoints()) {
    dirtyTheStack();
    const ShapeClosest c = shape.closest(p);
    dirtyTheStack();
    sum += c.distance + grid.signedDistance(p);
    dirtyTheStack();
    sum += glm::length(shape.projectToBoundary(p));
    dirtyTheStack();
    const std::optional<RayHit> hit = raycast(shape, Ray{p, glm::normalize(-p + 0.01f)});
    if (hit) sum += hit->distance;
  }
  EXPECT_TRUE(std::isfinite(sum));
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(_WIN32)
// The x86-64 System V convention passes a glm::vec3 by value as x and y in the low half of xmm0
// and z in xmm1, and leaves xmm0's upper half undefined: a caller may leave anything there, and
// GCC 12's two-lane code computes on it (in the Release build this, not the stack, is where the
// lanes came from; found in review: the stack test above passes there without the fix). Each
// function is called through a pointer whose first vector parameter is a whole __m128, with
// signalling NaNs in its upper half: the same registers as a vec3 argument, filled on purpose.
// (The pointer cast is formally undefined; it matches the calling convention exactly.)
template <class Fn, class F>
Fn asLanes(F* f) {
  return reinterpret_cast<Fn>(reinterpret_cast<void (*)()>(f));
}

TEST(FpTraps, SignallingNaNsInTheUpperLanesOfAVec3ArgumentNeverTrap) {
  const float nan = std::bit_cast<float>(kSignallingNaN);
  const std::vector<Primitive> prims = mixedPrimitives();
  using ConeClosest = ClosestPoint (*)(const RoundConeData&, __m128, float);
  using PrimClosest = ClosestPoint (*)(const Primitive&, __m128, float);
  using PrimDistance = float (*)(const Primitive&, __m128, float);
  using PrimSupport = glm::vec3 (*)(const Primitive&, __m128, float);
  const auto coneClosest = asLanes<ConeClosest>(
      static_cast<ClosestPoint (*)(const RoundConeData&, glm::vec3)>(&closest));
  const auto primClosest =
      asLanes<PrimClosest>(static_cast<ClosestPoint (*)(const Primitive&, glm::vec3)>(&closest));
  const auto primDistance =
      asLanes<PrimDistance>(static_cast<float (*)(const Primitive&, glm::vec3)>(&signedDistance));
  const auto primSupport = asLanes<PrimSupport>(&support);
  float sum = 0.0f;
  for (const glm::vec3& p : queryPoints()) {
    const __m128 xy = _mm_setr_ps(p.x, p.y, nan, nan);
    for (const Primitive& prim : prims) {
      const ClosestPoint c = primClosest(prim, xy, p.z);
      sum += c.distance + primDistance(prim, xy, p.z) + primSupport(prim, xy, p.z).x;
      if (prim.kind == PrimitiveKind::RoundCone)
        sum += coneClosest(prim.cones[0], xy, p.z).distance;
    }
  }
  EXPECT_TRUE(std::isfinite(sum));
}
#endif

}  // namespace
}  // namespace spheremesh
