#pragma once
/// @file primitive.h
/// Exact geometry of the three sphere-mesh primitives: sphere, round cone (segment) and wedge
/// (triangle), each the convex hull of its corner spheres. Constants are precomputed once by the
/// make*() functions; queries are float and allocation-free. Formulas: DESIGN.md, "Exact
/// geometry" (round cone after Quilez's round-cone distance; wedge after Thiery et al. 2013 and
/// libigl's SphereMeshWedge).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/bvh.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh {

/// What a primitive is.
enum class PrimitiveKind : uint8_t {
  Sphere,     ///< One corner: a ball.
  RoundCone,  ///< Two corners: a round cone (tapered capsule).
  Wedge,      ///< Three corners: a wedge (sphere-swept triangle).
};

/// Precomputed constants of a round cone (c0, r0)-(c1, r1) with |r1 - r0| < L (DESIGN.md).
struct RoundConeData {
  glm::vec3 c0{0.0f};      ///< Centre of corner 0.
  float r0 = 0.0f;         ///< Radius of corner 0.
  glm::vec3 axis{0.0f};    ///< u = (c1 - c0) / L.
  float length = 0.0f;     ///< L = |c1 - c0| (> |dr|).
  float invLength = 0.0f;  ///< 1 / L.
  float dr = 0.0f;         ///< r1 - r0.
  float slope = 0.0f;      ///< Tangent-slope factor dr / sqrt(L^2 - dr^2).
  glm::vec3 perp{0.0f};    ///< A fixed unit vector perpendicular to the axis: the radial
                           ///< direction used for points on the axis, where it is undefined.
                           ///< A cone of length 0 (a wedge edge reduced to a sphere) is the
                           ///< sphere (c0, r0).
};

/// A sphere-mesh primitive, ready for queries. Degenerate input is reduced at construction, so
/// `kind` and `corners` describe what is evaluated: a round cone whose end sphere contains the
/// other is a Sphere; a wedge with one corner sphere containing the rest is a Sphere, one with an
/// edge cone containing the third sphere is a RoundCone; a wedge with no tangent plane or with
/// collinear or coincident centres stays a Wedge with hasTangentPlanes == false and is evaluated
/// as the union of its three edge cones.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::Sphere;         ///< What is evaluated (after reduction).
  PrimitiveKind elementKind = PrimitiveKind::Sphere;  ///< What it was made from (make*()).
  uint8_t cornerCount = 1;                            ///< Corners of `kind`: 1, 2 or 3.
  bool hasTangentPlanes = false;    ///< Wedge: the two tangent planes exist (|n_par| < 1).
  std::array<Sphere, 3> corners{};  ///< The evaluated corner spheres (first cornerCount are used).

  /// Wedge edge cones (edges 01, 12, 20), for kind == Wedge; cones[0] is the cone of a
  /// RoundCone. An edge whose end sphere contains the other has length 0 and acts as that sphere.
  std::array<RoundConeData, 3> cones{};

  // Wedge with tangent planes (DESIGN.md): offsets from corners[0].
  glm::vec3 nPlus{0.0f};        ///< n+ = n_par + sqrt(1 - |n_par|^2) m (unit).
  glm::vec3 nMinus{0.0f};       ///< n- = n_par - sqrt(1 - |n_par|^2) m (unit).
  glm::vec3 planeNormal{0.0f};  ///< m: unit normal of the centre triangle (e1 x e2 direction).
  glm::vec3 dual1{0.0f};     ///< In-plane dual of e1 (dual1.e1 = 1, dual1.e2 = 0): barycentric w1.
  glm::vec3 dual2{0.0f};     ///< In-plane dual of e2: barycentric w2.
  float nParA = 0.0f;        ///< a of n_par = a e1 + b e2 (the Gram system solution).
  float nParB = 0.0f;        ///< b of n_par = a e1 + b e2.
  float invSinPlane = 0.0f;  ///< 1 / sqrt(1 - |n_par|^2), the oblique-projection scale.

  /// Bounding sphere (cheap lower bound: signedDistance >= |p - center| - radius).
  Sphere boundingSphere{};
};

/// Result of closest(): signed distance, closest boundary point and outward unit normal there.
struct ClosestPoint {
  float distance = 0.0f;               ///< Signed distance (negative inside).
  glm::vec3 point{0.0f};               ///< Closest point on the primitive's boundary.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Outward unit normal at point; p = point + distance *
                                       ///< normal. Deterministic where p - point vanishes.
};

/// The two tangent triangles of a wedge, corners c_i + r_i n+ and c_i + r_i n-.
struct TangentTriangles {
  std::array<glm::vec3, 3> plus;   ///< Triangle on the n+ plane (same corner order).
  std::array<glm::vec3, 3> minus;  ///< Triangle on the n- plane.
};

/// A sphere primitive.
Primitive makeSphere(const Sphere& s);
/// A round cone over two spheres (reduces to a sphere when one contains the other).
Primitive makeRoundCone(const Sphere& a, const Sphere& b);
/// A wedge over three spheres (reduces as described at Primitive).
Primitive makeWedge(const Sphere& a, const Sphere& b, const Sphere& c);

/// Exact signed distance from @p p to the primitive's solid (negative inside).
inline float signedDistance(const Primitive& prim, glm::vec3 p);
/// Signed distance, closest boundary point and outward normal for @p p.
ClosestPoint closest(const Primitive& prim, glm::vec3 p);
/// True when @p p is strictly inside (signed distance < 0).
bool contains(const Primitive& prim, glm::vec3 p);
/// Axis-aligned bounds (the hull of the corner spheres' boxes: tight for spheres and cones).
Aabb bounds(const Primitive& prim);
/// The evaluated corner spheres (cornerCount of them).
std::span<const Sphere> cornerSpheres(const Primitive& prim);
/// The tangent triangles of a wedge with tangent planes; nothing otherwise.
std::optional<TangentTriangles> tangentTriangles(const Primitive& prim);
/// Support point in direction @p dir (for GJK): the farthest point of the solid along @p dir,
/// argmax over corners of c_i . d + r_i |d| (DESIGN.md); a corner centre when @p dir is zero.
glm::vec3 support(const Primitive& prim, glm::vec3 dir);

/// Signed distance to a round cone given by its constants (also the edge cones of a wedge).
inline float signedDistance(const RoundConeData& cone, glm::vec3 p);
/// closest() for a round cone given by its constants.
ClosestPoint closest(const RoundConeData& cone, glm::vec3 p);

// ---- inline hot paths (distance queries are inlined into BVH traversals) ----------------------
// Forced inline: left to itself GCC calls them, and a glm::vec3 passed by value travels as x and y
// packed in one register; with the basic-block vectoriser off (CMakeLists.txt) each call packed
// them through the stack and stalled on the store, and the 64x64 cloth took 20% longer.
/// Forces a function inline (GCC, Clang and MSVC spellings).
#if defined(_MSC_VER)
#define SPHEREMESH_FORCE_INLINE __forceinline
#else
#define SPHEREMESH_FORCE_INLINE [[gnu::always_inline]] inline
#endif

namespace detail {

SPHEREMESH_FORCE_INLINE float coneDistance(const RoundConeData& k, glm::vec3 p) {
  glm::vec3 q = p - k.c0;
  float x = glm::dot(q, k.axis);
  glm::vec3 v = q - x * k.axis;  // radial part, computed directly to avoid |q|^2 - x^2 loss
  float y2 = glm::dot(v, v);
  float t = std::clamp((x + std::sqrt(y2) * k.slope) * k.invLength, 0.0f, 1.0f);
  float a = x - t * k.length;
  return std::sqrt(a * a + y2) - (k.r0 + t * k.dr);
}

// The oblique projection of p onto the centre plane along n (n+ above it, n- below), as
// barycentric weights (w0, w1, w2), and the tangent-plane distance n . (p - c0) - r0 that holds
// when all three are >= 0.
struct Projection {
  float w0, w1, w2;
  float planeDistance;
  const glm::vec3* normal;
  bool inside() const { return w0 >= 0.0f && w1 >= 0.0f && w2 >= 0.0f; }
};

SPHEREMESH_FORCE_INLINE Projection project(const Primitive& w, glm::vec3 p) {
  glm::vec3 q = p - w.corners[0].center;
  float h = glm::dot(w.planeNormal, q);
  const glm::vec3& n = h >= 0.0f ? w.nPlus : w.nMinus;
  float lambda = std::abs(h) * w.invSinPlane;
  float w1 = glm::dot(w.dual1, q) - lambda * w.nParA;
  float w2 = glm::dot(w.dual2, q) - lambda * w.nParB;
  return {1.0f - w1 - w2, w1, w2, glm::dot(n, q) - w.corners[0].radius, &n};
}

// With tangent planes, f extended to the whole plane of weights is convex with its minimiser at
// the projection; when that falls outside the triangle, the minimum over the triangle lies on an
// edge whose line separates it from the triangle (convexity: otherwise moving toward it from the
// minimum would enter the triangle and decrease f). So only the edges opposite negative weights
// need testing: w2 < 0 -> edge 01, w0 < 0 -> edge 12, w1 < 0 -> edge 20.
template <class Eval, class Less>
auto nearestEdge(const Primitive& w, const Projection* proj, Eval&& eval, Less&& less) {
  bool use[3] = {true, true, true};
  if (proj) use[0] = proj->w2 < 0.0f, use[1] = proj->w0 < 0.0f, use[2] = proj->w1 < 0.0f;
  int first = use[0] ? 0 : (use[1] ? 1 : 2);
  auto best = eval(w.cones[first]);
  for (int i = first + 1; i < 3; ++i)
    if (use[i]) {
      auto d = eval(w.cones[i]);
      if (less(d, best)) best = d;
    }
  return best;
}

}  // namespace detail

inline float signedDistance(const RoundConeData& cone, glm::vec3 p) {
  return detail::coneDistance(cone, p);
}

SPHEREMESH_FORCE_INLINE float signedDistance(const Primitive& prim, glm::vec3 p) {
  using namespace detail;
  switch (prim.kind) {
    case PrimitiveKind::Sphere:
      return glm::length(p - prim.corners[0].center) - prim.corners[0].radius;
    case PrimitiveKind::RoundCone:
      return coneDistance(prim.cones[0], p);
    case PrimitiveKind::Wedge:
      break;
  }
  auto eval = [p](const RoundConeData& k) { return coneDistance(k, p); };
  auto less = [](float a, float b) { return a < b; };
  if (!prim.hasTangentPlanes) return nearestEdge(prim, nullptr, eval, less);
  Projection proj = project(prim, p);
  if (proj.inside()) return proj.planeDistance;
  return nearestEdge(prim, &proj, eval, less);
}

}  // namespace spheremesh
