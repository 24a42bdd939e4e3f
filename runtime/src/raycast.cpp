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
//   same five pieces).
//
// Precision: before solving, the origin moves along the ray to the point nearest the primitive's
// bounding sphere centre, so the quadratics see coordinates of the primitive's size, not of the
// ray's length (far origins would otherwise cancel catastrophically in the constant terms).
//
// Shapes: the union's first entry is the smallest primitive entry; a primitive whose interval
// holds t = 0 means the origin is inside, and then the union's exit is found by merging the
// intervals of every primitive along the ray.

#include "spheremesh/raycast.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

namespace spheremesh {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Running min and max of boundary-crossing parameters.
struct Crossings {
  float lo = kInf;
  float hi = -kInf;
  void add(float t) {
    lo = std::min(lo, t);
    hi = std::max(hi, t);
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

// Crossings of the line o + t d with the boundary of one round cone (see the file comment).
inline void coneCrossings(const RoundConeData& k, glm::vec3 o, glm::vec3 d, Crossings& out) {
  float t0, t1;
  if (k.length == 0.0f) {  // an edge whose end sphere holds the other: that sphere
    if (sphereRoots(k.c0, k.r0, o, d, t0, t1)) out.add(t0), out.add(t1);
    return;
  }
  const float s = k.dr * k.invLength, c2 = 1.0f - s * s;
  const float r1 = k.r0 + k.dr;
  const glm::vec3 q0 = o - k.c0;
  const float x0 = glm::dot(q0, k.axis), dx = glm::dot(d, k.axis);
  const float lo = -s * k.r0, hi = k.length - s * r1;
  // Seam tolerance: a crossing this close to a tangent circle counts for both neighbouring
  // pieces, so rounding cannot drop a hit that falls exactly on the seam (the pieces meet
  // tangentially there, so the parameter error this admits is second order).
  const float eps = 1e-5f * (k.length + k.r0 + r1);
  if (sphereRoots(k.c0, k.r0, o, d, t0, t1)) {
    if (x0 + t0 * dx <= lo + eps) out.add(t0);
    if (x0 + t1 * dx <= lo + eps) out.add(t1);
  }
  if (sphereRoots(k.c0 + k.length * k.axis, r1, o, d, t0, t1)) {
    if (x0 + t0 * dx >= hi - eps) out.add(t0);
    if (x0 + t1 * dx >= hi - eps) out.add(t1);
  }
  // Lateral cone c^2 y^2 = (r0 + s x)^2 with y^2 = |qp + t dp|^2 (radial parts): A t^2 + 2 B t + C.
  const glm::vec3 qp = q0 - x0 * k.axis, dp = d - dx * k.axis;
  const float g = k.r0 + s * x0;
  const float A = c2 * glm::dot(dp, dp) - s * s * dx * dx;
  const float B = c2 * glm::dot(qp, dp) - s * dx * g;
  const float C = c2 * glm::dot(qp, qp) - g * g;
  const float disc = B * B - A * C;
  if (disc < 0.0f) return;
  // Stable roots (Numerical Recipes 5.6): q = -(B + sign(B) sqrt(disc)), t = q / A and C / q.
  const float q = -(B + std::copysign(std::sqrt(disc), B));
  auto lateral = [&](float t) {
    float x = x0 + t * dx;
    if (x >= lo - eps && x <= hi + eps) out.add(t);
  };
  if (A != 0.0f) lateral(q / A);
  if (q != 0.0f) lateral(C / q);
}

// Crossing of the line with a tangent triangle (Moeller and Trumbore 1997), with a small
// barycentric tolerance so that a ray through the seam between a triangle and an edge cone is
// seen by at least one of them.
inline void triangleCrossing(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 o, glm::vec3 d,
                             Crossings& out) {
  const glm::vec3 e1 = b - a, e2 = c - a;
  const glm::vec3 pv = glm::cross(d, e2);
  const float det = glm::dot(e1, pv);
  if (std::abs(det) < 1e-30f) return;  // parallel to the plane: the edge cones see it
  const float inv = 1.0f / det;
  const glm::vec3 tv = o - a;
  const float u = glm::dot(tv, pv) * inv;
  constexpr float kTol = 1e-6f;
  if (u < -kTol || u > 1.0f + kTol) return;
  const glm::vec3 qv = glm::cross(tv, e1);
  const float v = glm::dot(d, qv) * inv;
  if (v < -kTol || u + v > 1.0f + kTol) return;
  out.add(glm::dot(e2, qv) * inv);
}

// The crossings of one primitive with the line o + t d (o already moved near the primitive).
inline Crossings primitiveCrossings(const Primitive& prim, glm::vec3 o, glm::vec3 d) {
  Crossings x;
  float t0, t1;
  switch (prim.kind) {
    case PrimitiveKind::Sphere:
      if (sphereRoots(prim.corners[0].center, prim.corners[0].radius, o, d, t0, t1))
        x.add(t0), x.add(t1);
      return x;
    case PrimitiveKind::RoundCone:
      coneCrossings(prim.cones[0], o, d, x);
      return x;
    case PrimitiveKind::Wedge:
      break;
  }
  for (int i = 0; i < 3; ++i) coneCrossings(prim.cones[i], o, d, x);
  if (prim.hasTangentPlanes) {
    for (const glm::vec3* n : {&prim.nPlus, &prim.nMinus}) {
      triangleCrossing(prim.corners[0].center + prim.corners[0].radius * *n,
                       prim.corners[1].center + prim.corners[1].radius * *n,
                       prim.corners[2].center + prim.corners[2].radius * *n, o, d, x);
    }
  }
  return x;
}

// intersectLine() without the normalisation check: bounding-sphere rejection, then the
// crossings from an origin moved next to the primitive.
inline bool lineInterval(const Primitive& prim, glm::vec3 o, glm::vec3 d, RayInterval& out) {
  const Sphere& bs = prim.boundingSphere;
  const float shift = glm::dot(bs.center - o, d);
  const glm::vec3 near = o + shift * d;
  const glm::vec3 off = near - bs.center;
  if (glm::dot(off, off) > bs.radius * bs.radius) return false;
  Crossings x = primitiveCrossings(prim, near, d);
  if (!x.any()) return false;
  out = {x.lo + shift, x.hi + shift};
  return true;
}

// A ray prepared for traversal: unit direction and its reciprocal (zero components replaced by
// a huge value of the same sign so that the slab test needs no special case and makes no NaN).
struct PreparedRay {
  glm::vec3 o, d, inv;
  float maxT;
  bool valid;
};

PreparedRay prepare(const Ray& ray) {
  PreparedRay r{};
  const float len = glm::length(ray.direction);
  r.valid = len > 0.0f && std::isfinite(len) && !(ray.maxDistance < 0.0f) &&
            std::isfinite(ray.origin.x + ray.origin.y + ray.origin.z);
  if (!r.valid) return r;
  r.o = ray.origin;
  r.d = ray.direction / len;
  for (int i = 0; i < 3; ++i)
    r.inv[i] = std::abs(r.d[i]) > 1e-30f ? 1.0f / r.d[i] : std::copysign(1e30f, r.d[i]);
  r.maxT = ray.maxDistance;
  return r;
}

// Slab test (Kay and Kajiya 1986): the ray's entry into @p b if it meets it within [0, tmax],
// else infinity.
inline float slab(const Aabb& b, const PreparedRay& r, float tmax) {
  const glm::vec3 t1 = (b.min - r.o) * r.inv, t2 = (b.max - r.o) * r.inv;
  const float tn =
      std::max({std::min(t1.x, t2.x), std::min(t1.y, t2.y), std::min(t1.z, t2.z), 0.0f});
  const float tf =
      std::min({std::max(t1.x, t2.x), std::max(t1.y, t2.y), std::max(t1.z, t2.z), tmax});
  return tn <= tf ? tn : kInf;
}

RayHit makeHit(const Primitive& prim, uint32_t index, const PreparedRay& r, float t, bool exit) {
  RayHit h;
  h.distance = t;
  h.point = r.o + t * r.d;
  h.normal = closest(prim, h.point).normal;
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

struct Piece {
  RayInterval iv;
  uint32_t prim;
};

// Every primitive interval along the ray that reaches [0, maxT], sorted by entry.
void gatherIntervals(const Shape& shape, const PreparedRay& r, std::vector<Piece>& pieces) {
  forEachAlong(shape, r, [&](uint32_t i) {
    RayInterval iv;
    if (lineInterval(shape.primitives()[i], r.o, r.d, iv) && iv.exit >= 0.0f && iv.enter <= r.maxT)
      pieces.push_back({iv, i});
  });
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
    return a.iv.enter < b.iv.enter || (a.iv.enter == b.iv.enter && a.prim < b.prim);
  });
}

// The union's exit for an origin inside it: chain the intervals that overlap from t = 0 on.
std::optional<RayHit> exitFromInside(const Shape& shape, const PreparedRay& r) {
  std::vector<Piece> pieces;
  gatherIntervals(shape, r, pieces);
  float cur = 0.0f;
  uint32_t prim = kNoPrimitive;
  for (const Piece& p : pieces) {
    if (p.iv.enter > cur) break;
    if (p.iv.exit >= cur) cur = p.iv.exit, prim = p.prim;
  }
  if (prim == kNoPrimitive || cur > r.maxT) return std::nullopt;
  return makeHit(shape.primitives()[prim], prim, r, cur, true);
}

// Front-to-back traversal for the first entry; sets @p inside (and stops) when some primitive
// holds the origin. With @p any, stops at the first entry found.
uint32_t firstEntry(const Shape& shape, const PreparedRay& r, bool any, float& best, bool& inside) {
  const Bvh& bvh = shape.bvh();
  const auto& nodes = bvh.nodes();
  const auto& prims = shape.primitives();
  best = r.maxT;
  inside = false;
  uint32_t winner = kNoPrimitive;
  if (nodes.empty()) return winner;
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[Bvh::kMaxDepth];
  int top = 0;
  uint32_t node = 0;
  float tnode = slab(nodes[0].box, r, best);
  for (;;) {
    if (tnode <= best) {
      const Bvh::Node& n = nodes[node];
      if (n.leaf()) {
        for (uint32_t k = n.offset, end = n.offset + n.count; k < end; ++k) {
          if (!(slab(bvh.itemBoxes()[k], r, best) <= best)) continue;
          RayInterval iv;
          const uint32_t item = bvh.items()[k];
          if (!lineInterval(prims[item], r.o, r.d, iv) || iv.exit < 0.0f) continue;
          if (iv.enter < 0.0f) {
            inside = true;
            return kNoPrimitive;
          }
          if (iv.enter <= best) {
            best = iv.enter;
            winner = item;
            if (any) return winner;
          }
        }
      } else {
        uint32_t a = node + 1, b = n.offset;
        float ta = slab(nodes[a].box, r, best), tb = slab(nodes[b].box, r, best);
        if (tb < ta) std::swap(a, b), std::swap(ta, tb);
        if (tb <= best) stack[top++] = {b, tb};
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
  return winner;
}

std::optional<RayHit> castPrepared(const Shape& shape, const PreparedRay& r) {
  if (!r.valid) return std::nullopt;
  float best;
  bool inside;
  uint32_t winner = firstEntry(shape, r, false, best, inside);
  if (inside) return exitFromInside(shape, r);
  if (winner == kNoPrimitive) return std::nullopt;
  return makeHit(shape.primitives()[winner], winner, r, best, false);
}

bool anyPrepared(const Shape& shape, const PreparedRay& r) {
  if (!r.valid) return false;
  float best;
  bool inside;
  uint32_t winner = firstEntry(shape, r, true, best, inside);
  return inside || winner != kNoPrimitive;
}

}  // namespace

std::optional<RayInterval> intersectLine(const Primitive& prim, glm::vec3 origin,
                                         glm::vec3 unitDir) {
  assert(std::abs(glm::dot(unitDir, unitDir) - 1.0f) < 1e-4f);
  RayInterval iv;
  if (!lineInterval(prim, origin, unitDir, iv)) return std::nullopt;
  return iv;
}

std::optional<RayHit> raycast(const Primitive& prim, const Ray& ray) {
  PreparedRay r = prepare(ray);
  if (!r.valid) return std::nullopt;
  RayInterval iv;
  if (!lineInterval(prim, r.o, r.d, iv) || iv.exit < 0.0f || iv.enter > r.maxT) return std::nullopt;
  if (iv.enter >= 0.0f) return makeHit(prim, 0, r, iv.enter, false);
  if (iv.exit > r.maxT) return std::nullopt;
  return makeHit(prim, 0, r, iv.exit, true);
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
  std::vector<Piece> pieces;
  gatherIntervals(shape, r, pieces);
  const size_t before = out.size();
  const auto& prims = shape.primitives();
  size_t i = 0;
  while (i < pieces.size()) {
    // One connected run of overlapping intervals is one stretch of solid.
    float enter = pieces[i].iv.enter, exit = pieces[i].iv.exit;
    uint32_t first = pieces[i].prim, last = pieces[i].prim;
    for (++i; i < pieces.size() && pieces[i].iv.enter <= exit; ++i)
      if (pieces[i].iv.exit > exit) exit = pieces[i].iv.exit, last = pieces[i].prim;
    if (enter >= 0.0f && enter <= r.maxT)
      out.push_back(makeHit(prims[first], first, r, enter, false));
    if (exit >= 0.0f && exit <= r.maxT) out.push_back(makeHit(prims[last], last, r, exit, true));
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
