// Exact ray casts against sphere-mesh primitives (DESIGN.md, "Exact geometry").
//
// Every primitive is convex, so a line meets it in one interval [enter, exit], and both ends lie
// on its boundary. Rather than intersecting pieces and merging, we collect every parameter at
// which the line crosses a piece of the boundary and take the smallest and the largest:
//
// - Round cone (c0, r0)-(c1, r1), u the axis, s = dr / L, c = sqrt(1 - s^2): with x the axial
//   and y the radial coordinate of a point relative to c0, the lateral surface is the cone
//   c y = r0 + s x over the band x in [-s r0, L - s r1] between the two tangent circles; the rest
//   of the boundary is the cap of sphere 0 (x <= -s r0) and the cap of sphere 1 (x >= L - s r1).
//   Substituting the ray into c^2 y^2 = (r0 + s x)^2 gives one quadratic (Quilez, "Rounded cone -
//   intersection", iquilezles.org; Embree's round-line intersector does the same for its
//   cone-sphere curves). The band keeps the right nappe (r0 + s x >= 0 on it).
// - Wedge: its boundary is the two tangent triangles (corners c_i + r_i n+-) plus parts of the
//   three edge cones' boundaries; any piece of an edge cone's boundary that is not the wedge's
//   lies inside the wedge, so the min and max over the edge cones' crossings and the tangent
//   triangles' crossings are still the wedge's entry and exit (libigl's SphereMeshWedge casts the
//   same five pieces). Where the line crosses a tangent triangle, that crossing is taken as the
//   entry (against the triangle's normal) or the exit (along it): a convex body's boundary is
//   crossed once each way, and a first hit can then skip the edge cones.
//
// Precision: before solving, the origin moves along the ray to the point nearest the primitive's
// bounding sphere centre, so the quadratics see coordinates of the primitive's size, not of the
// ray's length (far origins would otherwise cancel catastrophically in the constant terms).
//
// Shapes: the union's first entry is the smallest primitive entry; a primitive whose interval
// holds t = 0 means the origin is inside, and then the union's exit is found by merging the
// intervals of every primitive along the ray. The first entry defers the exact tests: the BVH walk
// (front to back) gives candidates with a cheap lower bound of their entry (box, bounding sphere
// and the supporting half-spaces of Shape::rayBounds()); they are tested nearest bound first, and
// a candidate whose bound is past the best entry found is never tested. On overlapping
// sphere-meshes that halves the exact tests (benchmarks/collision.md). The walk runs over the
// shape's eight-wide BVH (Shape::wideNodes(): eight child boxes per AVX test, after Wald et al.
// 2008 and Embree's BVH8), or over the binary one it was collapsed from (RayTraversal::Binary);
// both see the same boxes and bounds, and ties go to the lower primitive index, so they agree bit
// for bit. A first hit from outside the shape's bounds skips all that and walks the boundary
// pieces instead (Shape::rayPieces(), "first hits over the boundary pieces" below).

#include "spheremesh/raycast.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SPHEREMESH_RAY_AVX 1
#else
#define SPHEREMESH_RAY_AVX 0
#endif

#include <glm/geometric.hpp>

namespace spheremesh {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

#if SPHEREMESH_RAY_AVX
// Whether this CPU runs the AVX forms (node tests, half-space clipping), detected once at start-up
// rather than behind a guard on every call (cpu_init first: this runs from a static initialiser).
const bool kCpuHasAvx = (__builtin_cpu_init(), __builtin_cpu_supports("avx"));
#endif

// Which piece of a primitive's boundary a crossing lies on, so that the hit normal comes from
// that piece's formula rather than a closest-point query.
enum Piece : uint8_t {
  kCap0 = 0,     // + cone index: cap of the cone's sphere 0
  kCap1 = 3,     // + cone index: cap of sphere 1
  kLateral = 6,  // + cone index: lateral surface
  kPlus = 9,     // tangent triangle on the n+ plane
  kMinus = 10,   // tangent triangle on the n- plane
  kBall = 11,    // a sphere primitive
};

// Running min and max of boundary-crossing parameters, with their pieces.
struct Crossings {
  float lo = kInf;
  float hi = -kInf;
  uint8_t loPiece = 0, hiPiece = 0;
  void add(float t, uint8_t piece) {
    if (t < lo) lo = t, loPiece = piece;
    if (t > hi) hi = t, hiPiece = piece;
  }
  bool any() const { return lo <= hi; }
};

// Both roots of |o + t d - c| = r (unit d), or false when the line misses the sphere. The
// discriminant is r^2 - |perpendicular offset|^2, which stays accurate for grazing rays.
inline bool sphereRoots(glm::vec3 c, float r, glm::vec3 o, glm::vec3 d, float& t0, float& t1) {
  glm::vec3 w = o - c;
  float b = glm::dot(w, d);
  glm::vec3 perp = w - b * d;
  float h = r * r - glm::dot(perp, perp);
  if (h < 0.0f) return false;
  float sq = std::sqrt(h);
  t0 = -b - sq;
  t1 = -b + sq;
  return true;
}

// Crossings of the line o + t d with the boundary of round cone @p i of a primitive.
// The lateral cone c^2 y^2 = (r0 + s x)^2 of a round cone (start centre @p c0, unit @p axis,
// start radius @p r0, slope @p s = dr / L, @p c2 = 1 - s^2) against the line o + t d, with x the
// axial and y the radial coordinate relative to c0: both roots, whether each exists and lies in
// the band [bandLo, bandHi], and the terms the cap tests need. Shared by coneCrossings() and the
// ray pieces, so both give the same roots bit for bit.
struct LateralRoots {
  float x0, dx, g, C;  // origin's axial coordinate, direction's, r0 + s x0, the constant term
  float A = 0.0f, B = 0.0f, disc = -1.0f;              // the rest of the quadratic
  float l0 = 0.0f, l1 = 0.0f, x0l = 0.0f, x1l = 0.0f;  // the roots and their axial coordinates
  bool real = false, has0 = false, has1 = false, in0 = false, in1 = false;
};

// The quadratic A t^2 + 2 B t + C of the lateral cone along the line and its discriminant (the
// roots are left to lateralRoots() and lateralEntry()).
inline LateralRoots lateralQuadratic(glm::vec3 c0, glm::vec3 axis, float r0, float s, float c2,
                                     glm::vec3 o, glm::vec3 d) {
  LateralRoots L;
  const glm::vec3 q0 = o - c0;
  L.x0 = glm::dot(q0, axis), L.dx = glm::dot(d, axis);
  // y^2 = |qp + t dp|^2 (radial parts): A t^2 + 2 B t + C.
  const glm::vec3 qp = q0 - L.x0 * axis, dp = d - L.dx * axis;
  L.g = r0 + s * L.x0;
  L.A = c2 * glm::dot(dp, dp) - s * s * L.dx * L.dx;
  L.B = c2 * glm::dot(qp, dp) - s * L.dx * L.g;
  L.C = c2 * glm::dot(qp, qp) - L.g * L.g;
  // disc = B^2 - A C, expanded (Lagrange's identity) into c^2 (|g dp - s dx qp|^2 - c^2 |qp x
  // dp|^2): B^2 and A C cancel to about 1e-7 of |qp|^2 in float, which made rays passing within
  // about 3e-4 of the size of a thin or zero-radius edge cross it; the cross product keeps the
  // error at about 1e-7 of |qp| in the ray's distance from the axis.
  const glm::vec3 w = L.g * dp - s * L.dx * qp, x = glm::cross(qp, dp);
  L.disc = c2 * (glm::dot(w, w) - c2 * glm::dot(x, x));
  return L;
}

inline LateralRoots lateralRoots(glm::vec3 c0, glm::vec3 axis, float r0, float s, float c2,
                                 float bandLo, float bandHi, glm::vec3 o, glm::vec3 d) {
  LateralRoots L = lateralQuadratic(c0, axis, r0, s, c2, o, d);
  if (!(L.disc >= 0.0f)) return L;
  L.real = true;
  // Stable roots (Numerical Recipes 5.6): q = -(B + sign(B) sqrt(disc)), t = q / A and C / q.
  const float q = -(L.B + std::copysign(std::sqrt(L.disc), L.B));
  L.has0 = L.A != 0.0f, L.has1 = q != 0.0f;
  L.l0 = L.has0 ? q / L.A : 0.0f, L.l1 = L.has1 ? L.C / q : 0.0f;
  L.x0l = L.x0 + L.l0 * L.dx, L.x1l = L.x0 + L.l1 * L.dx;
  // In the band and on the round cone's nappe (r0 + s x >= 0): the band's seam slack reaches
  // past a zero-radius tip onto the other nappe, whose crossing was then taken as an entry.
  L.in0 = L.has0 && L.x0l >= bandLo && L.x0l <= bandHi && r0 + s * L.x0l >= 0.0f;
  L.in1 = L.has1 && L.x1l >= bandLo && L.x1l <= bandHi && r0 + s * L.x1l >= 0.0f;
  return L;
}

// Of lateralRoots()'s two roots (the same values bit for bit), the one where the line enters the
// cone's solid, if it lies in the band on the round cone's nappe; else infinity. The cone's
// function F = c^2 y^2 - (r0 + s x)^2 along the line is A t^2 + 2 B t + C, whose slope A t + B
// is -sqrt(disc) at the root (-B - sqrt(disc)) / A: that is q / A when B >= 0 and C / q when B
// < 0 (q as there, signs as copysign takes them), whatever the sign of A.
inline float lateralEntry(glm::vec3 c0, glm::vec3 axis, float r0, float s, float c2, float bandLo,
                          float bandHi, glm::vec3 o, glm::vec3 d) {
  const LateralRoots L = lateralQuadratic(c0, axis, r0, s, c2, o, d);
  if (!(L.disc >= 0.0f)) return kInf;
  const float q = -(L.B + std::copysign(std::sqrt(L.disc), L.B));
  const bool viaC = std::signbit(L.B);
  if (viaC ? q == 0.0f : L.A == 0.0f) return kInf;  // a tangent line, or no second root
  const float l = viaC ? L.C / q : q / L.A;
  const float xl = L.x0 + l * L.dx;
  if (!(xl >= bandLo && xl <= bandHi)) return kInf;
  if (r0 + s * xl >= 0.0f) return l;
  // In the band but just off the nappe: a line through a zero-radius tip has a double root at the
  // apex, which rounding can split across it (one root at g = 0, the other at g = -4e-8); then
  // the other root, if it is on the nappe, is the tip itself. Any in-band root on the nappe is a
  // point of the solid, so it never comes before the first hit. (lateralRoots() forms and checks
  // both roots exactly as here.)
  const LateralRoots both = lateralRoots(c0, axis, r0, s, c2, bandLo, bandHi, o, d);
  return viaC ? (both.in0 ? both.l0 : kInf) : (both.in1 ? both.l1 : kInf);
}

inline void coneCrossings(const RoundConeData& k, uint8_t i, glm::vec3 o, glm::vec3 d,
                          Crossings& out) {
  float t0, t1;
  if (k.length == 0.0f) {  // an edge whose end sphere holds the other: that sphere
    if (sphereRoots(k.c0, k.r0, o, d, t0, t1)) out.add(t0, kCap0 + i), out.add(t1, kCap0 + i);
    return;
  }
  const float s = k.dr * k.invLength, c2 = 1.0f - s * s;
  const float r1 = k.r0 + k.dr;
  const float lo = -s * k.r0, hi = k.length - s * r1;
  // Seam tolerance: a crossing this close to a tangent circle counts for both neighbouring
  // pieces, so rounding cannot drop a hit that falls exactly on the seam (the pieces meet
  // tangentially there, so the parameter error this admits is second order).
  const float eps = 1e-5f * (k.length + k.r0 + r1);
  const LateralRoots L = lateralRoots(k.c0, k.axis, k.r0, s, c2, lo - eps, hi + eps, o, d);
  // The round cone lies in the convex solid K = {c y <= r0 + s x} of its lateral cone (both cap
  // spheres touch the cone from inside). A line that never crosses K's surface (no root on the
  // right nappe, r0 + s x >= 0) and does not start in it misses K, hence the round cone too.
  bool crossesK = false;
  if (L.real) {
    // Two lateral crossings inside the band are K's, and so the round cone's, entry and exit;
    // unless both lie at a zero-radius apex (a line through the tip: rounding can put its double
    // root there on the nappe, and a ray that crossed the body and leaves through the tip was
    // reported entering at the tip), where the caps are tested as below.
    if (L.in0 && L.in1 && (k.r0 + s * L.x0l > eps || k.r0 + s * L.x1l > eps)) {
      out.add(L.l0, kLateral + i), out.add(L.l1, kLateral + i);
      return;
    }
    if (L.in0) out.add(L.l0, kLateral + i);
    if (L.in1) out.add(L.l1, kLateral + i);
    crossesK = (L.has0 && k.r0 + s * L.x0l >= -eps) || (L.has1 && k.r0 + s * L.x1l >= -eps);
  }
  // Not crossing K: the line is all in K or all out; out when its point at t = 0 is (c y0 > g).
  if (!crossesK && (L.g < 0.0f || L.C > 0.0f)) return;
  if (sphereRoots(k.c0, k.r0, o, d, t0, t1)) {
    if (L.x0 + t0 * L.dx <= lo + eps) out.add(t0, kCap0 + i);
    if (L.x0 + t1 * L.dx <= lo + eps) out.add(t1, kCap0 + i);
  }
  if (sphereRoots(k.c0 + k.length * k.axis, r1, o, d, t0, t1)) {
    if (L.x0 + t0 * L.dx >= hi - eps) out.add(t0, kCap1 + i);
    if (L.x0 + t1 * L.dx >= hi - eps) out.add(t1, kCap1 + i);
  }
}

#if defined(__SSE2__)
// Three-operand dot products, four lanes at once.
inline __m128 dot4(__m128 x0, __m128 y0, __m128 z0, __m128 x1, __m128 y1, __m128 z1) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x0, x1), _mm_mul_ps(y0, y1)), _mm_mul_ps(z0, z1));
}
// Where @p keep, @p t; else infinity.
inline __m128 orInf(__m128 keep, __m128 t) {
  return _mm_or_ps(_mm_and_ps(keep, t), _mm_andnot_ps(keep, _mm_set1_ps(kInf)));
}
#endif

// The earliest of the crossings that coneCrossings() finds for a wedge's three edge cones, with
// its piece in @p x (x.lo and x.loPiece only), all three cones four-wide (see WedgeRay): the
// same operations per lane, the same crossings kept and the same tie rule (the first added
// wins), so the same value bit for bit. A first hit from outside that crosses no tangent triangle
// enters through the edge cones, and solving them one by one was most of a ray's cost on
// builder-made proxies, whose slender wedges are mostly edge cone (benchmarks/collision.md).
inline void coneEntries(const Primitive& prim, const WedgeRay& w, glm::vec3 o, glm::vec3 d,
                        Crossings& x) {
#if defined(__SSE2__)
  const __m128 ox = _mm_set1_ps(o.x), oy = _mm_set1_ps(o.y), oz = _mm_set1_ps(o.z);
  const __m128 dx = _mm_set1_ps(d.x), dy = _mm_set1_ps(d.y), dz = _mm_set1_ps(d.z);
  const __m128 ax = _mm_load_ps(w.ax), ay = _mm_load_ps(w.ay), az = _mm_load_ps(w.az);
  const __m128 qx = _mm_sub_ps(ox, _mm_load_ps(w.cx)), qy = _mm_sub_ps(oy, _mm_load_ps(w.cy)),
               qz = _mm_sub_ps(oz, _mm_load_ps(w.cz));
  const __m128 x0 = dot4(qx, qy, qz, ax, ay, az), da = dot4(dx, dy, dz, ax, ay, az);
  const __m128 r0 = _mm_load_ps(w.r0), sl = _mm_load_ps(w.s), eps = _mm_load_ps(w.eps);
  // Lateral cone: radial parts of the origin and the direction, then A t^2 + 2 B t + C.
  const __m128 px = _mm_sub_ps(qx, _mm_mul_ps(x0, ax)), py = _mm_sub_ps(qy, _mm_mul_ps(x0, ay)),
               pz = _mm_sub_ps(qz, _mm_mul_ps(x0, az));
  const __m128 ex = _mm_sub_ps(dx, _mm_mul_ps(da, ax)), ey = _mm_sub_ps(dy, _mm_mul_ps(da, ay)),
               ez = _mm_sub_ps(dz, _mm_mul_ps(da, az));
  const __m128 c2 = _mm_load_ps(w.c2);
  const __m128 g = _mm_add_ps(r0, _mm_mul_ps(sl, x0));
  const __m128 A = _mm_sub_ps(_mm_mul_ps(c2, dot4(ex, ey, ez, ex, ey, ez)),
                              _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(sl, sl), da), da));
  const __m128 B =
      _mm_sub_ps(_mm_mul_ps(c2, dot4(px, py, pz, ex, ey, ez)), _mm_mul_ps(_mm_mul_ps(sl, da), g));
  const __m128 C = _mm_sub_ps(_mm_mul_ps(c2, dot4(px, py, pz, px, py, pz)), _mm_mul_ps(g, g));
  // disc as lateralRoots() forms it: c^2 (|g dp - s dx qp|^2 - c^2 |qp x dp|^2).
  const __m128 sdx = _mm_mul_ps(sl, da);
  const __m128 wx = _mm_sub_ps(_mm_mul_ps(g, ex), _mm_mul_ps(sdx, px)),
               wy = _mm_sub_ps(_mm_mul_ps(g, ey), _mm_mul_ps(sdx, py)),
               wz = _mm_sub_ps(_mm_mul_ps(g, ez), _mm_mul_ps(sdx, pz));
  const __m128 kx = _mm_sub_ps(_mm_mul_ps(py, ez), _mm_mul_ps(ey, pz)),
               ky = _mm_sub_ps(_mm_mul_ps(pz, ex), _mm_mul_ps(ez, px)),
               kz = _mm_sub_ps(_mm_mul_ps(px, ey), _mm_mul_ps(ex, py));
  const __m128 disc = _mm_mul_ps(
      c2, _mm_sub_ps(dot4(wx, wy, wz, wx, wy, wz), _mm_mul_ps(c2, dot4(kx, ky, kz, kx, ky, kz))));
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  const __m128 sign = _mm_castsi128_ps(_mm_set1_epi32(int(0x80000000u)));
  const __m128 real = _mm_cmpge_ps(disc, zero);
  const __m128 sq = _mm_sqrt_ps(_mm_max_ps(disc, zero));
  const __m128 q = _mm_xor_ps(_mm_add_ps(B, _mm_or_ps(sq, _mm_and_ps(B, sign))), sign);
  const __m128 has0 = _mm_and_ps(real, _mm_cmpneq_ps(A, zero));
  const __m128 has1 = _mm_and_ps(real, _mm_cmpneq_ps(q, zero));
  const __m128 l0 = _mm_div_ps(q, _mm_or_ps(_mm_and_ps(has0, A), _mm_andnot_ps(has0, one)));
  const __m128 l1 = _mm_div_ps(C, _mm_or_ps(_mm_and_ps(has1, q), _mm_andnot_ps(has1, one)));
  const __m128 bandLo = _mm_load_ps(w.bandLo), bandHi = _mm_load_ps(w.bandHi);
  const __m128 x0l = _mm_add_ps(x0, _mm_mul_ps(l0, da)), x1l = _mm_add_ps(x0, _mm_mul_ps(l1, da));
  // r0 + s x at each root: on the round cone's nappe when >= 0 (lateralRoots()).
  const __m128 g0 = _mm_add_ps(r0, _mm_mul_ps(sl, x0l)), g1 = _mm_add_ps(r0, _mm_mul_ps(sl, x1l));
  const __m128 in0 = _mm_and_ps(_mm_and_ps(has0, _mm_cmpge_ps(g0, zero)),
                                _mm_and_ps(_mm_cmpge_ps(x0l, bandLo), _mm_cmple_ps(x0l, bandHi)));
  const __m128 in1 = _mm_and_ps(_mm_and_ps(has1, _mm_cmpge_ps(g1, zero)),
                                _mm_and_ps(_mm_cmpge_ps(x1l, bandLo), _mm_cmple_ps(x1l, bandHi)));
  const __m128 negEps = _mm_xor_ps(eps, sign);
  const __m128 crossesK = _mm_or_ps(_mm_and_ps(has0, _mm_cmpge_ps(g0, negEps)),
                                    _mm_and_ps(has1, _mm_cmpge_ps(g1, negEps)));
  // No cap crossing counts where both lateral ones do (but both at a zero-radius apex: see
  // coneCrossings()), or where the line misses K.
  const __m128 offApex = _mm_or_ps(_mm_cmpgt_ps(g0, eps), _mm_cmpgt_ps(g1, eps));
  const __m128 skipCaps =
      _mm_or_ps(_mm_and_ps(_mm_and_ps(in0, in1), offApex),
                _mm_andnot_ps(crossesK, _mm_or_ps(_mm_cmplt_ps(g, zero), _mm_cmpgt_ps(C, zero))));
  alignas(16) float t[6][4];
  _mm_store_ps(t[0], orInf(in0, l0));
  _mm_store_ps(t[1], orInf(in1, l1));
  // The caps: both roots of each end sphere, kept on its side of the band.
  auto caps = [&](__m128 cx, __m128 cy, __m128 cz, __m128 r, __m128 side, bool start, float* out0,
                  float* out1) {
    const __m128 wx = _mm_sub_ps(ox, cx), wy = _mm_sub_ps(oy, cy), wz = _mm_sub_ps(oz, cz);
    const __m128 b = dot4(wx, wy, wz, dx, dy, dz);
    const __m128 vx = _mm_sub_ps(wx, _mm_mul_ps(b, dx)), vy = _mm_sub_ps(wy, _mm_mul_ps(b, dy)),
                 vz = _mm_sub_ps(wz, _mm_mul_ps(b, dz));
    const __m128 h = _mm_sub_ps(_mm_mul_ps(r, r), dot4(vx, vy, vz, vx, vy, vz));
    const __m128 meets = _mm_andnot_ps(skipCaps, _mm_cmpge_ps(h, zero));
    const __m128 root = _mm_sqrt_ps(_mm_max_ps(h, zero)), nb = _mm_xor_ps(b, sign);
    const __m128 t0 = _mm_sub_ps(nb, root), t1 = _mm_add_ps(nb, root);
    const __m128 a0 = _mm_add_ps(x0, _mm_mul_ps(t0, da)), a1 = _mm_add_ps(x0, _mm_mul_ps(t1, da));
    const __m128 k0 = start ? _mm_cmple_ps(a0, side) : _mm_cmpge_ps(a0, side);
    const __m128 k1 = start ? _mm_cmple_ps(a1, side) : _mm_cmpge_ps(a1, side);
    _mm_store_ps(out0, orInf(_mm_and_ps(meets, k0), t0));
    _mm_store_ps(out1, orInf(_mm_and_ps(meets, k1), t1));
  };
  caps(_mm_load_ps(w.cx), _mm_load_ps(w.cy), _mm_load_ps(w.cz), r0, _mm_load_ps(w.capLo), true,
       t[2], t[3]);
  caps(_mm_load_ps(w.c1x), _mm_load_ps(w.c1y), _mm_load_ps(w.c1z), _mm_load_ps(w.r1),
       _mm_load_ps(w.capHi), false, t[4], t[5]);
  // The earliest, and of equal ones the first in coneCrossings()'s order (cone by cone; lateral,
  // start cap, end cap): the lowest lane holding the minimum, then the first of its six.
  __m128 m = _mm_min_ps(_mm_min_ps(_mm_load_ps(t[0]), _mm_load_ps(t[1])),
                        _mm_min_ps(_mm_min_ps(_mm_load_ps(t[2]), _mm_load_ps(t[3])),
                                   _mm_min_ps(_mm_load_ps(t[4]), _mm_load_ps(t[5]))));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  const float best = _mm_cvtss_f32(m);
  if (!(best < x.lo)) return;
  int mask[6], lanes = 0;
  for (int j = 0; j < 6; ++j)
    lanes |= mask[j] = _mm_movemask_ps(_mm_cmpeq_ps(_mm_load_ps(t[j]), m));
  const int lane = __builtin_ctz(unsigned(lanes) & 7u);
  static constexpr uint8_t kPieces[6] = {kLateral, kLateral, kCap0, kCap0, kCap1, kCap1};
  int j = 0;
  while (!(mask[j] >> lane & 1)) ++j;
  x.lo = best, x.loPiece = uint8_t(kPieces[j] + lane);
#else
  (void)w;
  for (uint8_t i = 0; i < 3; ++i) coneCrossings(prim.cones[i], i, o, d, x);
#endif
  (void)prim;
}

// Crossing of the line with a tangent triangle (Moeller and Trumbore 1997), with a small
// barycentric tolerance so that a ray through the seam between a triangle and an edge cone is
// seen by at least one of them. Moeller-Trumbore divides by det, the sine of the angle between
// the ray and the plane: for a ray within about 1e-4 rad of the plane (one grazing along a flat
// face) its barycentrics lose every digit and can accept a point far off the triangle. There the
// crossing is taken with the plane n . x = n . a instead and kept only when that point itself lies
// in the triangle, so whatever t rounding gives, the point reported is on the face.
// Its edges e1 = b - a and e2 = c - a come precomputed (WedgeRay) or from the overload below.
inline void triangleCrossing(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 e1, glm::vec3 e2,
                             glm::vec3 n, glm::vec3 o, glm::vec3 d, uint8_t piece, Crossings& out) {
  constexpr float kTol = 1e-6f;
  const float nd = glm::dot(n, d);  // n is the triangle's unit normal (its tangent plane's)
  if (std::abs(nd) < 1e-4f) {
    if (std::abs(nd) < 1e-12f) return;  // in or parallel to the plane: the edge cones see it
    const float t = glm::dot(n, a - o) / nd;
    const glm::vec3 x = o + t * d, cn = glm::cross(e1, e2);  // |cn| = twice the area
    const float tol = -kTol * glm::dot(cn, cn);
    if (glm::dot(cn, glm::cross(e1, x - a)) < tol || glm::dot(cn, glm::cross(c - b, x - b)) < tol ||
        glm::dot(cn, glm::cross(a - c, x - c)) < tol)
      return;
    out.add(t, piece);
    return;
  }
  const glm::vec3 pv = glm::cross(d, e2);
  const float det = glm::dot(e1, pv);
  if (std::abs(det) < 1e-30f) return;  // a degenerate (zero-area) triangle
  const float inv = 1.0f / det;
  const glm::vec3 tv = o - a;
  const float u = glm::dot(tv, pv) * inv;
  if (u < -kTol || u > 1.0f + kTol) return;
  const glm::vec3 qv = glm::cross(tv, e1);
  const float v = glm::dot(d, qv) * inv;
  if (v < -kTol || u + v > 1.0f + kTol) return;
  out.add(glm::dot(e2, qv) * inv, piece);
}

inline void triangleCrossing(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 n, glm::vec3 o,
                             glm::vec3 d, uint8_t piece, Crossings& out) {
  triangleCrossing(a, b, c, b - a, c - a, n, o, d, piece, out);
}

// The crossings of one primitive with the line o + t d (o already moved near the primitive).
// With @p entryFrom finite, the caller needs only an entry at t >= entryFrom (a first hit from
// outside): when a wedge's entering tangent triangle gives one, the exit is left unsolved (set
// to the entry). The entry is the same either way.
inline Crossings primitiveCrossings(const Primitive& prim, glm::vec3 o, glm::vec3 d,
                                    float entryFrom = kInf, const WedgeRay* cones = nullptr) {
  Crossings x;
  float t0, t1;
  switch (prim.kind) {
    case PrimitiveKind::Sphere:
      if (sphereRoots(prim.corners[0].center, prim.corners[0].radius, o, d, t0, t1))
        x.add(t0, kBall), x.add(t1, kBall);
      return x;
    case PrimitiveKind::RoundCone:
      coneCrossings(prim.cones[0], 0, o, d, x);
      return x;
    case PrimitiveKind::Wedge:
      break;
  }
  if (prim.hasTangentPlanes) {
    // The wedge lies between its two tangent planes: a line that misses that dihedral region
    // misses the wedge (two dot products per plane).
    const glm::vec3 q = o - prim.corners[0].center;
    float lo = -kInf, hi = kInf;
    for (const glm::vec3* n : {&prim.nPlus, &prim.nMinus}) {
      const float a = glm::dot(*n, q) - prim.corners[0].radius, b = glm::dot(*n, d);
      if (b > 0.0f)
        hi = std::min(hi, -a / b);
      else if (b < 0.0f)
        lo = std::max(lo, -a / b);
      else if (a > 0.0f)
        return x;
    }
    if (lo > hi + 1e-5f * prim.boundingSphere.radius) return x;
    // A line crosses a convex body's boundary twice: where it crosses a tangent triangle against
    // the triangle's outward normal (n+ or n-), that is the entry; along it, the exit. Entering
    // triangles first, so that a first hit from outside can stop at one.
    const bool plusEnters = glm::dot(prim.nPlus, d) < 0.0f;
    const bool minusEnters = glm::dot(prim.nMinus, d) < 0.0f;
    Crossings enter, leave;
    for (int k = 0; k < 2; ++k) {
      // k = 0: the minus triangle when only it enters; else the plus one (then the other).
      const bool plus = (k == 0) != (minusEnters && !plusEnters);
      const glm::vec3& n = plus ? prim.nPlus : prim.nMinus;
      const bool enters = plus ? plusEnters : minusEnters;
      if (cones) {  // the same corners and edges, precomputed
        const int f = plus ? 0 : 1;
        const glm::vec3* v = cones->tangentCorners[f];
        triangleCrossing(v[0], v[1], v[2], cones->tangentEdges[f][0], cones->tangentEdges[f][1], n,
                         o, d, plus ? kPlus : kMinus, enters ? enter : leave);
      } else {
        triangleCrossing(prim.corners[0].center + prim.corners[0].radius * n,
                         prim.corners[1].center + prim.corners[1].radius * n,
                         prim.corners[2].center + prim.corners[2].radius * n, n, o, d,
                         plus ? kPlus : kMinus, enters ? enter : leave);
      }
      if (k == 0 && enters && enter.any() && enter.lo >= entryFrom) {
        enter.hi = enter.lo, enter.hiPiece = enter.loPiece;
        return enter;
      }
    }
    // An entry and an exit on the tangent triangles: the edge cones need no test.
    if (enter.any() && leave.any() && enter.lo < leave.hi) {
      x.add(enter.lo, enter.loPiece), x.add(leave.hi, leave.hiPiece);
      return x;
    }
    // A first hit from outside needs only the entry, the full path's x.lo below: an entering
    // triangle's crossing where one is crossed, else the earliest edge-cone crossing (four-wide),
    // lowered to a leaving triangle's crossing as the full path lowers it. An entry before
    // entryFrom (the origin may be inside the wedge) takes the full path.
    if (cones && entryFrom < kInf) {
      Crossings e;
      if (enter.any()) {
        e.lo = enter.lo, e.loPiece = enter.loPiece;
      } else {
        coneEntries(prim, *cones, o, d, e);
        if (leave.any()) e.lo = std::min(e.lo, leave.hi);
      }
      if (e.lo == kInf) return x;  // no crossing at all: a miss
      if (e.lo >= entryFrom) {
        e.hi = e.lo, e.hiPiece = e.loPiece;
        return e;
      }
    }
    if (enter.any() || leave.any()) {
      for (uint8_t i = 0; i < 3; ++i) coneCrossings(prim.cones[i], i, o, d, x);
      // A triangle crossed decides its end (the cones' crossings near the seam may differ from
      // it by rounding).
      if (enter.any()) x.lo = enter.lo, x.loPiece = enter.loPiece, x.hi = std::max(x.hi, x.lo);
      if (leave.any()) x.hi = leave.hi, x.hiPiece = leave.hiPiece, x.lo = std::min(x.lo, x.hi);
      return x;
    }
  }
  for (uint8_t i = 0; i < 3; ++i) coneCrossings(prim.cones[i], i, o, d, x);
  return x;
}

// Outward unit normal of @p prim at boundary point @p p on piece @p piece.
glm::vec3 pieceNormal(const Primitive& prim, uint8_t piece, glm::vec3 p) {
  glm::vec3 n(0.0f);
  if (piece == kPlus) return prim.nPlus;
  if (piece == kMinus) return prim.nMinus;
  if (piece == kBall) {
    n = p - prim.corners[0].center;
  } else {
    const RoundConeData& k = prim.cones[piece % 3];
    if (piece < kCap1 || k.length == 0.0f) {
      n = p - k.c0;
    } else if (piece < kLateral) {
      n = p - (k.c0 + k.length * k.axis);
    } else {
      // Lateral: -s along the axis, sqrt(1 - s^2) radially; exact even where p - c(t) is small.
      const glm::vec3 q = p - k.c0;
      const glm::vec3 v = q - glm::dot(q, k.axis) * k.axis;
      const float y = glm::length(v), s = k.dr * k.invLength;
      if (y > 0.0f) return -s * k.axis + std::sqrt(std::max(0.0f, 1.0f - s * s)) * (v / y);
    }
  }
  const float len = glm::length(n);
  if (len > 0.0f) return n / len;
  return closest(prim, p).normal;  // a zero-radius cap: no direction from its centre
}

// An interval with the pieces of its ends (the public RayInterval carries only parameters).
struct Span {
  float enter, exit;
  uint8_t enterPiece, exitPiece;
};

// Where the line meets a primitive's bounding sphere: the shift that moves the origin next to the
// sphere's centre (the precision step above) and the sphere's interval [shift - half, shift +
// half], a conservative bound of the primitive's. False when the line misses the sphere.
struct SphereBound {
  float shift, half;
};

// @p offset, when given, receives the moved origin relative to the centre.
inline bool boundingInterval(const Primitive& prim, glm::vec3 o, glm::vec3 d, SphereBound& out,
                             glm::vec3* offset = nullptr) {
  const Sphere& bs = prim.boundingSphere;
  const float shift = glm::dot(bs.center - o, d);
  const glm::vec3 off = o + shift * d - bs.center;
  const float h = bs.radius * bs.radius - glm::dot(off, off);
  if (h < 0.0f) return false;
  out = {shift, std::sqrt(h)};
  if (offset) *offset = off;
  return true;
}

// The exact interval once the bounding sphere is known to be met: the crossings from the origin
// moved by @p shift.
// With @p cones (the primitive's WedgeRay, when used) an entry-only test of a wedge solves its edge
// cones four-wide.
inline bool exactInterval(const Primitive& prim, glm::vec3 o, glm::vec3 d, float shift, Span& out,
                          bool entryOnly = false, const WedgeRay* cones = nullptr) {
  Crossings x = primitiveCrossings(prim, o + shift * d, d, entryOnly ? -shift : kInf, cones);
  if (!x.any()) return false;
  out = {x.lo + shift, x.hi + shift, x.loPiece, x.hiPiece};
  return true;
}

// intersectLine() without the normalisation check: bounding-sphere rejection, then the
// crossings from an origin moved next to the primitive.
inline bool lineInterval(const Primitive& prim, glm::vec3 o, glm::vec3 d, Span& out) {
  SphereBound b;
  return boundingInterval(prim, o, d, b) && exactInterval(prim, o, d, b.shift, out);
}

// A ray prepared for traversal: unit direction, its reciprocal (zero components replaced by a
// huge value of the same sign, so the slab test needs no special case and makes no NaN), and for
// each axis which box corner is met first (offsets into the six floats of an Aabb).
struct PreparedRay {
  glm::vec3 o, d, inv;
  float maxT;
  int nearX, nearY, nearZ;
  // Per axis, the byte offsets in a WideNode of its lanes' near and far box bounds (a row of lo
  // or of hi): picked once per ray, so the node test does not branch on the signs.
  size_t wideNear[3], wideFar[3];
  bool valid;
#if defined(__SSE2__)
  __m128 o4, inv4;  // (o, 0) and (inv, 1): the four-wide slab test's operands
#endif
};

PreparedRay prepare(const Ray& ray) {
  // Written without branches on the ray's values (selects, not ifs): each ray goes its own way
  // through the tree later, and a mispredicted branch here costs as much as a box test.
  PreparedRay r;  // one object returned (no copy); when not valid, nothing else is read
  const float len = glm::length(ray.direction);
  r.valid = (int(len > 0.0f) & int(std::isfinite(len)) & int(!(ray.maxDistance < 0.0f)) &
             int(std::isfinite(ray.origin.x + ray.origin.y + ray.origin.z))) != 0;
  if (!r.valid) return r;
  r.o = ray.origin;
  r.maxT = ray.maxDistance;
  // A zero direction component divides as +-1e-30 (no division by zero, no NaN in the slab test).
  unsigned negative = 0;  // bit a: the direction's component a is negative
#if defined(__SSE2__)
  // The same divisions as the scalar form below, four lanes at once (lane 3 is 0 / len = 0).
  const __m128 d4 = _mm_div_ps(_mm_setr_ps(ray.direction.x, ray.direction.y, ray.direction.z, 0.0f),
                               _mm_set1_ps(len));
  const __m128 sign = _mm_set1_ps(-0.0f), tiny = _mm_set1_ps(1e-30f);
  const __m128 usable = _mm_cmpgt_ps(_mm_andnot_ps(sign, d4), tiny);
  const __m128 divisor = _mm_or_ps(_mm_and_ps(usable, d4),
                                   _mm_andnot_ps(usable, _mm_or_ps(_mm_and_ps(sign, d4), tiny)));
  __m128 inv4 = _mm_div_ps(_mm_set1_ps(1.0f), divisor);
  negative = unsigned(_mm_movemask_ps(inv4)) & 7u;
  alignas(16) float dv[4], iv[4];
  _mm_store_ps(dv, d4);
  inv4 = _mm_shuffle_ps(inv4, _mm_unpackhi_ps(inv4, _mm_set1_ps(1.0f)), _MM_SHUFFLE(3, 0, 1, 0));
  _mm_store_ps(iv, inv4);
  r.d = {dv[0], dv[1], dv[2]};
  r.inv = {iv[0], iv[1], iv[2]};
  r.o4 = _mm_setr_ps(r.o.x, r.o.y, r.o.z, 0.0f);
  r.inv4 = inv4;  // (inv, 1)
#else
  r.d = ray.direction / len;
  for (int i = 0; i < 3; ++i) {
    const float di = std::abs(r.d[i]) > 1e-30f ? r.d[i] : std::copysign(1e-30f, r.d[i]);
    r.inv[i] = 1.0f / di;
    negative |= unsigned(r.inv[i] < 0.0f) << i;
  }
#endif
  r.nearX = 3 * int(negative & 1u);
  r.nearY = 1 + 3 * int((negative >> 1) & 1u);
  r.nearZ = 2 + 3 * int((negative >> 2) & 1u);
  constexpr size_t kRow = sizeof(WideNode::lo[0]);
  constexpr size_t kLoToHi = offsetof(WideNode, hi) - offsetof(WideNode, lo);
  for (int a = 0; a < 3; ++a) {
    const size_t lo = offsetof(WideNode, lo) + kRow * size_t(a);
    const size_t flip = (negative >> a) & 1u;
    r.wideNear[a] = lo + flip * kLoToHi;
    r.wideFar[a] = lo + (1 - flip) * kLoToHi;
  }
  return r;
}

// Slab test (Kay and Kajiya 1986; the sign-selected corners of Williams et al. 2005): the ray's
// entry into @p b if it meets it within [0, tmax], else infinity.
inline float slab(const Aabb& b, const PreparedRay& r, float tmax) {
  static_assert(sizeof(Aabb) == 6 * sizeof(float));
  const float* f = &b.min.x;
#if defined(__SSE2__)
  // The three axes at once: min and max of the two crossings per axis give the near and far
  // ones whatever the direction's signs (the same values as the sign-selected scalar form).
  // Lane 3 holds no axis: it is set to the segment [0, tmax], which the reduction then applies.
  const __m128 lo = _mm_loadu_ps(f);                     // min.x min.y min.z max.x
  const __m128 hi = _mm_shuffle_ps(_mm_loadu_ps(f + 2),  // min.z max.x max.y max.z
                                   _mm_loadu_ps(f + 2), _MM_SHUFFLE(0, 3, 2, 1));
  const __m128 t0 = _mm_mul_ps(_mm_sub_ps(lo, r.o4), r.inv4);
  const __m128 t1 = _mm_mul_ps(_mm_sub_ps(hi, r.o4), r.inv4);
  const __m128 axes = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
  __m128 tn = _mm_and_ps(_mm_min_ps(t0, t1), axes);  // lane 3: 0
  __m128 tf = _mm_or_ps(_mm_and_ps(_mm_max_ps(t0, t1), axes),
                        _mm_andnot_ps(axes, _mm_set1_ps(tmax)));  // lane 3: tmax
  tn = _mm_max_ps(tn, _mm_shuffle_ps(tn, tn, _MM_SHUFFLE(1, 0, 3, 2)));
  tn = _mm_max_ps(tn, _mm_shuffle_ps(tn, tn, _MM_SHUFFLE(2, 3, 0, 1)));
  tf = _mm_min_ps(tf, _mm_shuffle_ps(tf, tf, _MM_SHUFFLE(1, 0, 3, 2)));
  tf = _mm_min_ps(tf, _mm_shuffle_ps(tf, tf, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_comile_ss(tn, tf) ? _mm_cvtss_f32(tn) : kInf;
#else
  const float tnx = (f[r.nearX] - r.o.x) * r.inv.x, tfx = (f[3 - r.nearX] - r.o.x) * r.inv.x;
  const float tny = (f[r.nearY] - r.o.y) * r.inv.y, tfy = (f[5 - r.nearY] - r.o.y) * r.inv.y;
  const float tnz = (f[r.nearZ] - r.o.z) * r.inv.z, tfz = (f[7 - r.nearZ] - r.o.z) * r.inv.z;
  const float tn = std::max(std::max(tnx, tny), std::max(tnz, 0.0f));
  const float tf = std::min(std::min(tfx, tfy), std::min(tfz, tmax));
  return tn <= tf ? tn : kInf;
#endif
}

RayHit makeHit(const Primitive& prim, uint32_t index, const PreparedRay& r, float t, uint8_t piece,
               bool exit) {
  RayHit h;
  h.distance = t;
  h.point = r.o + t * r.d;
  h.normal = pieceNormal(prim, piece, h.point);
  h.primitive = index;
  h.exit = exit;
  return h;
}

// Calls visit(item) for every primitive whose box the ray meets within [0, maxT] (any order).
template <class Visit>
void forEachAlong(const Shape& shape, const PreparedRay& r, Visit&& visit) {
  const Bvh& bvh = shape.bvh();
  const auto& nodes = bvh.nodes();
  if (nodes.empty()) return;
  uint32_t stack[Bvh::kMaxDepth];
  int top = 0;
  uint32_t node = 0;
  for (;;) {
    const Bvh::Node& n = nodes[node];
    if (slab(n.box, r, r.maxT) < kInf) {
      if (n.leaf()) {
        for (uint32_t k = n.offset, end = n.offset + n.count; k < end; ++k)
          if (slab(bvh.itemBoxes()[k], r, r.maxT) < kInf) visit(bvh.items()[k]);
      } else {
        stack[top++] = n.offset;
        node = node + 1;
        continue;
      }
    }
    if (top == 0) return;
    node = stack[--top];
  }
}

struct Stretch {
  Span iv;
  uint32_t prim;
};

// Every primitive interval along the ray that reaches [0, maxT], sorted by entry.
void gatherIntervals(const Shape& shape, const PreparedRay& r, std::vector<Stretch>& pieces) {
  forEachAlong(shape, r, [&](uint32_t i) {
    Span iv;
    if (lineInterval(shape.primitives()[i], r.o, r.d, iv) && iv.exit >= 0.0f && iv.enter <= r.maxT)
      pieces.push_back({iv, i});
  });
  std::sort(pieces.begin(), pieces.end(), [](const Stretch& a, const Stretch& b) {
    return a.iv.enter < b.iv.enter || (a.iv.enter == b.iv.enter && a.prim < b.prim);
  });
}

// The union's exit for an origin inside it: chain the intervals that overlap from t = 0 on.
std::optional<RayHit> exitFromInside(const Shape& shape, const PreparedRay& r) {
  std::vector<Stretch> pieces;
  gatherIntervals(shape, r, pieces);
  float cur = 0.0f;
  uint32_t prim = kNoPrimitive;
  uint8_t piece = 0;
  for (const Stretch& p : pieces) {
    if (p.iv.enter > cur) break;
    if (p.iv.exit >= cur) cur = p.iv.exit, prim = p.prim, piece = p.iv.exitPiece;
  }
  if (prim == kNoPrimitive || cur > r.maxT) return std::nullopt;
  return makeHit(shape.primitives()[prim], prim, r, cur, piece, true);
}

#if SPHEREMESH_RAY_AVX
// entryBound()'s half-space clipping, all eight lanes at once: per lane the SSE2 form's operations
// (no FMA contraction), so the same lo and hi. False when the line misses some half-space.
__attribute__((target("avx"))) bool clipAvx(const RayBound& rb, glm::vec3 q, glm::vec3 d, float& lo,
                                            float& hi) {
  const __m256 nx = _mm256_loadu_ps(rb.nx), ny = _mm256_loadu_ps(rb.ny),
               nz = _mm256_loadu_ps(rb.nz);
  const __m256 a =
      _mm256_sub_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, _mm256_set1_ps(q.x)),
                                                _mm256_mul_ps(ny, _mm256_set1_ps(q.y))),
                                  _mm256_mul_ps(nz, _mm256_set1_ps(q.z))),
                    _mm256_loadu_ps(rb.w));
  const __m256 b = _mm256_add_ps(
      _mm256_add_ps(_mm256_mul_ps(nx, _mm256_set1_ps(d.x)), _mm256_mul_ps(ny, _mm256_set1_ps(d.y))),
      _mm256_mul_ps(nz, _mm256_set1_ps(d.z)));
  const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 zero = _mm256_setzero_ps();
  const __m256 parallel =
      _mm256_cmp_ps(_mm256_and_ps(b, absMask), _mm256_set1_ps(1e-20f), _CMP_LT_OQ);
  const __m256 outside = _mm256_and_ps(parallel, _mm256_cmp_ps(a, zero, _CMP_GT_OQ));
  if (_mm256_movemask_ps(outside)) return false;
  // Masks by and/or (blendv invites GCC to split the lanes into branches).
  const __m256 safe =
      _mm256_or_ps(_mm256_and_ps(parallel, _mm256_set1_ps(1.0f)), _mm256_andnot_ps(parallel, b));
  const __m256 t = _mm256_div_ps(_mm256_sub_ps(zero, a), safe);
  const __m256 enters = _mm256_andnot_ps(parallel, _mm256_cmp_ps(b, zero, _CMP_LT_OQ));
  const __m256 leaves = _mm256_andnot_ps(parallel, _mm256_cmp_ps(b, zero, _CMP_GT_OQ));
  const __m256 lo8 = _mm256_set1_ps(lo), hi8 = _mm256_set1_ps(hi);
  __m256 vlo = _mm256_or_ps(_mm256_and_ps(enters, t), _mm256_andnot_ps(enters, lo8));
  __m256 vhi = _mm256_or_ps(_mm256_and_ps(leaves, t), _mm256_andnot_ps(leaves, hi8));
  vlo = _mm256_max_ps(vlo, lo8);
  vhi = _mm256_min_ps(vhi, hi8);
  __m128 l4 = _mm_max_ps(_mm256_castps256_ps128(vlo), _mm256_extractf128_ps(vlo, 1));
  __m128 h4 = _mm_min_ps(_mm256_castps256_ps128(vhi), _mm256_extractf128_ps(vhi, 1));
  l4 = _mm_max_ps(l4, _mm_shuffle_ps(l4, l4, _MM_SHUFFLE(1, 0, 3, 2)));
  l4 = _mm_max_ps(l4, _mm_shuffle_ps(l4, l4, _MM_SHUFFLE(2, 3, 0, 1)));
  h4 = _mm_min_ps(h4, _mm_shuffle_ps(h4, h4, _MM_SHUFFLE(1, 0, 3, 2)));
  h4 = _mm_min_ps(h4, _mm_shuffle_ps(h4, h4, _MM_SHUFFLE(2, 3, 0, 1)));
  lo = _mm_cvtss_f32(l4);
  hi = _mm_cvtss_f32(h4);
  return true;
}
#endif

// Conservative bound of a primitive's interval along the ray: its bounding sphere's (which also
// gives the precision shift), cut by its box entry @p tbox and its supporting half-spaces. False
// when the ray cannot meet the primitive at t >= 0, or only after @p limit; else @p bound is at
// most its entry.
inline bool entryBound(const Primitive& prim, const RayBound& rb, const PreparedRay& r, float tbox,
                       float limit, float& shift, float& bound) {
  SphereBound sb;
  glm::vec3 q;  // the origin moved next to the bounding sphere's centre, relative to it
  if (!boundingInterval(prim, r.o, r.d, sb, &q) || sb.shift + sb.half < 0.0f ||
      std::max(tbox, sb.shift - sb.half) > limit)
    return false;
  shift = sb.shift;
  float lo = -sb.half, hi = sb.half;  // relative to shift
  const float localLimit = limit - shift;
  // Per plane a = n . q - w (> 0: q outside) and b = n . d; the line leaves the half-space at
  // -a / b when b > 0 and enters it there when b < 0. |b| tiny: parallel to the plane (the
  // quotient could overflow), and then inside or out as a says. Without branches: the signs of b
  // follow no pattern a predictor could learn.
  if (rb.count > 0) {
#if SPHEREMESH_RAY_AVX
    if (kCpuHasAvx) {
      if (!clipAvx(rb, q, r.d, lo, hi)) return false;
    } else
#endif
    {
#if defined(__SSE2__)
      const __m128 qx = _mm_set1_ps(q.x), qy = _mm_set1_ps(q.y), qz = _mm_set1_ps(q.z);
      const __m128 dx = _mm_set1_ps(r.d.x), dy = _mm_set1_ps(r.d.y), dz = _mm_set1_ps(r.d.z);
      const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
      const __m128 tiny = _mm_set1_ps(1e-20f), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
      __m128 vlo = _mm_set1_ps(lo), vhi = _mm_set1_ps(hi), outside = zero;
      for (uint32_t g = 0; g < rb.count; g += 4) {
        const __m128 nx = _mm_load_ps(rb.nx + g), ny = _mm_load_ps(rb.ny + g),
                     nz = _mm_load_ps(rb.nz + g);
        const __m128 a = _mm_sub_ps(
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, qx), _mm_mul_ps(ny, qy)), _mm_mul_ps(nz, qz)),
            _mm_load_ps(rb.w + g));
        const __m128 b =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, dx), _mm_mul_ps(ny, dy)), _mm_mul_ps(nz, dz));
        const __m128 parallel = _mm_cmplt_ps(_mm_and_ps(b, absMask), tiny);
        outside = _mm_or_ps(outside, _mm_and_ps(parallel, _mm_cmpgt_ps(a, zero)));
        const __m128 safe = _mm_or_ps(_mm_and_ps(parallel, one), _mm_andnot_ps(parallel, b));
        const __m128 t = _mm_div_ps(_mm_sub_ps(zero, a), safe);
        const __m128 enters = _mm_andnot_ps(parallel, _mm_cmplt_ps(b, zero));
        const __m128 leaves = _mm_andnot_ps(parallel, _mm_cmpgt_ps(b, zero));
        vlo = _mm_max_ps(vlo, _mm_or_ps(_mm_and_ps(enters, t), _mm_andnot_ps(enters, vlo)));
        vhi = _mm_min_ps(vhi, _mm_or_ps(_mm_and_ps(leaves, t), _mm_andnot_ps(leaves, vhi)));
      }
      vlo = _mm_max_ps(vlo, _mm_shuffle_ps(vlo, vlo, _MM_SHUFFLE(1, 0, 3, 2)));
      vlo = _mm_max_ps(vlo, _mm_shuffle_ps(vlo, vlo, _MM_SHUFFLE(2, 3, 0, 1)));
      vhi = _mm_min_ps(vhi, _mm_shuffle_ps(vhi, vhi, _MM_SHUFFLE(1, 0, 3, 2)));
      vhi = _mm_min_ps(vhi, _mm_shuffle_ps(vhi, vhi, _MM_SHUFFLE(2, 3, 0, 1)));
      lo = _mm_cvtss_f32(vlo);
      hi = _mm_cvtss_f32(vhi);
      if (_mm_movemask_ps(outside)) return false;
#else
      for (uint32_t i = 0; i < rb.count; ++i) {
        const float a = rb.nx[i] * q.x + rb.ny[i] * q.y + rb.nz[i] * q.z - rb.w[i];
        const float b = rb.nx[i] * r.d.x + rb.ny[i] * r.d.y + rb.nz[i] * r.d.z;
        if (std::abs(b) < 1e-20f) {
          if (a > 0.0f) return false;
          continue;
        }
        const float t = -a / b;
        if (b > 0.0f)
          hi = std::min(hi, t);
        else
          lo = std::max(lo, t);
      }
#endif
    }
  }
  if (lo > localLimit) return false;
  // The half-spaces' offsets are grown, so rounding cannot make a grazing ray miss them; the box
  // entry is compared with the same slack as the tangent-plane cull.
  lo = std::max(lo + shift, tbox);
  if (lo > hi + shift + 1e-5f * prim.boundingSphere.radius || hi + shift < 0.0f) return false;
  bound = lo;
  return true;
}

// A primitive waiting for its exact test in firstEntry(): a lower bound of its entry (the later of
// its box's and its bounding sphere's) and the bounding sphere's shift.
struct Candidate {
  float bound;
  float shift;
  uint32_t item;
};

// Closest-hit state of firstEntry(): exact tests are deferred and run in order of the candidates'
// entry bounds, so a primitive whose bound lies past the best entry found is never tested exactly
// (on overlapping sphere-meshes most are).
struct FirstEntry {
  static constexpr int kPending = 32;
  const std::vector<Primitive>& prims;
  const std::vector<WedgeRay>& wedges;
  const PreparedRay& r;
  float best;
  const float tol;   // the shape's boundaryTolerance()
  float cut = kInf;  // cutoff()
  uint32_t winner = kNoPrimitive;
  uint8_t piece = 0;
  bool inside = false;
  int head = 0, count = 0;      // pending[head, count) is waiting, sorted by (bound, item)
  Candidate pending[kPending];  // left uninitialised: only [head, count) is read

  FirstEntry(const Shape& shape, const PreparedRay& ray)
      : prims(shape.primitives()),
        wedges(shape.wedgeRays()),
        r(ray),
        best(ray.maxT),
        tol(shape.boundaryTolerance()) {
    setBest(ray.maxT);
  }

  // What a lower bound must exceed to rule a candidate out: best plus a few ulps of it and of
  // the shape. The bounds are rounded too (a far origin's sphere entry can come out an ulp past
  // the exact entry), and a candidate that ties with best must still be tested, so that ties
  // go to the lower primitive index whichever traversal and order found them.
  // (Past 1e30 no bound is finer than that: infinity, which also keeps FLT_MAX from overflowing.)
  float cutoff() const { return cut; }
  // Sets best and the cutoff that follows from it (read far more often than best changes).
  void setBest(float t) {
    best = t;
    cut = t < 1e30f ? t + (1e-6f * t + tol) : kInf;
  }

  // The four-wide edge cones of primitive @p i, when it has them.
  const WedgeRay* conesOf(uint32_t i) const { return wedges[i].used ? &wedges[i] : nullptr; }

  // True while some candidate waits.
  bool waiting() const { return head < count; }

  // Adds a candidate in order (false when there is no room: flush first).
  bool push(const Candidate& c) {
    if (count == kPending) {
      if (head == 0) return false;
      std::copy(pending + head, pending + count, pending);
      count -= head, head = 0;
    }
    int j = count++;
    for (; j > head && (pending[j - 1].bound > c.bound ||
                        (pending[j - 1].bound == c.bound && pending[j - 1].item > c.item));
         --j)
      pending[j] = pending[j - 1];
    pending[j] = c;
    return true;
  }

  // Exact tests of the waiting candidates whose bound is at most @p limit, nearest bound first;
  // the others keep waiting (all are dropped once the next is past best). Stops with inside set
  // when some primitive holds the origin.
  void flush(float limit) {
    for (; head < count; ++head) {
      const Candidate& c = pending[head];
      if (c.bound > cutoff()) {
        head = count = 0;
        return;
      }
      if (c.bound > limit) return;
      Span iv;
      if (!exactInterval(prims[c.item], r.o, r.d, c.shift, iv, true, conesOf(c.item)) ||
          iv.exit < 0.0f)
        continue;
      if (iv.enter < 0.0f) {
        inside = true;
        return;
      }
      // Ties go to the lower primitive index, so the answer does not depend on the visit order.
      if (iv.enter < best || (iv.enter == best && c.item < winner)) {
        setBest(iv.enter);
        piece = iv.enterPiece;
        winner = c.item;
      }
    }
    head = count = 0;
  }

  // The walk's answer: the waiting candidates tested, then the winner (kNoPrimitive when the
  // origin is inside or nothing was hit) with its entry in @p bestOut and piece in @p pieceOut.
  uint32_t finish(float& bestOut, uint8_t& pieceOut, bool& insideOut) {
    if (!inside && waiting()) flush(kInf);
    insideOut = inside;
    if (inside) return kNoPrimitive;
    bestOut = best;
    pieceOut = piece;
    return winner;
  }

  // One primitive whose box the ray enters at @p tbox: clipped by its half-spaces, then waiting
  // for its exact test (closest hit), or tested at once (@p any: the first hit found wins, in
  // winner). True to stop the walk: inside, or a hit found with @p any.
  bool consider(const std::vector<RayBound>& bounds, uint32_t item, float tbox, bool any) {
    float shift, bound;
    if (!entryBound(prims[item], bounds[item], r, tbox, cutoff(), shift, bound)) return false;
    if (any) {
      Span iv;
      if (!exactInterval(prims[item], r.o, r.d, shift, iv, true, conesOf(item)) || iv.exit < 0.0f ||
          iv.enter > best)
        return false;
      if (iv.enter < 0.0f) {
        inside = true;
        return true;
      }
      setBest(iv.enter);
      piece = iv.enterPiece;
      winner = item;
      return true;
    }
    if (!push({bound, shift, item})) {
      flush(kInf);
      if (inside) return true;
      push({bound, shift, item});
    }
    return false;
  }
};

// Front-to-back traversal for the first entry; sets @p inside (and stops) when some primitive
// holds the origin. With @p any, stops at the first entry found.
uint32_t firstEntry(const Shape& shape, const PreparedRay& r, bool any, float& best, uint8_t& piece,
                    bool& inside) {
  const Bvh& bvh = shape.bvh();
  const auto& nodes = bvh.nodes();
  FirstEntry fe(shape, r);
  if (nodes.empty()) return fe.finish(best, piece, inside);
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[Bvh::kMaxDepth];
  int top = 0;
  uint32_t node = 0;
  float tnode = slab(nodes[0].box, r, fe.cutoff());
  for (;;) {
    // Candidates met before this node's box may settle the answer without opening it.
    if (fe.waiting() && tnode <= fe.cutoff()) {
      fe.flush(tnode);
      if (fe.inside) break;
    }
    if (tnode <= fe.cutoff()) {
      const Bvh::Node& n = nodes[node];
      if (n.leaf()) {
        bool stop = false;
        for (uint32_t k = n.offset, end = n.offset + n.count; k < end && !stop; ++k) {
          const float tbox = slab(bvh.itemBoxes()[k], r, fe.cutoff());
          if (tbox <= fe.cutoff()) stop = fe.consider(shape.rayBounds(), bvh.items()[k], tbox, any);
        }
        if (stop) break;
      } else {
        uint32_t a = node + 1, b = n.offset;
        float ta = slab(nodes[a].box, r, fe.cutoff()), tb = slab(nodes[b].box, r, fe.cutoff());
        if (tb < ta) std::swap(a, b), std::swap(ta, tb);
        if (tb <= fe.cutoff()) stack[top++] = {b, tb};
        node = a;
        tnode = ta;
        continue;
      }
    }
    if (top == 0) break;
    --top;
    node = stack[top].node;
    tnode = stack[top].t;
  }
  return fe.finish(best, piece, inside);
}

// The ray's entries into the boxes of @p n's children within [0, tmax]: the lanes it meets (a bit
// mask) and their entries in @p tn. Per lane the same operations as slab(), so the same values.
#if SPHEREMESH_RAY_AVX
// "avx" only: no FMA contraction, so the values are those of the SSE2 and scalar forms.
__attribute__((target("avx"))) unsigned wideSlabAvx(const WideNode& n, const PreparedRay& r,
                                                    float tmax, float* tn) {
  __m256 near = _mm256_setzero_ps(), far = _mm256_set1_ps(tmax);
  const char* base = reinterpret_cast<const char*>(&n);
  for (int a = 0; a < 3; ++a) {
    const __m256 o = _mm256_set1_ps(r.o[a]), inv = _mm256_set1_ps(r.inv[a]);
    const float* nearRow = reinterpret_cast<const float*>(base + r.wideNear[a]);
    const float* farRow = reinterpret_cast<const float*>(base + r.wideFar[a]);
    const __m256 t0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(nearRow), o), inv);
    const __m256 t1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(farRow), o), inv);
    near = _mm256_max_ps(near, t0);
    far = _mm256_min_ps(far, t1);
  }
  _mm256_store_ps(tn, near);
  return unsigned(_mm256_movemask_ps(_mm256_cmp_ps(near, far, _CMP_LE_OQ)));
}
#endif

template <bool kAvx = false>
unsigned wideSlab(const WideNode& n, const PreparedRay& r, float tmax, float* tn) {
#if SPHEREMESH_RAY_AVX
  if (kAvx || kCpuHasAvx) return wideSlabAvx(n, r, tmax, tn);
#endif
  unsigned mask = 0;
#if defined(__SSE2__)
  for (int h = 0; h < 8; h += 4) {
    __m128 near = _mm_setzero_ps(), far = _mm_set1_ps(tmax);
    for (int a = 0; a < 3; ++a) {
      const bool flip = r.inv[a] < 0.0f;
      const __m128 o = _mm_set1_ps(r.o[a]), inv = _mm_set1_ps(r.inv[a]);
      near = _mm_max_ps(
          near, _mm_mul_ps(_mm_sub_ps(_mm_load_ps((flip ? n.hi[a] : n.lo[a]) + h), o), inv));
      far = _mm_min_ps(far,
                       _mm_mul_ps(_mm_sub_ps(_mm_load_ps((flip ? n.lo[a] : n.hi[a]) + h), o), inv));
    }
    _mm_store_ps(tn + h, near);
    mask |= unsigned(_mm_movemask_ps(_mm_cmple_ps(near, far))) << h;
  }
#else
  for (int l = 0; l < 8; ++l) {
    float near = 0.0f, far = tmax;
    for (int a = 0; a < 3; ++a) {
      const bool flip = r.inv[a] < 0.0f;
      near = std::max(near, ((flip ? n.hi[a] : n.lo[a])[l] - r.o[a]) * r.inv[a]);
      far = std::min(far, ((flip ? n.lo[a] : n.hi[a])[l] - r.o[a]) * r.inv[a]);
    }
    tn[l] = near;
    if (near <= far) mask |= 1u << l;
  }
#endif
  return mask;
}

// firstEntry() over the eight-wide BVH: each node's children are tested at once; primitives met go
// to FirstEntry (deferred exact tests, nearest bound first), child nodes are visited nearest entry
// first. Same candidates, same bounds and the same tie rule as the binary walk, so the same answer.
uint32_t firstEntryWide(const Shape& shape, const PreparedRay& r, bool any, float& best,
                        uint8_t& piece, bool& inside) {
  const std::vector<WideNode>& wide = shape.wideNodes();
  FirstEntry fe(shape, r);
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[7 * Bvh::kMaxDepth];  // a wide node is at least one binary level below its parent
  int top = 0;
  uint32_t node = 0;
  float tnode = slab(shape.bvh().nodes()[0].box, r, fe.cutoff());
  for (;;) {
    if (fe.waiting() && tnode <= fe.cutoff()) {
      fe.flush(tnode);
      if (fe.inside) break;
    }
    if (tnode <= fe.cutoff()) {
      const WideNode& n = wide[node];
      alignas(32) float tn[8];
      unsigned mask = wideSlab(n, r, fe.cutoff(), tn) & ((1u << n.count) - 1u);
      Entry next[8];
      int count = 0;
      bool stop = false;
      for (; mask && !stop; mask &= mask - 1) {
        const unsigned lane = unsigned(__builtin_ctz(mask));
        const uint32_t child = n.child[lane];
        if (child & kWidePrimitive) {
          if (tn[lane] <= fe.cutoff())
            stop = fe.consider(shape.rayBounds(), child & ~kWidePrimitive, tn[lane], any);
          continue;
        }
        int j = count++;  // insertion by entry, nearest first
        for (; j > 0 && next[j - 1].t > tn[lane]; --j) next[j] = next[j - 1];
        next[j] = {child, tn[lane]};
      }
      if (stop) break;
      if (count > 0) {
        for (int i = count - 1; i >= 1; --i) stack[top++] = next[i];
        node = next[0].node;
        tnode = next[0].t;
        continue;
      }
    }
    if (top == 0) break;
    --top;
    node = stack[top].node;
    tnode = stack[top].t;
  }
  return fe.finish(best, piece, inside);
}

// The first entry by whichever traversal the shape was compiled for.
inline uint32_t findFirstEntry(const Shape& shape, const PreparedRay& r, bool any, float& best,
                               uint8_t& piece, bool& inside) {
  return shape.wideNodes().empty() ? firstEntry(shape, r, any, best, piece, inside)
                                   : firstEntryWide(shape, r, any, best, piece, inside);
}

// ---- first hits over the boundary pieces (Shape::rayPieces()) --------------------------------
//
// For an origin outside the shape's bounds, hence outside the solid, every crossing of a boundary
// piece at t >= 0 is a point of the solid and the entry point lies on some piece, so the entry is
// the earliest such crossing: no primitive's interval is needed, and a corner sphere or an edge
// cone that several primitives share is solved once (on the builder's proxies most of a ray's
// exact tests were the same cones again, from the wedges around an edge). Each piece is solved
// from the origin moved next to its primitive's bounding sphere, as exactInterval() moves it, so
// every crossing has the value the per-primitive test computes for it; only which one is taken
// near a seam can differ (by rounding).

// Whether @p o lies outside @p box by more than @p margin on some axis.
inline bool outsideBox(const Aabb& box, glm::vec3 o, float margin) {
  // Bitwise ors: one branch, not six that depend on the ray's direction.
  return (o.x < box.min.x - margin) | (o.y < box.min.y - margin) | (o.z < box.min.z - margin) |
         (o.x > box.max.x + margin) | (o.y > box.max.y + margin) | (o.z > box.max.z + margin);
}

// Where the ray enters the solid through piece @p pc (of kind @p kind) at t >= 0, or infinity.
// From an origin outside the solid (the piece walk's rays) the first hit is an entry into some
// primitive, so a crossing where the ray leaves the piece's primitive (the later root of a
// sphere, the exit root of a cone, a face whose outward normal faces along the ray) can never
// be it and is not solved.
template <RayPieceKind kind>
inline float pieceCrossing(const RayPiece& pc, const PreparedRay& r) {
  // The origin moved next to the primitive's bounding sphere centre, as exactInterval()'s callers
  // move it, so the crossings are theirs. (No bounding-sphere cull: the piece's box, already met,
  // is much tighter, and behind the origin it is not met.)
  const float shift = glm::dot(pc.anchor - r.o, r.d);
  const glm::vec3 o = r.o + shift * r.d;
  float t = kInf;
  if constexpr (kind == RayPieceKind::Sphere) {
    float t1;
    if (!sphereRoots(pc.a, pc.r, o, r.d, t, t1)) t = kInf;
  } else if constexpr (kind == RayPieceKind::Lateral) {
    t = lateralEntry(pc.a, pc.u, pc.r, pc.s, pc.c2, pc.bandLo, pc.bandHi, o, r.d);
  } else {
    if (glm::dot(pc.n, r.d) < 0.0f) {
      Crossings x;
      triangleCrossing(pc.a, pc.u, pc.v, pc.n, o, r.d, 0, x);
      if (x.any()) t = x.lo;
    }
  }
  return t + shift >= 0.0f ? t + shift : kInf;
}

// Outward unit normal at boundary point @p p of piece @p pc.
glm::vec3 pieceHitNormal(const Primitive& prim, const RayPiece& pc, glm::vec3 p) {
  switch (pc.kind) {
    case RayPieceKind::Sphere: {
      const glm::vec3 n = p - prim.corners[pc.index].center;
      const float len = glm::length(n);
      return len > 0.0f ? n / len : closest(prim, p).normal;
    }
    case RayPieceKind::Lateral:
      return pieceNormal(prim, uint8_t(kLateral + pc.index), p);
    case RayPieceKind::Face:
      return pc.index == 0 ? prim.nPlus : prim.nMinus;
  }
  return closest(prim, p).normal;
}

// The earliest piece crossing within [0, maxT] (with @p any, the first found): the piece, or
// kNoPrimitive, with its parameter in @p best. The walk is firstEntryWide()'s over the pieces'
// eight-wide BVH, each piece solved as soon as its box is met; of equal crossings both solved, the
// piece of the lower primitive, then the lower piece, wins (a box whose rounded entry lies just
// past an equal crossing is not opened, so a tie can still depend on the visit order).
template <bool kAvx>
inline uint32_t piecesFirstHitImpl(const Shape& shape, const PreparedRay& r, bool any,
                                   float& best) {
  const std::vector<WideNode>& wide = shape.pieceNodes();
  const std::vector<RayPiece>& pieces = shape.rayPieces();
  uint32_t winner = kNoPrimitive;
  best = r.maxT;
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[7 * Bvh::kMaxDepth];
  int top = 0;
  uint32_t node = 0;
  float tnode = 0.0f;
  for (;;) {
    if (tnode <= best) {
      const WideNode& n = wide[node];
      alignas(32) float tn[8];
      const unsigned mask = wideSlab<kAvx>(n, r, best, tn) & ((1u << n.count) - 1u);
      // The pieces met, kind by kind (no branch on a lane's kind), each solved when its box is
      // met and that box's entry is not past the best; then the child nodes, nearest first.
      bool done = false;
      auto solve = [&]<RayPieceKind kind>(unsigned lanes) {
        for (lanes = done ? 0u : lanes; lanes; lanes &= lanes - 1) {
          const unsigned lane = unsigned(__builtin_ctz(lanes));
          if (tn[lane] > best) continue;
          const uint32_t k = n.child[lane] & ~kWidePrimitive;
          const RayPiece& pc = pieces[k];
          const float t = pieceCrossing<kind>(pc, r);
          if (t == kInf || t > best) continue;  // a miss, or past the best (maxT may be infinite)
          if (t == best && winner != kNoPrimitive &&
              (pieces[winner].primitive < pc.primitive ||
               (pieces[winner].primitive == pc.primitive && winner < k)))
            continue;
          best = t;
          winner = k;
          if (any) {
            done = true;
            return;
          }
        }
      };
      solve.template operator()<RayPieceKind::Sphere>(mask & n.kinds[0]);
      solve.template operator()<RayPieceKind::Lateral>(mask & n.kinds[1]);
      solve.template operator()<RayPieceKind::Face>(mask & n.kinds[2]);
      if (done) return winner;
      Entry next[8];
      int count = 0;
      for (unsigned m = mask & ~unsigned(n.kinds[0] | n.kinds[1] | n.kinds[2]); m; m &= m - 1) {
        const unsigned lane = unsigned(__builtin_ctz(m));
        int j = count++;  // insertion by entry, nearest first
        for (; j > 0 && next[j - 1].t > tn[lane]; --j) next[j] = next[j - 1];
        next[j] = {n.child[lane], tn[lane]};
      }
      if (count > 0) {
        for (int i = count - 1; i >= 1; --i) stack[top++] = next[i];
        node = next[0].node;
        tnode = next[0].t;
        continue;
      }
    }
    if (top == 0) break;
    --top;
    node = stack[top].node;
    tnode = stack[top].t;
  }
  return winner;
}

#if SPHEREMESH_RAY_AVX
// The piece walk compiled for AVX (VEX encodings, no FMA, so the same values), with the node test
// inlined: chosen once per ray where the CPU has AVX.
__attribute__((target("avx"), flatten)) uint32_t piecesFirstHitAvx(const Shape& shape,
                                                                   const PreparedRay& r, bool any,
                                                                   float& best) {
  return piecesFirstHitImpl<true>(shape, r, any, best);
}
#endif

uint32_t piecesFirstHit(const Shape& shape, const PreparedRay& r, bool any, float& best) {
#if SPHEREMESH_RAY_AVX
  if (kCpuHasAvx) return piecesFirstHitAvx(shape, r, any, best);
#endif
  return piecesFirstHitImpl<false>(shape, r, any, best);
}

// Whether the ray takes the piece walk: the shape has pieces and the origin is outside its bounds
// (by a boundary tolerance, so that rounding cannot put it inside the solid).
inline bool usesPieces(const Shape& shape, const PreparedRay& r) {
  return !shape.pieceNodes().empty() && outsideBox(shape.bounds(), r.o, shape.boundaryTolerance());
}

std::optional<RayHit> castPrepared(const Shape& shape, const PreparedRay& r) {
  if (!r.valid) return std::nullopt;
  if (usesPieces(shape, r)) {
    float t;
    const uint32_t k = piecesFirstHit(shape, r, false, t);
    if (k == kNoPrimitive) return std::nullopt;
    const RayPiece& pc = shape.rayPieces()[k];
    const Primitive& prim = shape.primitives()[pc.primitive];
    RayHit h;
    h.distance = t;
    h.point = r.o + t * r.d;
    h.normal = pieceHitNormal(prim, pc, h.point);
    h.primitive = pc.primitive;
    h.exit = false;
    return h;
  }
  float best;
  uint8_t piece = 0;
  bool inside;
  uint32_t winner = findFirstEntry(shape, r, false, best, piece, inside);
  if (inside) return exitFromInside(shape, r);
  if (winner == kNoPrimitive) return std::nullopt;
  return makeHit(shape.primitives()[winner], winner, r, best, piece, false);
}

bool anyPrepared(const Shape& shape, const PreparedRay& r) {
  if (!r.valid) return false;
  if (usesPieces(shape, r)) {
    float t;
    return piecesFirstHit(shape, r, true, t) != kNoPrimitive;
  }
  float best;
  uint8_t piece = 0;
  bool inside;
  uint32_t winner = findFirstEntry(shape, r, true, best, piece, inside);
  return inside || winner != kNoPrimitive;
}

}  // namespace

std::optional<RayInterval> intersectLine(const Primitive& prim, glm::vec3 origin,
                                         glm::vec3 unitDir) {
  assert(std::abs(glm::dot(unitDir, unitDir) - 1.0f) < 1e-4f);
  Span iv;
  if (!lineInterval(prim, origin, unitDir, iv)) return std::nullopt;
  return RayInterval{iv.enter, iv.exit};
}

std::optional<RayHit> raycast(const Primitive& prim, const Ray& ray) {
  PreparedRay r = prepare(ray);
  if (!r.valid) return std::nullopt;
  Span iv;
  if (!lineInterval(prim, r.o, r.d, iv) || iv.exit < 0.0f || iv.enter > r.maxT) return std::nullopt;
  if (iv.enter >= 0.0f) return makeHit(prim, 0, r, iv.enter, iv.enterPiece, false);
  if (iv.exit > r.maxT) return std::nullopt;
  return makeHit(prim, 0, r, iv.exit, iv.exitPiece, true);
}

std::optional<RayHit> raycast(const Shape& shape, const Ray& ray) {
  return castPrepared(shape, prepare(ray));
}

bool raycastAny(const Shape& shape, const Ray& ray) {
  return anyPrepared(shape, prepare(ray));
}

size_t raycastAll(const Shape& shape, const Ray& ray, std::vector<RayHit>& out) {
  PreparedRay r = prepare(ray);
  if (!r.valid) return 0;
  std::vector<Stretch> pieces;
  gatherIntervals(shape, r, pieces);
  const size_t before = out.size();
  const auto& prims = shape.primitives();
  size_t i = 0;
  while (i < pieces.size()) {
    // One connected run of overlapping intervals is one stretch of solid.
    const Stretch& start = pieces[i];
    const Stretch* end = &start;
    for (++i; i < pieces.size() && pieces[i].iv.enter <= end->iv.exit; ++i)
      if (pieces[i].iv.exit > end->iv.exit) end = &pieces[i];
    const float enter = start.iv.enter, exit = end->iv.exit;
    if (enter >= 0.0f && enter <= r.maxT)
      out.push_back(makeHit(prims[start.prim], start.prim, r, enter, start.iv.enterPiece, false));
    if (exit >= 0.0f && exit <= r.maxT)
      out.push_back(makeHit(prims[end->prim], end->prim, r, exit, end->iv.exitPiece, true));
  }
  return out.size() - before;
}

void raycast(const Shape& shape, std::span<const Ray> rays, std::span<RayHit> hits) {
  assert(rays.size() == hits.size());
  const size_t n = std::min(rays.size(), hits.size());
  for (size_t i = 0; i < n; ++i) {
    std::optional<RayHit> h = castPrepared(shape, prepare(rays[i]));
    hits[i] = h ? *h : RayHit{};
  }
}

void raycastAny(const Shape& shape, std::span<const Ray> rays, std::span<uint8_t> occluded) {
  assert(rays.size() == occluded.size());
  const size_t n = std::min(rays.size(), occluded.size());
  for (size_t i = 0; i < n; ++i) occluded[i] = anyPrepared(shape, prepare(rays[i])) ? 1 : 0;
}

}  // namespace spheremesh
