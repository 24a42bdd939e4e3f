// Exact sphere-mesh primitive geometry. Formulas: DESIGN.md, "Exact geometry".
//
// Round cone: f(t) = |p - c(t)| - r(t) is convex in t; its unconstrained minimiser is
// t = (x + y dr / sqrt(L^2 - dr^2)) / L (Quilez, "round cone" distance; the tangent point of the
// lateral surface), so clamping it to [0, 1] gives the exact distance. The shortcut
// t = clamp(x / L) is not the distance and is not used.
//
// Wedge: Thiery, Guy, Boubekeur 2013 and libigl's SphereMeshWedge. n_par solves the 2x2 Gram
// system; the tangent planes have normals n+- = n_par +- sqrt(1 - |n_par|^2) m. An interior
// minimiser w of f(w) = |p - c(w)| - r(w) over the centre triangle must have
// (p - c(w)) / |p - c(w)| = n+ or n-, so it exists exactly when the oblique projection of p along
// n (n+ above the centre plane, n- below) falls inside the triangle, and then f = n . (p - c0) -
// r0; otherwise the minimum is on the triangle's edges: the nearest of the three edge cones.
//
// Construction runs in double (the Gram system and the containment tests are ill-conditioned for
// thin input); queries run in float on the stored constants.

#include "spheremesh/primitive.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace spheremesh {
namespace {

using detail::coneDistance;
using detail::nearestEdge;
using detail::project;
using detail::Projection;

using dvec3 = glm::dvec3;

constexpr glm::vec3 kFallbackNormal{0.0f, 0.0f, 1.0f};

// A wedge whose tangent planes are this close to perpendicular to the centre plane
// (sqrt(1 - |n_par|^2) below this) has a facet thinner than float precision at its scale: it is
// evaluated as the union of its edge cones, which is what it converges to.
constexpr double kMinPlaneSine = 1e-6;
// Relative |e1 x e2|^2 / (|e1|^2 |e2|^2) below which the centres count as collinear.
constexpr double kCollinear = 1e-12;

dvec3 toD(glm::vec3 v) {
  return dvec3(v);
}

// True when sphere a contains sphere b (touching from inside counts).
bool sphereContains(const Sphere& a, const Sphere& b) {
  return glm::length(toD(b.center) - toD(a.center)) + double(b.radius) <= double(a.radius);
}

// A unit vector perpendicular to unit @p u, chosen deterministically from u alone.
dvec3 perpendicular(dvec3 u) {
  dvec3 other = std::abs(u.x) <= std::abs(u.y) && std::abs(u.x) <= std::abs(u.z) ? dvec3(1, 0, 0)
                : std::abs(u.y) <= std::abs(u.z)                                 ? dvec3(0, 1, 0)
                                                                                 : dvec3(0, 0, 1);
  return glm::normalize(glm::cross(u, other));
}

// Signed distance of a round cone in double (construction-time containment tests). Same
// formula as the float query; an end sphere containing the other acts as that sphere.
double coneDistanceD(const Sphere& a, const Sphere& b, dvec3 p) {
  dvec3 c0 = toD(a.center), d = toD(b.center) - c0;
  double r0 = a.radius, dr = double(b.radius) - r0, L = glm::length(d);
  if (std::abs(dr) >= L) {
    const Sphere& big = dr >= 0 ? b : a;
    return glm::length(p - toD(big.center)) - double(big.radius);
  }
  dvec3 u = d / L, q = p - c0;
  double x = glm::dot(q, u), y = glm::length(q - x * u);
  double t = std::clamp((x + y * dr / std::sqrt(L * L - dr * dr)) / L, 0.0, 1.0);
  return glm::length(p - (c0 + t * d)) - (r0 + t * dr);
}

// True when the round cone a-b contains sphere s (a convex set contains a ball iff the ball's
// centre is at least its radius deep).
bool coneContains(const Sphere& a, const Sphere& b, const Sphere& s) {
  return coneDistanceD(a, b, toD(s.center)) + double(s.radius) <= 0.0;
}

// Constants of the round cone a-b; an end sphere containing the other gives a length-0 cone
// that is that sphere. So does one that contains it but for a float's rounding: where the slope
// s = dr / L that the queries form in float rounds to 1, c^2 = 1 - s^2 is 0 and the lateral cone
// degenerates into a plane (the smaller sphere then pokes out of the larger by under 1e-7 L).
RoundConeData coneData(const Sphere& a, const Sphere& b) {
  RoundConeData k;
  dvec3 c0 = toD(a.center), d = toD(b.center) - c0;
  double L = glm::length(d), dr = double(b.radius) - double(a.radius);
  const float s = float(dr) * float(1.0 / L);  // as raycast.cpp forms it (L > 0 below)
  if (std::abs(dr) >= L || !(1.0f - s * s > 0.0f)) {
    const Sphere& big = dr >= 0 ? b : a;
    k.c0 = big.center;
    k.r0 = big.radius;
    k.perp = kFallbackNormal;
    return k;
  }
  dvec3 u = d / L;
  k.c0 = a.center;
  k.r0 = a.radius;
  k.axis = glm::vec3(u);
  k.length = float(L);
  k.invLength = float(1.0 / L);
  k.dr = float(dr);
  k.slope = float(dr / std::sqrt((L - dr) * (L + dr)));
  k.perp = glm::vec3(perpendicular(u));
  return k;
}

// Smallest sphere holding spheres a and b.
Sphere enclosing(const Sphere& a, const Sphere& b) {
  if (sphereContains(a, b)) return a;
  if (sphereContains(b, a)) return b;
  dvec3 c0 = toD(a.center), d = toD(b.center) - c0;
  double L = glm::length(d);
  double R = 0.5 * (L + double(a.radius) + double(b.radius));
  return {glm::vec3(c0 + (R - double(a.radius)) / L * d), float(R)};
}

// Inflates a bounding sphere by a few float ulps so that |p - c| - R stays a lower bound of the
// primitive's signed distance after rounding.
Sphere inflate(Sphere s) {
  float scale = std::max(
      {std::abs(s.center.x), std::abs(s.center.y), std::abs(s.center.z), s.radius, 1e-30f});
  s.radius += 4e-7f * scale;
  return s;
}

Primitive sphereFrom(const Sphere& s, PrimitiveKind element) {
  Primitive prim;
  prim.kind = PrimitiveKind::Sphere;
  prim.elementKind = element;
  prim.cornerCount = 1;
  prim.corners[0] = s;
  prim.boundingSphere = inflate(s);
  return prim;
}

Primitive coneFrom(const Sphere& a, const Sphere& b, PrimitiveKind element) {
  double L = glm::length(toD(b.center) - toD(a.center));
  double dr = double(b.radius) - double(a.radius);
  if (std::abs(dr) >= L) return sphereFrom(dr >= 0 ? b : a, element);
  Primitive prim;
  prim.kind = PrimitiveKind::RoundCone;
  prim.elementKind = element;
  prim.cornerCount = 2;
  prim.corners[0] = a;
  prim.corners[1] = b;
  prim.cones[0] = coneData(a, b);
  prim.boundingSphere = inflate(enclosing(a, b));
  return prim;
}

}  // namespace

Primitive makeSphere(const Sphere& s) {
  return sphereFrom(s, PrimitiveKind::Sphere);
}

Primitive makeRoundCone(const Sphere& a, const Sphere& b) {
  return coneFrom(a, b, PrimitiveKind::RoundCone);
}

Primitive makeWedge(const Sphere& a, const Sphere& b, const Sphere& c) {
  const std::array<Sphere, 3> s{a, b, c};
  // One corner sphere containing the other two: the hull is that sphere.
  for (int i = 0; i < 3; ++i)
    if (sphereContains(s[i], s[(i + 1) % 3]) && sphereContains(s[i], s[(i + 2) % 3]))
      return sphereFrom(s[i], PrimitiveKind::Wedge);
  // One edge cone containing the third sphere: the hull is that cone.
  for (int i = 0; i < 3; ++i)
    if (coneContains(s[i], s[(i + 1) % 3], s[(i + 2) % 3]))
      return coneFrom(s[i], s[(i + 1) % 3], PrimitiveKind::Wedge);

  Primitive prim;
  prim.kind = PrimitiveKind::Wedge;
  prim.elementKind = PrimitiveKind::Wedge;
  prim.cornerCount = 3;
  prim.corners = s;
  for (int i = 0; i < 3; ++i) prim.cones[i] = coneData(s[i], s[(i + 1) % 3]);
  {
    dvec3 centre = (toD(a.center) + toD(b.center) + toD(c.center)) / 3.0;
    double R = 0.0;
    for (const Sphere& x : s) R = std::max(R, glm::length(toD(x.center) - centre) + x.radius);
    prim.boundingSphere = inflate({glm::vec3(centre), float(R)});
  }

  dvec3 c0 = toD(a.center), e1 = toD(b.center) - c0, e2 = toD(c.center) - c0;
  dvec3 cr = glm::cross(e1, e2);
  double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
  double det = glm::dot(cr, cr);                     // = g11 g22 - g12^2, without the cancellation
  if (!(det > kCollinear * g11 * g22)) return prim;  // collinear or coincident centres
  double ra = a.radius, r01 = ra - double(b.radius), r02 = ra - double(c.radius);
  double pa = (g22 * r01 - g12 * r02) / det, pb = (g11 * r02 - g12 * r01) / det;
  dvec3 nPar = pa * e1 + pb * e2;
  double sin2 = 1.0 - glm::dot(nPar, nPar);
  if (!(sin2 > kMinPlaneSine * kMinPlaneSine)) return prim;  // no tangent plane
  double sine = std::sqrt(sin2);
  dvec3 m = cr / std::sqrt(det);
  prim.hasTangentPlanes = true;
  prim.nPlus = glm::vec3(glm::normalize(nPar + sine * m));
  prim.nMinus = glm::vec3(glm::normalize(nPar - sine * m));
  prim.planeNormal = glm::vec3(m);
  prim.dual1 = glm::vec3((g22 * e1 - g12 * e2) / det);
  prim.dual2 = glm::vec3((g11 * e2 - g12 * e1) / det);
  prim.nParA = float(pa);
  prim.nParB = float(pb);
  prim.invSinPlane = float(1.0 / sine);
  return prim;
}

ClosestPoint closest(const RoundConeData& k, glm::vec3 p) {
  glm::vec3 q = p - k.c0;
  float x = glm::dot(q, k.axis);
  glm::vec3 v = q - x * k.axis;
  float y2 = glm::dot(v, v), y = std::sqrt(y2);
  float tu = (x + y * k.slope) * k.invLength;
  float t = std::clamp(tu, 0.0f, 1.0f);
  float a = x - t * k.length;
  glm::vec3 c = k.c0 + (t * k.length) * k.axis;
  float r = k.r0 + t * k.dr;
  ClosestPoint out;
  out.distance = std::sqrt(a * a + y2) - r;
  if (k.length > 0.0f && tu > 0.0f && tu < 1.0f) {
    // Lateral surface: at the minimiser the direction from c(t) to p is the surface normal,
    // -dr/L along the axis and the rest radial; built from that, not from p - c(t), so it
    // stays exact for p on or near the axis.
    float s = k.dr * k.invLength;
    glm::vec3 radial = y > 0.0f ? v / y : k.perp;
    out.normal = glm::normalize(-s * k.axis + std::sqrt(std::max(0.0f, 1.0f - s * s)) * radial);
  } else {
    glm::vec3 w = p - c;
    float len = glm::length(w);
    if (len > 0.0f) {
      out.normal = w / len;
    } else if (k.length > 0.0f) {
      // p at an end centre: a lateral normal there reaches the rim of that end's cap.
      float s = k.dr * k.invLength;
      out.normal = glm::normalize(-s * k.axis + std::sqrt(std::max(0.0f, 1.0f - s * s)) * k.perp);
    } else {
      out.normal = kFallbackNormal;
    }
  }
  out.point = c + r * out.normal;
  return out;
}

ClosestPoint closest(const Primitive& prim, glm::vec3 p) {
  switch (prim.kind) {
    case PrimitiveKind::Sphere: {
      const Sphere& s = prim.corners[0];
      ClosestPoint out;
      glm::vec3 w = p - s.center;
      float len = glm::length(w);
      out.distance = len - s.radius;
      out.normal = len > 0.0f ? w / len : kFallbackNormal;
      out.point = s.center + s.radius * out.normal;
      return out;
    }
    case PrimitiveKind::RoundCone:
      return closest(prim.cones[0], p);
    case PrimitiveKind::Wedge:
      break;
  }
  auto eval = [p](const RoundConeData& k) { return closest(k, p); };
  auto less = [](const ClosestPoint& a, const ClosestPoint& b) { return a.distance < b.distance; };
  if (!prim.hasTangentPlanes) return nearestEdge(prim, nullptr, eval, less);
  Projection proj = project(prim, p);
  if (proj.inside())
    return {proj.planeDistance, p - proj.planeDistance * *proj.normal, *proj.normal};
  return nearestEdge(prim, &proj, eval, less);
}

bool contains(const Primitive& prim, glm::vec3 p) {
  return signedDistance(prim, p) < 0.0f;
}

Aabb bounds(const Primitive& prim) {
  Aabb box;
  for (const Sphere& s : cornerSpheres(prim)) box.grow(sphereBox(s.center, s.radius));
  return box;
}

std::span<const Sphere> cornerSpheres(const Primitive& prim) {
  return {prim.corners.data(), prim.cornerCount};
}

std::optional<TangentTriangles> tangentTriangles(const Primitive& prim) {
  if (prim.kind != PrimitiveKind::Wedge || !prim.hasTangentPlanes) return std::nullopt;
  TangentTriangles t;
  for (int i = 0; i < 3; ++i) {
    t.plus[i] = prim.corners[i].center + prim.corners[i].radius * prim.nPlus;
    t.minus[i] = prim.corners[i].center + prim.corners[i].radius * prim.nMinus;
  }
  return t;
}

glm::vec3 support(const Primitive& prim, glm::vec3 dir) {
  float len = glm::length(dir);
  glm::vec3 n = len > 0.0f ? dir / len : glm::vec3(0.0f);
  int best = 0;
  float bestValue = -INFINITY;
  for (int i = 0; i < prim.cornerCount; ++i) {
    float value = glm::dot(prim.corners[i].center, n) + prim.corners[i].radius;
    if (value > bestValue) {
      bestValue = value;
      best = i;
    }
  }
  return prim.corners[best].center + prim.corners[best].radius * n;
}

}  // namespace spheremesh
