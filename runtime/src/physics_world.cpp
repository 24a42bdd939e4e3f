// The simulation loop: XPBD substepping (Macklin et al. 2019, "Small Steps"), rigid bodies and
// their contacts after Müller et al. 2020 ("Detailed Rigid Body Simulation with Extended Position
// Based Dynamics": Algorithm 2; positional corrections eq. 2-9; contacts and static friction
// section 3.5; dynamic friction and restitution section 3.6), particle friction after Macklin et
// al. 2014 ("Unified Particle Physics", section 6.1). The narrow phase is described in
// physics_world.h.

#include "spheremesh/physics_world.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numeric>
#include <span>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/error.h"
#include "spheremesh/pair_query.h"
#include "spheremesh/primitive.h"
#include "validation.h"

namespace spheremesh {

namespace {

// A deforming collider's shape is rebuilt every step and only queried for distances: no ray-cast
// pieces (ShapeSettings::rayPieces, several times the rest of the build).
constexpr ShapeSettings kColliderShape{.rayPieces = false};

constexpr uint32_t kGround = UINT32_MAX;

// RigidContact::feature: a sample index k of body a against primitive q of b, (k << 8) | q (q of
// a small shape, below 255), or (k << 8) | 255 against b's nearest primitive; a cone pair's
// interior witness, kFeatureWitness | (p << 8) | q. Unique within a group while a body has fewer
// than 2^23 samples (a sphere-mesh body has hundreds to thousands).
constexpr uint32_t kFeatureNearest = 255u;
constexpr uint32_t kFeatureWitness = 1u << 31;

using detail::finite;
using detail::finiteNonNegative;

glm::vec3 clampLength(glm::vec3 v, float max) {
  float l2 = glm::dot(v, v);
  if (l2 <= max * max) return v;
  if (!std::isfinite(l2)) return glm::vec3(0.0f);
  return v * (max / std::sqrt(l2));
}

// Eq. 6-9: a positional impulse p at offset r moves the centre by p/m and turns by I^-1 (r x p).
// |x| <= |x|_1: a bound without a square root.
float norm1(glm::vec3 v) {
  return std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
}

// Moves a movable body by dx and turns it by w (both overloads of applyPositionImpulse()).
void moveAndTurn(RigidBody& b, glm::vec3 dx, glm::vec3 w) {
  b.position += dx;
  b.substepMove += dx;
  // normalize(q + (w, 0) q / 2) turns by 2 atan(|w| / 2) <= |w|.
  b.sweptDistance += norm1(dx) + norm1(w) * b.boundingRadius;
  b.sweptAngle += norm1(w);
  glm::quat dq(0.0f, w.x, w.y, w.z);
  const glm::quat q = b.orientation + 0.5f * (dq * b.orientation);
  // A contact's turn is small, so |q|^2 = 1 + delta with delta tiny: one Newton step of
  // 1 / sqrt (1.5 - 0.5 |q|^2) leaves |q| within 3/8 delta^2 <= 4e-9 of 1 (below float
  // resolution) without the square root and division that sit in the chain of one body's
  // corrections; a larger turn is normalised exactly.
  const float q2 = glm::dot(q, q);
  b.orientation = std::abs(q2 - 1.0f) < 1e-4f ? q * (1.5f - 0.5f * q2) : glm::normalize(q);
}

// A bound on the turn from unit orientation @p then to @p now, as it moves points: a point at
// distance R from the centre moves by at most R times it. With dq = now - then (or now + then,
// the same rotation) and the turn theta, |dq| = 2 sin(theta / 4), and the chord 2 R sin(theta /
// 2) <= 4 R sin(theta / 4) = 2 R |dq|. From the differences, which are exact for nearby
// quaternions (1 - dot would lose every digit of a small turn).
float turnSince(const glm::quat& now, const glm::quat& then) {
  const glm::quat d = glm::dot(now, then) >= 0.0f ? now - then : now + then;
  return 2.0f * std::sqrt(glm::dot(d, d));
}

void applyPositionImpulse(RigidBody& b, const glm::mat3& invInertia, glm::vec3 r, glm::vec3 p) {
  if (!b.movable()) return;
  moveAndTurn(b, p * b.inverseMass, invInertia * glm::cross(r, p));
}

// An impulse direction n at offset r of a body, with what the impulse then reuses: w of eq. 2-3
// and the turn per unit impulse I^-1 (r x n) (eq. 8), so that an impulse lambda n costs no
// second cross product and matrix product (w = 0 and no turn for a body that cannot move).
struct Lever {
  glm::vec3 n{0.0f};     // unit direction
  glm::vec3 turn{0.0f};  // I^-1 (r x n)
  float w = 0.0f;        // 1/m + (r x n)^T I^-1 (r x n)
};

// Müller et al. 2020, eq. 2-3: w = 1/m + (r x n)^T I^-1 (r x n), with its turn.
Lever lever(const RigidBody& b, const glm::mat3& invInertia, glm::vec3 r, glm::vec3 n) {
  Lever l;
  l.n = n;
  if (!b.movable()) return l;
  const glm::vec3 rn = glm::cross(r, n);
  l.turn = invInertia * rn;
  l.w = b.inverseMass + glm::dot(rn, l.turn);
  return l;
}

// The generalized inverse mass alone (the particle contacts, which apply impulses by vector).
float generalizedInverseMass(const RigidBody& b, const glm::mat3& invInertia, glm::vec3 r,
                             glm::vec3 n) {
  return lever(b, invInertia, r, n).w;
}

// applyPositionImpulse() of lambda n, n and its turn taken from @p l.
void applyPositionImpulse(RigidBody& b, const Lever& l, float lambda) {
  if (!b.movable()) return;
  moveAndTurn(b, (lambda * b.inverseMass) * l.n, lambda * l.turn);
}

// applyVelocityImpulse() of j n, n and its turn taken from @p l.
void applyVelocityImpulse(RigidBody& b, const Lever& l, float j) {
  if (!b.movable()) return;
  b.linearVelocity += (j * b.inverseMass) * l.n;
  b.angularVelocity += j * l.turn;
}

glm::vec3 pointVelocity(const RigidBody& b, glm::vec3 r) {
  return b.linearVelocity + glm::cross(b.angularVelocity, r);
}

Aabb expand(Aabb b, float m) {
  b.min -= glm::vec3(m);
  b.max += glm::vec3(m);
  return b;
}

// Nearest primitive of @p shape to @p p if its signed distance is below @p limit. A @p hint
// (last step's winner, say) is measured first: when it is within the limit its distance becomes
// the traversal's bound, which prunes nearly every box; anything strictly nearer still wins.
bool nearestWithin(const Shape& shape, glm::vec3 p, float limit, ClosestPoint* out,
                   uint32_t* primitive, uint32_t hint = UINT32_MAX) {
  const std::vector<Primitive>& prims = shape.primitives();
  uint32_t winner = UINT32_MAX;
  if (hint < prims.size()) {
    float d = signedDistance(prims[hint], p);
    if (d < limit) {
      limit = d;
      winner = hint;
    }
  }
  uint32_t found = UINT32_MAX;
  shape.bvh().nearest(
      p, [&](uint32_t i, float) { return signedDistance(prims[i], p); }, limit, &found);
  if (found != UINT32_MAX) winner = found;
  if (winner == UINT32_MAX) return false;
  *out = closest(prims[winner], p);
  if (primitive) *primitive = winner;
  return true;
}

// Tests primitive @p i against the best so far, unless its bounding sphere already shows it
// cannot win (signedDistance >= |p - c| - r).
inline void considerCandidate(const std::vector<Primitive>& prims, uint32_t i, glm::vec3 p,
                              float& best, uint32_t& winner) {
  const Sphere& bs = prims[i].boundingSphere;
  const float reach = best + bs.radius;
  const glm::vec3 q = p - bs.center;
  if (reach <= 0.0f || glm::dot(q, q) >= reach * reach) return;
  const float d = signedDistance(prims[i], p);
  if (d < best) {
    best = d;
    winner = i;
  }
}

// nearestWithin() over a candidate list (every primitive whose box comes within the limit of
// @p p, gathered once for a chunk of neighbouring particles) instead of a traversal per point;
// bounding spheres skip candidates that cannot beat the best so far.
bool nearestAmong(const Shape& shape, std::span<const uint32_t> candidates, glm::vec3 p,
                  float limit, ClosestPoint* out, uint32_t* primitive, uint32_t hint) {
  const std::vector<Primitive>& prims = shape.primitives();
  float best = limit;
  uint32_t winner = UINT32_MAX;
  if (hint < prims.size()) {
    float d = signedDistance(prims[hint], p);
    if (d < best) {
      best = d;
      winner = hint;
    }
  }
  for (uint32_t i : candidates)
    if (i != hint) considerCandidate(prims, i, p, best, winner);
  if (winner == UINT32_MAX) return false;
  *out = closest(prims[winner], p);
  if (primitive) *primitive = winner;
  return true;
}

// nearestWithin() over the primitives @p candidates (ascending) of a shape with at most
// kSmallShape primitives: searched directly, with their bounding spheres as the bound, which
// beats a tree traversal.
constexpr size_t kSmallShape = 8;
bool nearestSmall(const Shape& shape, const uint32_t* candidates, uint32_t count, glm::vec3 p,
                  float limit, ClosestPoint* out) {
  const std::vector<Primitive>& prims = shape.primitives();
  float best = limit;
  uint32_t winner = UINT32_MAX;
  for (uint32_t k = 0; k < count; ++k) considerCandidate(prims, candidates[k], p, best, winner);
  if (winner == UINT32_MAX) return false;
  *out = closest(prims[winner], p);
  return true;
}

// The closest approach of two round cones (a0, a1) and (b0, b1) where it lies inside both
// segments (0 < s, t < 1), if it does. The gap f(s, t) = |c1(s) - c2(t)| - r1(s) - r2(t) of the
// interpolated spheres is convex (a norm of an affine map minus an affine map), so its minimum
// over the square is a stationary point inside or lies on an edge: an end sphere against the
// other cone, which the callers cover with corner-sphere samples. Inside, with e the unit
// direction of w = c1(s) - c2(t), the gradient vanishes where e . d1 = k1 and e . d2 = -k2 (d the
// axes, k the radius slopes): e = x +- z m with x in the plane of d1, d2 from its 2x2 Gram
// system and m = d1 x d2 / |d1 x d2|; then s d1 - t d2 - lambda e = b0 - a0 is a 3x3 linear
// system (Cramer's rule), lambda = |w| > 0. Parallel axes have no isolated stationary point (the
// minimum reaches an edge). The same closed form as the three-term candidates of pair_query.h's
// minimax search, specialised to two cones in float.
struct ConeWitness {
  float s = 0.0f, t = 0.0f, gap = 0.0f;
  glm::vec3 normal{0.0f};  // e: from the second cone toward the first
};
// Only gaps below @p limit are looked for: the distance between the axes' lines minus the
// largest radii bounds every gap from below, which rejects most pairs for a dot product (with a
// 1e-5 m spare against rounding, so it never rejects a pair that would give a contact).
bool coneInteriorWitness(const Sphere& a0, const Sphere& a1, const Sphere& b0, const Sphere& b1,
                         float limit, ConeWitness* out) {
  const glm::vec3 d1 = a1.center - a0.center, d2 = b1.center - b0.center;
  const glm::vec3 cr = glm::cross(d1, d2);
  const float det = glm::dot(cr, cr);
  const float g11 = glm::dot(d1, d1), g22 = glm::dot(d2, d2);
  if (!(det > 1e-8f * g11 * g22)) return false;
  const glm::vec3 r0 = b0.center - a0.center;
  const float reach =
      limit + std::max(a0.radius, a1.radius) + std::max(b0.radius, b1.radius) + 1e-5f;
  const float across = glm::dot(r0, cr);  // line distance times sqrt(det)
  if (across * across >= reach * reach * det) return false;
  const float k1 = a1.radius - a0.radius, k2 = b1.radius - b0.radius;
  const float g12 = glm::dot(d1, d2);
  const float alpha = (g22 * k1 + g12 * k2) / det, beta = (-g11 * k2 - g12 * k1) / det;
  const glm::vec3 x = alpha * d1 + beta * d2;
  const float z2 = 1.0f - glm::dot(x, x);
  if (!(z2 > 0.0f)) return false;
  const glm::vec3 m = cr / std::sqrt(det);
  const float root = std::sqrt(z2);
  bool found = false;
  // Most candidates fail the range tests (the lines meet, the segments do not): s first, then t,
  // with one reciprocal; d1 . (d2 x r0) = r0 . (d1 x d2) is `across`.
  for (float z : {root, -root}) {
    const glm::vec3 e = x + z * m;
    const glm::vec3 d2e = glm::cross(d2, e);
    const float d = glm::dot(d1, d2e);
    if (!(std::abs(d) > 0.0f)) continue;
    const float inv = 1.0f / d;
    const float s = glm::dot(r0, d2e) * inv;
    if (!(s > 0.0f && s < 1.0f)) continue;
    const float t = -glm::dot(d1, glm::cross(r0, e)) * inv;
    const float lambda = -across * inv;
    if (!(t > 0.0f && t < 1.0f && lambda > 0.0f)) continue;
    const float gap = lambda - (a0.radius + s * k1) - (b0.radius + t * k2);
    if (found && !(gap < out->gap)) continue;
    *out = {s, t, gap, e};
    found = true;
  }
  return found;
}

// Squared distance between segments [p1, q1] and [p2, q2] (Ericson, "Real-Time Collision
// Detection", 5.1.9; a segment may be a point), in double: in float, a e - b^2 loses nearly all
// its digits for nearly parallel segments, s comes out nearly arbitrary, and one clamping pass
// overestimated the minimum by up to 5e-4 of the length (found in review: 0.6 mm on 1 m
// segments, so the cull dropped contacts near the margin). In double the excess over the
// minimum stays below 1e-8 of the length on the same 20 million near-parallel pairs.
double segmentDistance2(glm::dvec3 p1, glm::dvec3 q1, glm::dvec3 p2, glm::dvec3 q2) {
  const glm::dvec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s = 0.0, t = 0.0;
  if (!(a > 0.0)) {
    if (e > 0.0) t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (!(e > 0.0)) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), den = a * e - b * b;
      s = den > 0.0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const glm::dvec3 w = (p1 + s * d1) - (p2 + t * d2);
  return glm::dot(w, w);
}

float combineFriction(float a, float b) {
  return std::sqrt(a * b);
}

// Closest point of triangle (a, b, c) to p as barycentric weights (Ericson, "Real-Time
// Collision Detection", 5.1.5).
glm::vec3 closestBarycentric(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  glm::vec3 bp = p - b;
  float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    float v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  glm::vec3 cp = p - c;
  float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    float w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  float denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0f)) return {1, 0, 0};
  float v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

// The collider's animation at animation time @p t, in the world's coordinates now.
SphereMesh animationAt(const DeformingCollider& c, double t) {
  SphereMesh mesh = c.animation->meshAt(t);
  if (c.animationShift != glm::dvec3(0.0))
    for (Sphere& s : mesh.spheres) s.center = glm::vec3(glm::dvec3(s.center) - c.animationShift);
  return mesh;
}

}  // namespace

// A sample sphere of body a against body b's surface, the ground plane (b == kGround) or a
// deforming collider's surface (deforming: b == kGround, collider names it).
struct PhysicsWorld::RigidContact {
  // The fields every substep reads of every contact, skipped ones included, first: they share a
  // cache line (the rest is read only for contacts that are evaluated).
  // A lower bound of the separation at its group's snapshot (<= 0: touching), and one of the
  // distance from b's centre of mass to the sample centre then (see ContactGroup).
  float gap = 0.0f, reach = 0.0f;
  float lambda = 0.0f;
  // The overlap found at detection (0 against a deforming collider, whose own motion makes it):
  // the position solve takes it out no faster than maxDepenetrationSpeed.
  float held = 0.0f;
  uint32_t collider = kGround;  // deforming collider index, or kGround when not one
  uint32_t a = 0, b = kGround;
  // Which contact of its group this is, the same from step to step while the same features
  // touch (kFeature* below): a sticking contact keeps its friction reference across steps.
  uint32_t feature = 0;
  bool touched = false;
  bool referenced = false;      // refXA... hold the pose of its present touch (unset while apart)
  bool rollReferenced = false;  // rollQA and rollQB hold rolling resistance's reference
  // The normal's summed w (with turnA and turnB below), from its correction in the substep.
  float wN = 0.0f;
  float staticFriction = 0.0f, dynamicFriction = 0.0f, restitution = 0.0f;
  float rollingResistance = 0.0f;  // summed lever arms of both sides, m
  float sampleRadius = 0.0f, vnBefore = 0.0f;
  glm::vec3 sampleLocal{0.0f};  // a's sample centre, body-local
  glm::vec3 anchor{0.0f};  // b-local surface point, deforming world point at step end, or unused
  glm::vec3 normal{0.0f};  // b-local outward normal, or world (ground, deforming)
  // Substep state of the last position solve.
  glm::vec3 n{0.0f}, rA{0.0f}, rB{0.0f};
  // The normal's levers at rA and rB (Lever::turn of each body), from its correction in the
  // substep (a contact is measured at most once a substep): reused by the velocity solve.
  glm::vec3 turnA{0.0f}, turnB{0.0f};
  glm::vec3 surfaceVelocity{0.0f};  // deforming only: the collider's surface velocity there
  // Static friction's reference: the bodies' pose at the start of the substep in which this
  // touch was first corrected, in this step or an earlier one (carryFrictionReferences()),
  // moved to the pose then whenever it slides; and that time since the step start (read for
  // deforming colliders only, whose references are not carried).
  glm::vec3 refXA{0.0f}, refXB{0.0f};
  glm::quat refQA{1.0f, 0.0f, 0.0f, 0.0f}, refQB{1.0f, 0.0f, 0.0f, 0.0f};
  float refTime = 0.0f;
  // Rolling resistance's reference (holdRolling): the bodies' orientations at the start of the
  // substep of the contact's first correction in this step or carried from an earlier one (with
  // friction's, carryFrictionReferences()), moved to the pose then whenever the turn since
  // exceeds what the resistance holds (rolling).
  glm::quat rollQA{1.0f, 0.0f, 0.0f, 0.0f}, rollQB{1.0f, 0.0f, 0.0f, 0.0f};

  // Takes a's (and b's, unless null) pose at the start of the substep (@p substepStart) or now
  // as static friction's reference, at @p time since the step start.
  void refer(const RigidBody& a, const RigidBody* b, bool substepStart, float time) {
    refXA = substepStart ? a.previousPosition : a.position;
    refQA = substepStart ? a.previousOrientation : a.orientation;
    if (b) {
      refXB = substepStart ? b->previousPosition : b->position;
      refQB = substepStart ? b->previousOrientation : b->orientation;
    }
    refTime = time;
    referenced = true;
  }

  // Takes a's (and b's, unless null) orientation at the start of the substep (@p substepStart)
  // or now as rolling resistance's reference.
  void referRolling(const RigidBody& a, const RigidBody* b, bool substepStart) {
    rollQA = substepStart ? a.previousOrientation : a.orientation;
    if (b) rollQB = substepStart ? b->previousOrientation : b->orientation;
    rollReferenced = true;
  }
};

// The contacts [first, end) of one body against one other body, the ground or one deforming
// collider (contiguous in bodyContacts_), and a snapshot that lets a substep skip contacts that
// cannot have closed without evaluating them. A contact's depth is d = -u_B . n_B + const, u_B
// the sample centre relative to b's centre of mass in b's frame (anchor . normal and the sample
// radius are constant), so since the snapshot it changed by at most |du| + |u| tB <= M + (reach
// + M) tB, where M = |dxA - dxB| + R_A tA bounds the motion of u (R_A: a's bounding radius) and
// tA, tB bound the bodies' turns (their sweptAngle since then). That is the bodies' relative
// motion: a pile falling together skips its speculative contacts, which a bound on each body's
// own motion would not. Against the ground tB = 0 and M = |dxA| + R_A tA. When a visit solved
// a contact, the bodies moved after some contacts were measured: carry and carryTurn add an
// absolute bound on that motion (sweptDistance only grows) to the next visit's M and tB.
struct PhysicsWorld::ContactGroup {
  uint32_t a = 0, b = kGround;
  uint32_t first = 0, end = 0;
  float minGap = 0.0f;    // smallest contact gap bound at the snapshot (<= 0: evaluate)
  float reachMax = 0.0f;  // largest contact reach at the snapshot
  float turnA = 0.0f, turnB = 0.0f, carry = 0.0f, carryTurn = 0.0f;
  glm::vec3 xA{0.0f}, xB{0.0f};
  bool solved = false;     // a contact of it was solved in this substep
  bool deforming = false;  // against a deforming collider: its surface moves, never skipped
};

// A cloth particle against a fixed plane dot(normal, x) = offset, x relative to the cloth's
// Cloth::scratchOrigin: the ground, or the tangent plane of a static body found at detection (a
// static body never moves, so its body-frame plane is a world plane for the whole step). Kept
// apart from ParticleContact: small and branch-free.
struct PhysicsWorld::PlaneContact {
  uint32_t cloth = 0, particle = 0;
  glm::vec3 normal{0.0f};
  float offset = 0.0f;
  float staticFriction = 0.0f, dynamicFriction = 0.0f;
};

// Last step's nearest body and collider primitive of a particle (a detection hint only).
struct PhysicsWorld::ParticleHint {
  uint32_t body = UINT32_MAX, bodyPrimitive = UINT32_MAX;
  uint32_t collider = UINT32_MAX, colliderPrimitive = UINT32_MAX;
};

// A cloth particle against a moving body or a deforming collider.
struct PhysicsWorld::ParticleContact {
  enum class Kind : uint8_t { Body, Deforming };
  uint32_t cloth = 0, particle = 0, index = 0;
  Kind kind = Kind::Body;
  glm::vec3 anchor{0.0f};  // body-local surface point, or deforming world point at step end
  glm::vec3 normal{0.0f};  // body-local, or world
  glm::vec3 surfaceVelocity{0.0f};  // deforming only
  float staticFriction = 0.0f, dynamicFriction = 0.0f;
};

uint64_t fnv1a(const void* data, size_t size, uint64_t hash) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
  return hash;
}

glm::vec3 DeformingCollider::surfaceVelocity(uint32_t primitive, glm::vec3 point,
                                             glm::vec3 normal) const {
  const SphereMesh& m = shape->mesh();
  PrimitiveSource src = shape->source(primitive);
  uint32_t idx[3] = {0, 0, 0};
  float w[3] = {1.0f, 0.0f, 0.0f};
  int count = 1;
  if (src.element == PrimitiveKind::Sphere) {
    idx[0] = src.index;
  } else if (src.element == PrimitiveKind::RoundCone) {
    const Segment& s = m.segments[src.index];
    glm::vec3 a = m.spheres[s.a].center, d = m.spheres[s.b].center - a;
    float l2 = glm::dot(d, d);
    float t = l2 > 0.0f ? std::clamp(glm::dot(point - a, d) / l2, 0.0f, 1.0f) : 0.0f;
    idx[0] = s.a, idx[1] = s.b, w[0] = 1.0f - t, w[1] = t, count = 2;
  } else {
    const Triangle& t = m.triangles[src.index];
    glm::vec3 b = closestBarycentric(point, m.spheres[t.a].center, m.spheres[t.b].center,
                                     m.spheres[t.c].center);
    idx[0] = t.a, idx[1] = t.b, idx[2] = t.c, w[0] = b.x, w[1] = b.y, w[2] = b.z, count = 3;
  }
  glm::vec3 v(0.0f);
  for (int i = 0; i < count; ++i)
    v += w[i] * (centerVelocity[idx[i]] + radiusVelocity[idx[i]] * normal);
  return v;
}

PhysicsWorld::PhysicsWorld(const PhysicsSettings& settings)
    : settings_(settings), clock_(settings.timeStep, std::max(settings.maxStepsPerUpdate, 1)) {
  const PhysicsSettings& s = settings_;
  if (!finite(s.gravity)) throw Error("world: gravity is not finite");
  if (s.substeps < 1 || s.substeps > 1000) throw Error("world: substeps must be in [1, 1000]");
  if (s.maxStepsPerUpdate < 1) throw Error("world: maxStepsPerUpdate must be >= 1");
  float nl = glm::length(s.groundNormal);
  if (!(nl > 1e-6f) || !std::isfinite(nl) || !std::isfinite(s.groundHeight))
    throw Error("world: the ground plane needs a finite non-zero normal and a finite height");
  settings_.groundNormal = s.groundNormal / nl;
  if (!finiteNonNegative(s.groundStaticFriction) || !finiteNonNegative(s.groundDynamicFriction))
    throw Error("world: ground friction must be finite and >= 0");
  if (!(s.groundRestitution >= 0.0f && s.groundRestitution <= 1.0f))
    throw Error("world: groundRestitution must be in [0, 1]");
  if (!finiteNonNegative(s.groundRollingResistance))
    throw Error("world: groundRollingResistance must be finite and >= 0");
  if (!finiteNonNegative(s.contactMargin))
    throw Error("world: contactMargin must be finite and >= 0");
  if (!finiteNonNegative(s.maxSeparationSpeed))
    throw Error("world: maxSeparationSpeed must be finite and >= 0");
  // +inf: every overlap corrected at once. NaN tested first: comparing it would raise FE_INVALID.
  if (std::isnan(s.maxDepenetrationSpeed) || !(s.maxDepenetrationSpeed > 0.0f))
    throw Error("world: maxDepenetrationSpeed must be > 0 (or +inf)");
  if (!(s.maxLinearSpeed > 0.0f) || !(s.maxAngularSpeed > 0.0f) ||
      !std::isfinite(s.maxLinearSpeed) || !std::isfinite(s.maxAngularSpeed))
    throw Error("world: speed caps must be finite and > 0");
  if (!finiteNonNegative(s.sleepLinearSpeed) || !finiteNonNegative(s.sleepAngularSpeed) ||
      !finiteNonNegative(s.timeToSleep))
    throw Error("world: sleep thresholds must be finite and >= 0");
}

PhysicsWorld::~PhysicsWorld() = default;

RigidBodyId PhysicsWorld::createBody(const RigidBodyDef& def) {
  RigidBodyDef d = def;
  if (d.type == RigidBodyType::Dynamic && d.shape && !d.massProperties &&
      std::isfinite(d.density) && d.density > 0.0f) {
    auto key = std::make_tuple(d.shape.get(), d.density, d.massSettings.resolution);
    auto it = massCache_.find(key);
    if (it == massCache_.end())
      it = massCache_
               .emplace(key, std::make_pair(d.shape, computeMassProperties(*d.shape, d.density,
                                                                           d.massSettings)))
               .first;
    d.massProperties = it->second.second;
  }
  bodies_.push_back(makeRigidBody(d));
  return {uint32_t(bodies_.size() - 1)};
}

ClothId PhysicsWorld::createCloth(const ClothDef& def) {
  cloths_.push_back(makeCloth(def));
  return {uint32_t(cloths_.size() - 1)};
}

ColliderId PhysicsWorld::createDeformingCollider(const DeformingColliderDef& def) {
  if (!def.animation) throw Error("deforming collider: no animation");
  if (!std::isfinite(def.timeOffset)) throw Error("deforming collider: timeOffset is not finite");
  if (!finiteNonNegative(def.staticFriction) || !finiteNonNegative(def.dynamicFriction))
    throw Error("deforming collider: friction must be finite and >= 0");
  if (!finiteNonNegative(def.rollingResistance))
    throw Error("deforming collider: rollingResistance must be finite and >= 0");
  DeformingCollider c;
  c.animation = def.animation;
  c.timeOffset = def.timeOffset;
  c.staticFriction = def.staticFriction;
  c.dynamicFriction = def.dynamicFriction;
  c.rollingResistance = def.rollingResistance;
  SphereMesh mesh = animationAt(c, time() + def.timeOffset);
  c.spheres = mesh.spheres;
  c.shape = std::make_shared<const Shape>(mesh, kColliderShape);
  c.centerVelocity.assign(c.spheres.size(), glm::vec3(0.0f));
  c.radiusVelocity.assign(c.spheres.size(), 0.0f);
  colliders_.push_back(std::move(c));
  return {uint32_t(colliders_.size() - 1)};
}

void PhysicsWorld::shiftOrigin(glm::vec3 newOrigin) {
  if (!finite(newOrigin)) throw Error("shiftOrigin: the new origin is not finite");
  for (RigidBody& b : bodies_) {
    b.position -= newOrigin;
    b.previousPosition -= newOrigin;
  }
  for (Cloth& cloth : cloths_) {
    for (glm::vec3& p : cloth.particles.position) p -= newOrigin;
    for (glm::vec3& p : cloth.particles.previous) p -= newOrigin;
  }
  for (DeformingCollider& c : colliders_) {
    c.animationShift += glm::dvec3(newOrigin);
    SphereMesh mesh = c.shape->mesh();
    for (Sphere& s : mesh.spheres) s.center -= newOrigin;
    c.spheres = mesh.spheres;
    c.shape = std::make_shared<const Shape>(mesh, kColliderShape);
  }
  settings_.groundHeight -= glm::dot(settings_.groundNormal, newOrigin);
  // What the next step reads of this one's contacts: the friction references (carried to the
  // next step's contacts of the same features) are world poses. The rest is rebuilt by the next
  // detection.
  for (RigidContact& c : bodyContacts_) {
    c.refXA -= newOrigin;
    if (c.b != kGround) c.refXB -= newOrigin;
  }
}

void PhysicsWorld::setBodyVelocity(RigidBodyId id, glm::vec3 linear, glm::vec3 angular) {
  if (!finite(linear) || !finite(angular)) throw Error("body: velocity is not finite");
  RigidBody& b = bodies_[id.index];
  if (b.type == RigidBodyType::Static) return;
  b.linearVelocity = clampLength(linear, settings_.maxLinearSpeed);
  b.angularVelocity = clampLength(angular, settings_.maxAngularSpeed);
  b.awake = true;
  b.sleepTime = 0.0f;
}

void PhysicsWorld::setBodyTransform(RigidBodyId id, glm::vec3 position, glm::quat orientation) {
  glm::vec4 q(orientation.x, orientation.y, orientation.z, orientation.w);
  if (!finite(position) || !(glm::length(q) > 1e-6f) || !std::isfinite(glm::length(q)))
    throw Error("body: transform is not finite");
  RigidBody& b = bodies_[id.index];
  b.orientation = glm::normalize(orientation);
  b.position = position + b.orientation * b.localCenter;
  b.previousPosition = b.position;
  b.previousOrientation = b.orientation;
  b.awake = true;
  b.sleepTime = 0.0f;
  // Moved by hand: its contacts' friction references are of the old pose.
  for (RigidContact& c : bodyContacts_)
    if (c.a == id.index || c.b == id.index) c.referenced = false;
}

int PhysicsWorld::update(float elapsed) {
  int n = clock_.advance(elapsed);
  for (int i = 0; i < n; ++i) step();
  return n;
}

void PhysicsWorld::step() {
  const float dt = settings_.timeStep;
  const float h = dt / float(settings_.substeps);
  stats_ = {};
  updateColliders(dt);
  detectBodyContacts(dt);
  // Cloths run on their solver state (Cloth::beginStep) through the substeps; their contacts'
  // fixed planes are found relative to its origin.
  for (Cloth& c : cloths_) c.beginStep();
  detectParticleContacts(dt);
  for (int s = 0; s < settings_.substeps; ++s) {
    integrateBodies(h);
    // World inverse inertia once per body for the position and velocity solves, at the
    // predicted pose (the contacts' own small turns within the substep are not fed back into
    // it), so that a contact's normal levers are computed once per substep for both
    // (RigidContact::turnA).
    refreshInverseInertia();
    for (Cloth& c : cloths_) c.integrateSubstep(settings_.gravity, h);
    for (Cloth& c : cloths_) c.solveSubstep(h);
    solveBodyContacts(h, dt - float(s + 1) * h);
    solveParticleContacts(h, dt - float(s + 1) * h);
    updateBodyVelocities(h);
    for (Cloth& c : cloths_) c.velocitySubstep(h, settings_.maxLinearSpeed);
    solveBodyVelocities(h);
  }
  for (Cloth& c : cloths_) c.endStep();
  ++steps_;
  updateSleep(dt);
}

void PhysicsWorld::updateColliders(float dt) {
  double t1 = time() + double(dt);
  for (DeformingCollider& c : colliders_) {
    SphereMesh mesh = animationAt(c, t1 + c.timeOffset);
    c.maxSurfaceSpeed = 0.0f;
    for (size_t i = 0; i < c.spheres.size(); ++i) {
      c.centerVelocity[i] = (mesh.spheres[i].center - c.spheres[i].center) / dt;
      c.radiusVelocity[i] = (mesh.spheres[i].radius - c.spheres[i].radius) / dt;
      c.maxSurfaceSpeed = std::max(
          c.maxSurfaceSpeed, glm::length(c.centerVelocity[i]) + std::abs(c.radiusVelocity[i]));
    }
    c.spheres = mesh.spheres;
    c.shape = std::make_shared<const Shape>(mesh, kColliderShape);
  }
}

void PhysicsWorld::detectBodyContacts(float dt) {
  // The friction references of last step's touching contacts, by group and feature, for
  // carryFrictionReferences().
  carried_.clear();
  for (const RigidContact& c : bodyContacts_)
    if (c.referenced && c.touched && c.collider == kGround)
      carried_.push_back({c.a, c.b, c.feature, c.normal, c.refXA, c.refXB, c.refQA, c.refQB,
                          c.rollQA, c.rollQB, c.rollReferenced});
  std::sort(carried_.begin(), carried_.end(),
            [](const CarriedReference& x, const CarriedReference& y) {
              return std::tie(x.a, x.b, x.feature) < std::tie(y.a, y.b, y.feature);
            });  // (a feature is unique within its group: a total order)
  bodyContacts_.clear();
  const size_t n = bodies_.size();
  for (RigidBody& b : bodies_) b.sweptDistance = b.sweptAngle = 0.0f;
  // Broad phase: sort and sweep over boxes grown by each body's travel in this step.
  std::vector<Aabb> boxes(n);
  std::vector<float> travel(n, 0.0f), spin(n, 0.0f), speed(n, 0.0f);
  std::vector<glm::vec3> velocity(n, glm::vec3(0.0f));
  for (size_t i = 0; i < n; ++i) {
    const RigidBody& b = bodies_[i];
    if (b.type != RigidBodyType::Static && b.awake) {
      velocity[i] = b.linearVelocity;
      speed[i] = glm::length(b.linearVelocity);
      spin[i] = glm::length(b.angularVelocity) * b.boundingRadius * dt;
      travel[i] = speed[i] * dt + spin[i];
    }
    boxes[i] = expand(b.worldBounds(), travel[i] + 0.5f * settings_.contactMargin);
  }
  // The speculative margin of a pair: how far the two can close in this step, their relative
  // velocity's worth at their current velocities (gravity, the same for both, cancels), or
  // either one's own speed when the other stops within the step (on the ground, say: a ball
  // falling 3 cm behind another sank 4 cm into it on the bare margin), plus each one's turn at
  // its bounding radius. At most travel[i] + travel[j], so the boxes above hold every pair.
  auto pairMargin = [&](uint32_t i, uint32_t j) {
    const float closing = std::max({glm::length(velocity[i] - velocity[j]), speed[i], speed[j]});
    return settings_.contactMargin + closing * dt + spin[i] + spin[j];
  };
  // A moving deforming collider wakes the sleeping bodies it may reach in this step (before the
  // broad phase, so that their pairs with other sleeping bodies are found too).
  for (const DeformingCollider& dc : colliders_) {
    if (!(dc.maxSurfaceSpeed > 0.0f)) continue;
    const Aabb reach = expand(dc.shape->bounds(), dc.maxSurfaceSpeed * dt);
    for (uint32_t i = 0; i < n; ++i) {
      RigidBody& b = bodies_[i];
      if (b.type == RigidBodyType::Dynamic && !b.awake && boxes[i].overlaps(reach)) {
        b.awake = true;
        b.sleepTime = 0.0f;
      }
    }
  }
  // Swept along the axis where the box centres spread most (fewest boxes overlap along it);
  // the pairs are put in a fixed order below, so the axis changes the work, not the result.
  int axis = 0;
  {
    glm::dvec3 sum(0.0), sum2(0.0);
    for (const Aabb& box : boxes) {
      const glm::dvec3 c(box.center());
      sum += c;
      sum2 += c * c;
    }
    const glm::dvec3 spread = sum2 - sum * sum / double(std::max<size_t>(n, 1));
    axis = spread.y > spread.x ? 1 : 0;
    if (spread.z > spread[axis]) axis = 2;
  }
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return boxes[a].min[axis] < boxes[b].min[axis] ||
           (boxes[a].min[axis] == boxes[b].min[axis] && a < b);
  });
  auto active = [&](const RigidBody& b) {
    return (b.type == RigidBodyType::Dynamic && b.awake) ||
           (b.type == RigidBodyType::Kinematic &&
            (glm::dot(b.linearVelocity, b.linearVelocity) > 0.0f ||
             glm::dot(b.angularVelocity, b.angularVelocity) > 0.0f));
  };
  // The boxes in sweep order, axis by axis (the inner loop reads consecutive floats). Along the
  // sweep axis a later box starts at or after this one and, by the loop's condition, before its
  // end: it overlaps there, so only the other two axes are tested.
  const int axis1 = (axis + 1) % 3, axis2 = (axis + 2) % 3;
  std::vector<float> sweepMin(n), sweepMax(n), min1(n), max1(n), min2(n), max2(n);
  for (size_t k = 0; k < n; ++k) {
    const Aabb& box = boxes[order[k]];
    sweepMin[k] = box.min[axis], sweepMax[k] = box.max[axis];
    min1[k] = box.min[axis1], max1[k] = box.max[axis1];
    min2[k] = box.min[axis2], max2[k] = box.max[axis2];
  }
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (size_t k = 0; k < n; ++k) {
    uint32_t i = order[k];
    const float end = sweepMax[k], lo1 = min1[k], hi1 = max1[k], lo2 = min2[k], hi2 = max2[k];
    for (size_t m = k + 1; m < n && sweepMin[m] <= end; ++m) {
      if (lo1 > max1[m] || min1[m] > hi1 || lo2 > max2[m] || min2[m] > hi2) continue;
      uint32_t j = order[m];
      const RigidBody &bi = bodies_[i], &bj = bodies_[j];
      if (!active(bi) && !active(bj)) continue;
      if (bi.type != RigidBodyType::Dynamic && bj.type != RigidBodyType::Dynamic) continue;
      // The bounding-sphere cull of the pair loop below, done here when neither body sleeps
      // (such a pair can wake nothing there, so dropping it now changes nothing but the sort).
      auto sleeping = [](const RigidBody& b) {
        return b.type == RigidBodyType::Dynamic && !b.awake;
      };
      if (!sleeping(bi) && !sleeping(bj)) {
        const float margin = pairMargin(i, j);
        const glm::vec3 gap = bj.position - bi.position;
        const float reach = bi.boundingRadius + bj.boundingRadius + margin;
        if (glm::dot(gap, gap) >= reach * reach) continue;
      }
      pairs.push_back(std::minmax(i, j));
    }
  }
  // In (i, j) order, so that contacts do not depend on the sweep: a counting sort on i, then
  // each (short) run by j; the same order as sorting the pairs, for less.
  {
    std::vector<uint32_t> start(n + 1, 0);
    for (const auto& p : pairs) ++start[p.first + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    std::vector<std::pair<uint32_t, uint32_t>> sorted(pairs.size());
    for (const auto& p : pairs) sorted[fill[p.first]++] = p;
    for (size_t i = 0; i < n; ++i)
      std::sort(sorted.begin() + start[i], sorted.begin() + start[i + 1]);
    pairs.swap(sorted);
  }
  stats_.bodyPairs = uint32_t(pairs.size());

  // World bounds of the primitives of every small shape, for the exact pair cull below
  // (primFirst[i] == UINT32_MAX: body i's shape is not small): the bounding sphere and, for a
  // sphere or a round cone, the capsule of its axis and larger radius, which holds it.
  struct PrimBound {
    Sphere sphere;
    glm::vec3 axis0{0.0f}, axis1{0.0f};
    float radius = 0.0f;
    bool capsule = false;
  };
  std::vector<uint32_t> primFirst(n, UINT32_MAX);
  std::vector<PrimBound> primBounds;
  for (uint32_t i = 0; i < n; ++i) {
    const RigidBody& b = bodies_[i];
    const std::vector<Primitive>& prims = b.shape->primitives();
    if (prims.size() > kSmallShape) continue;
    primFirst[i] = uint32_t(primBounds.size());
    for (const Primitive& p : prims) {
      PrimBound pb;
      pb.sphere = {b.shapeToWorld(p.boundingSphere.center), p.boundingSphere.radius};
      if (p.kind == PrimitiveKind::Sphere) {
        pb.axis0 = pb.axis1 = b.shapeToWorld(p.corners[0].center);
        pb.radius = p.corners[0].radius;
        pb.capsule = true;
      } else if (p.kind == PrimitiveKind::RoundCone) {
        pb.axis0 = b.shapeToWorld(p.corners[0].center);
        pb.axis1 = b.shapeToWorld(p.corners[1].center);
        pb.radius = std::max(p.corners[0].radius, p.corners[1].radius);
        pb.capsule = true;
      }
      primBounds.push_back(pb);
    }
  }

  // Samples of a against b's exact distance. Everything is done in a's body frame and b's shape
  // frame with one composed rotation per pair, and a sample is transformed only when it comes
  // within reach of b's bounding sphere (both are exact culls: a sample within its radius plus
  // the margin of b's solid is within that of the sphere and of b's shape box).
  contactGroups_.clear();
  auto addGroup = [&](uint32_t ia, uint32_t ib, size_t first, float minGap) {
    if (bodyContacts_.size() == first) return;
    ContactGroup g;
    g.a = ia;
    g.b = ib;
    g.first = uint32_t(first);
    g.end = uint32_t(bodyContacts_.size());
    g.minGap = minGap;
    for (size_t k = first; k < bodyContacts_.size(); ++k)
      g.reachMax = std::max(g.reachMax, bodyContacts_[k].reach);
    g.xA = bodies_[ia].position;
    if (ib != kGround) g.xB = bodies_[ib].position;
    contactGroups_.push_back(g);
  };
  // The interior closest approach of each pair of cones of bodies i and j whose bounds (spheres,
  // then capsules) come within the margin (pairs: bit 8 p + q for primitive p of i, q of j), as a
  // contact each way: the interpolated sphere of i's cone at s against the tangent plane of j's
  // cone at t (into ij), and j's sphere at t against i's plane at s (into ji). Each plane is right
  // along its own cone's axis, and the two together hold the contact as it moves within the step
  // (one way only let the pile sink about twice as deep). The two are one closed form, solved once
  // in j's shape frame (both ways gave the same witness up to rounding).
  struct WitnessContact {
    glm::vec3 sampleLocal, anchor, normal;
    float sampleRadius, gap, reach;
    uint32_t feature;  // kFeatureWitness | (cone of i << 8) | cone of j
  };
  std::vector<WitnessContact> witnessesIJ, witnessesJI;
  auto coneWitnesses = [&](uint32_t i, uint32_t j, float margin, uint64_t pairs) {
    witnessesIJ.clear();
    witnessesJI.clear();
    const RigidBody &a = bodies_[i], &b = bodies_[j];
    const glm::quat toB = glm::conjugate(b.orientation);
    const glm::quat aToB = toB * a.orientation, bToA = glm::conjugate(aToB);
    const glm::vec3 aOriginInB = toB * (a.position - b.position) + b.localCenter;
    const std::vector<Primitive>&primsA = a.shape->primitives(), &primsB = b.shape->primitives();
    while (pairs != 0) {
      const uint32_t bit = uint32_t(std::countr_zero(pairs));
      const uint32_t pa = bit / 8, row = uint32_t(pairs >> (8 * pa)) & 0xffu;
      pairs &= ~(uint64_t(0xff) << (8 * pa));
      const Primitive& ca = primsA[pa];
      if (ca.kind != PrimitiveKind::RoundCone) continue;
      const Sphere la0{ca.corners[0].center - a.localCenter, ca.corners[0].radius};
      const Sphere la1{ca.corners[1].center - a.localCenter, ca.corners[1].radius};
      const Sphere a0{aToB * la0.center + aOriginInB, la0.radius};
      const Sphere a1{aToB * la1.center + aOriginInB, la1.radius};
      for (uint32_t rest = row; rest != 0; rest &= rest - 1) {
        const uint32_t pb = uint32_t(std::countr_zero(rest));
        const Primitive& cb = primsB[pb];
        if (cb.kind != PrimitiveKind::RoundCone) continue;
        ConeWitness w;
        if (!coneInteriorWitness(a0, a1, cb.corners[0], cb.corners[1], margin, &w) ||
            !(w.gap < margin))
          continue;
        const float ra = la0.radius + w.s * (la1.radius - la0.radius);
        const float rb = cb.corners[0].radius + w.t * (cb.corners[1].radius - cb.corners[0].radius);
        const glm::vec3 onAxisB =
            cb.corners[0].center + w.t * (cb.corners[1].center - cb.corners[0].center);
        const glm::vec3 onAxisA = a0.center + w.s * (a1.center - a0.center);
        const glm::vec3 centreA = la0.center + w.s * (la1.center - la0.center);
        witnessesIJ.push_back({centreA, onAxisB + rb * w.normal - b.localCenter, w.normal, ra,
                               w.gap, glm::length(onAxisA - b.localCenter),
                               kFeatureWitness | (pa << 8) | pb});
        // The same witness from j's side, in i's body frame (its origin is i's centre of mass).
        const glm::vec3 e = bToA * w.normal;
        witnessesJI.push_back({onAxisB - b.localCenter, centreA - ra * e, -e, rb, w.gap,
                               glm::length(onAxisB - aOriginInB),
                               kFeatureWitness | (pb << 8) | pa});
      }
    }
  };
  auto sampleAgainst = [&](uint32_t ia, uint32_t ib, float margin, uint32_t reachableB,
                           uint32_t reachableA, bool cornersOnly,
                           const std::vector<WitnessContact>& witnesses) {
    const RigidBody &a = bodies_[ia], &b = bodies_[ib];
    const Shape& shape = *b.shape;
    const glm::quat toB = glm::conjugate(b.orientation);
    const glm::quat aToB = toB * a.orientation;
    const glm::vec3 aOriginInB = toB * (a.position - b.position) + b.localCenter;
    const glm::vec3 bCenterInA = glm::conjugate(a.orientation) * (b.position - a.position);
    const float reachB = b.boundingRadius + margin;
    const Aabb box = shape.bounds();
    // For a small shape, the primitives that any sample of a can reach at all (a's bounding
    // sphere, grown by the margin, meets theirs), in index order; none: nothing to sample.
    const std::vector<Primitive>& prims = shape.primitives();
    const bool small = prims.size() <= kSmallShape;
    uint32_t candidates[kSmallShape];
    uint32_t candidateCount = 0;
    if (small) {
      const float reachA = a.boundingRadius + margin;
      for (uint32_t i = 0; i < prims.size(); ++i) {
        if (!(reachableB >> i & 1u)) continue;
        const Sphere& bs = prims[i].boundingSphere;
        glm::vec3 q = bs.center - aOriginInB;
        float r = reachA + bs.radius;
        if (glm::dot(q, q) < r * r) candidates[candidateCount++] = i;
      }
      if (candidateCount == 0) return;
    }
    RigidContact c;
    c.a = ia;
    c.b = ib;
    c.staticFriction = combineFriction(a.staticFriction, b.staticFriction);
    c.dynamicFriction = combineFriction(a.dynamicFriction, b.dynamicFriction);
    c.restitution = std::max(a.restitution, b.restitution);
    c.rollingResistance = a.rollingResistance + b.rollingResistance;
    // Samples whose primitives can reach nothing of b are skipped (see samplePrimitives).
    const bool masked = !a.samplePrimitives.empty() && reachableA != ~0u;
    const uint32_t sampleCount = cornersOnly ? a.cornerCount : uint32_t(a.samples.size());
    const size_t first = bodyContacts_.size();
    float minGap = INFINITY;
    // Sample s of a, at p in b's frame, against b's closest point cp.
    auto addSampleContact = [&](const Sphere& s, glm::vec3 p, const ClosestPoint& cp,
                                uint32_t feature) {
      c.feature = feature;
      c.sampleLocal = s.center;
      c.sampleRadius = s.radius;
      c.anchor = cp.point - b.localCenter;
      c.normal = cp.normal;
      c.gap = cp.distance - s.radius;
      c.reach = glm::length(p - b.localCenter);
      minGap = std::min(minGap, c.gap);
      bodyContacts_.push_back(c);
    };
    for (uint32_t k = 0; k < sampleCount; ++k) {
      if (k % RigidBody::kSampleGroup == 0) {
        if (masked && !(a.groupPrimitives[k / RigidBody::kSampleGroup] & reachableA)) {
          k += RigidBody::kSampleGroup - 1;
          continue;
        }
        const Sphere& g = a.sampleGroups[k / RigidBody::kSampleGroup];
        glm::vec3 off = g.center - bCenterInA;
        float r = reachB + g.radius;
        if (glm::dot(off, off) >= r * r) {
          k += RigidBody::kSampleGroup - 1;  // the whole run is out of reach
          continue;
        }
      }
      if (masked && !(a.samplePrimitives[k] & reachableA)) continue;
      const Sphere& s = a.samples[k];
      glm::vec3 off = s.center - bCenterInA;
      float r = reachB + s.radius;
      if (glm::dot(off, off) >= r * r) continue;
      glm::vec3 p = aToB * s.center + aOriginInB;
      float limit = s.radius + margin;
      if (p.x + limit < box.min.x || p.x - limit > box.max.x || p.y + limit < box.min.y ||
          p.y - limit > box.max.y || p.z + limit < box.min.z || p.z - limit > box.max.z)
        continue;
      ClosestPoint cp;
      if (cornersOnly) {
        // A corner sphere against each primitive of b within reach, not only the nearest: it
        // is the end of a's cones, and each pair of cones needs its own edge minimum (the
        // nearest primitive can change within the step, at a hub between two cones, say).
        // Two cones meeting at one of b's corner spheres both give that sphere's point when the
        // sample is nearest to it: the second would be the same constraint again (about 6% of
        // the pile's contacts), so it is dropped.
        const size_t firstOfSample = bodyContacts_.size();
        const float same2 = 1e-8f * s.radius * s.radius;
        for (uint32_t k2 = 0; k2 < candidateCount; ++k2) {
          const Primitive& prim = prims[candidates[k2]];
          const Sphere& bs = prim.boundingSphere;
          const glm::vec3 q = p - bs.center;
          const float reachPrim = limit + bs.radius;
          if (glm::dot(q, q) >= reachPrim * reachPrim) continue;
          cp = closest(prim, p);
          if (!(cp.distance < limit)) continue;
          bool repeated = false;
          for (size_t k3 = firstOfSample; k3 < bodyContacts_.size() && !repeated; ++k3) {
            // The same point with the same normal (at a crease, a deep sample can meet two
            // cones at one point with different normals: two constraints, both kept).
            const RigidContact& earlier = bodyContacts_[k3];
            const glm::vec3 apart = earlier.anchor - (cp.point - b.localCenter);
            repeated = glm::dot(apart, apart) <= same2 &&
                       glm::dot(earlier.normal, cp.normal) > 1.0f - 1e-6f;
          }
          if (!repeated) addSampleContact(s, p, cp, (k << 8) | candidates[k2]);
        }
        continue;
      }
      if (small ? !nearestSmall(shape, candidates, candidateCount, p, limit, &cp)
                : !nearestWithin(shape, p, limit, &cp, nullptr))
        continue;
      addSampleContact(s, p, cp, (k << 8) | kFeatureNearest);
    }
    // Between shapes without triangles the interior samples of a's segments are replaced by the
    // exact interior closest approach of each pair of cones (coneWitnesses below); the corner
    // spheres above (against each cone), both ways, hold every closest approach on an edge of
    // the pair's square.
    for (const WitnessContact& w : witnesses) {
      c.feature = w.feature;
      c.sampleLocal = w.sampleLocal;
      c.sampleRadius = w.sampleRadius;
      c.anchor = w.anchor;
      c.normal = w.normal;
      c.gap = w.gap;
      c.reach = w.reach;
      minGap = std::min(minGap, c.gap);
      bodyContacts_.push_back(c);
    }
    addGroup(ia, ib, first, minGap);
  };
  for (auto [i, j] : pairs) {
    RigidBody &bi = bodies_[i], &bj = bodies_[j];
    // A sleeping body touched by one that is really moving wakes up (its island follows).
    auto moving = [&](const RigidBody& b) {
      return (b.type == RigidBodyType::Dynamic && b.awake && b.sleepTime == 0.0f) ||
             (b.type == RigidBodyType::Kinematic && active(b));
    };
    if (bi.type == RigidBodyType::Dynamic && !bi.awake && moving(bj)) bi.awake = true;
    if (bj.type == RigidBodyType::Dynamic && !bj.awake && moving(bi)) bj.awake = true;
    const float margin = pairMargin(i, j);
    // Bounding spheres about the centres of mass apart by more than the margin: no sample of
    // either can come within it of the other (boxes overlapping on all three axes say less).
    glm::vec3 gap = bj.position - bi.position;
    float reach = bi.boundingRadius + bj.boundingRadius + margin;
    if (glm::dot(gap, gap) >= reach * reach) continue;
    // Between small shapes, the same test per primitive pair: a sample lies inside a primitive
    // of its body, so one within the margin of a primitive q of the other has a primitive whose
    // bounds come within the margin of q's: the bounding spheres, then for spheres and cones
    // the capsules (in the pile, 72% of the pairs of cones whose spheres meet have capsules
    // apart, the star's cones being long and thin). The masks keep, per side, the primitives
    // some primitive of the other side can reach (the spare keeps the cull conservative under
    // rounding, so the contacts found are the same as without it).
    uint32_t reachI = ~0u, reachJ = ~0u;
    uint64_t pairsIJ = 0;  // bit 8 p + q: primitive p of i, q of j within reach
    if (primFirst[i] != UINT32_MAX && primFirst[j] != UINT32_MAX) {
      static_assert(kSmallShape <= RigidBody::kMaskedPrimitives);
      reachI = reachJ = 0u;
      const uint32_t ci = uint32_t(bi.shape->primitives().size());
      const uint32_t cj = uint32_t(bj.shape->primitives().size());
      const float spare = 1e-5f + 1e-6f * (norm1(bi.position) + norm1(bj.position));
      for (uint32_t p = 0; p < ci; ++p) {
        const PrimBound& bp = primBounds[primFirst[i] + p];
        const Sphere& sp = bp.sphere;
        for (uint32_t q = 0; q < cj; ++q) {
          const PrimBound& bq = primBounds[primFirst[j] + q];
          const Sphere& sq = bq.sphere;
          glm::vec3 d = sq.center - sp.center;
          float r = sp.radius + sq.radius + margin + 1e-5f;
          if (!(glm::dot(d, d) < r * r)) continue;
          if (bp.capsule && bq.capsule) {
            const double rc = double(bp.radius + bq.radius + margin + spare);
            if (!(segmentDistance2(bp.axis0, bp.axis1, bq.axis0, bq.axis1) < rc * rc)) continue;
          }
          {
            reachI |= 1u << p;
            reachJ |= 1u << q;
            pairsIJ |= uint64_t(1) << (8 * p + q);
          }
        }
      }
      if (reachI == 0u) continue;
    }
    // Shapes of spheres and cones only (small ones): corner spheres both ways plus the exact
    // interior witnesses of cone pairs both ways, instead of every sample both ways.
    const bool exact =
        reachI != ~0u && bi.shape->mesh().triangles.empty() && bj.shape->mesh().triangles.empty();
    witnessesIJ.clear();
    witnessesJI.clear();
    if (exact) coneWitnesses(i, j, margin, pairsIJ);
    sampleAgainst(i, j, margin, reachJ, reachI, exact, witnessesIJ);
    sampleAgainst(j, i, margin, reachI, reachJ, exact, witnessesJI);
  }
  // Bodies against deforming colliders: the samples of the body against the collider's exact
  // distance at the end of the step (its shape now), like a cloth particle; the solver moves the
  // tangent plane back along the surface velocity to each substep's time.
  for (uint32_t k = 0; k < colliders_.size(); ++k) {
    const DeformingCollider& dc = colliders_[k];
    const Aabb cbox = expand(dc.shape->bounds(), dc.maxSurfaceSpeed * dt);
    for (uint32_t i = 0; i < n; ++i) {
      const RigidBody& b = bodies_[i];
      if (!b.movable() || !boxes[i].overlaps(expand(cbox, 0.5f * settings_.contactMargin)))
        continue;
      const float margin = settings_.contactMargin + travel[i] + dc.maxSurfaceSpeed * dt;
      const Aabb reach = expand(cbox, travel[i] + settings_.contactMargin);
      RigidContact c;
      c.a = i;
      c.b = kGround;
      c.collider = k;
      c.staticFriction = combineFriction(b.staticFriction, dc.staticFriction);
      c.dynamicFriction = combineFriction(b.dynamicFriction, dc.dynamicFriction);
      c.restitution = b.restitution;
      c.rollingResistance = b.rollingResistance + dc.rollingResistance;
      const size_t first = bodyContacts_.size();
      for (const Sphere& s : b.samples) {
        glm::vec3 p = b.toWorld(s.center);
        if (!expand(reach, s.radius).contains(p)) continue;
        ClosestPoint cp;
        uint32_t prim = 0;
        if (!nearestWithin(*dc.shape, p, s.radius + margin, &cp, &prim)) continue;
        c.sampleLocal = s.center;
        c.sampleRadius = s.radius;
        c.anchor = cp.point;
        c.normal = cp.normal;
        c.surfaceVelocity = dc.surfaceVelocity(prim, cp.point, cp.normal);
        c.gap = cp.distance - s.radius;
        bodyContacts_.push_back(c);
      }
      // The collider's own shape against the body's exact solid: the body's collision spheres
      // leave dips between them at its surface that a collider part thinner than their spacing
      // slides into (a rod crossed a 10 cm slab). Each primitive pair within the margin gives
      // its contacts (pair_query.h), as a body surface point (a sample of radius 0) against
      // the collider's surface plane there; where they repeat a sample's contact, the first one
      // corrected leaves the other resolved.
      colliderContacts_.clear();
      const ShapeInstance placed{b.shape.get(),
                                 {b.orientation, b.shapeToWorld(glm::vec3(0.0f)), 1.0f}};
      contacts(placed, ShapeInstance{dc.shape.get(), {}}, margin, colliderContacts_);
      const glm::quat toBody = glm::conjugate(b.orientation);
      for (const Contact& k2 : colliderContacts_) {
        c.sampleLocal = toBody * (k2.pointA - b.position);
        c.sampleRadius = 0.0f;
        c.anchor = k2.pointB;
        c.normal = -k2.normal;
        c.surfaceVelocity = dc.surfaceVelocity(k2.primitiveB, k2.pointB, c.normal);
        c.gap = -k2.depth;
        bodyContacts_.push_back(c);
      }
      // The surface moves within the step: these are evaluated in every substep (minGap 0).
      addGroup(i, kGround, first, 0.0f);
      if (bodyContacts_.size() > first) contactGroups_.back().deforming = true;
    }
  }
  if (settings_.groundPlane) {
    const glm::vec3 gn = settings_.groundNormal;
    for (uint32_t i = 0; i < n; ++i) {
      const RigidBody& b = bodies_[i];
      if (!b.movable()) continue;
      float margin = settings_.contactMargin + travel[i];
      RigidContact c;
      c.a = i;
      c.b = kGround;
      c.normal = gn;
      c.staticFriction = combineFriction(b.staticFriction, settings_.groundStaticFriction);
      c.dynamicFriction = combineFriction(b.dynamicFriction, settings_.groundDynamicFriction);
      c.restitution = std::max(b.restitution, settings_.groundRestitution);
      c.rollingResistance = b.rollingResistance + settings_.groundRollingResistance;
      const size_t first = bodyContacts_.size();
      float minGap = INFINITY;
      for (uint32_t k = 0; k < b.cornerCount; ++k) {
        const Sphere& s = b.samples[k];
        float height = glm::dot(gn, b.toWorld(s.center)) - settings_.groundHeight - s.radius;
        if (height >= margin) continue;
        c.feature = k << 8;
        c.sampleLocal = s.center;
        c.sampleRadius = s.radius;
        c.gap = height;
        minGap = std::min(minGap, height);
        bodyContacts_.push_back(c);
      }
      addGroup(i, kGround, first, minGap);
    }
  }
  carryFrictionReferences();
  for (RigidContact& c : bodyContacts_) {
    c.held = c.collider == kGround ? std::max(0.0f, -c.gap) : 0.0f;
    // Overlap left after this step's release: the body is still being eased out, whatever its
    // velocity says (the velocity solve caps the separation at maxSeparationSpeed, which can be
    // under the sleep threshold: a ball made 0.8 m into the ground fell asleep there, found in
    // review), so it may not fall asleep.
    if (c.held > settings_.maxDepenetrationSpeed * dt) {
      bodies_[c.a].sleepTime = 0.0f;
      if (c.b != kGround) bodies_[c.b].sleepTime = 0.0f;
    }
  }
  stats_.rigidContacts = uint32_t(bodyContacts_.size());
}

void PhysicsWorld::detectParticleContacts(float dt) {
  particleContacts_.clear();
  planeContacts_.clear();
  particleHints_.resize(cloths_.size());
  for (uint32_t ci = 0; ci < cloths_.size(); ++ci) {
    Cloth& cloth = cloths_[ci];
    const Particles& ps = cloth.particles;
    std::vector<ParticleHint>& hints = particleHints_[ci];
    hints.resize(ps.size());
    Aabb clothBox;
    float maxSpeed = 0.0f;
    for (size_t i = 0; i < ps.size(); ++i) {
      clothBox.grow(ps.position[i]);
      maxSpeed = std::max(maxSpeed, glm::length(ps.velocity[i]));
    }
    clothBox = expand(clothBox, cloth.radius + settings_.contactMargin + maxSpeed * dt);
    // Bodies and colliders near the cloth at all, with their own travel bound and their world
    // box computed once here rather than per particle.
    struct Near {
      uint32_t index;
      float travel;
      Aabb box;
    };
    std::vector<Near> nearBodies;
    for (uint32_t bi = 0; bi < bodies_.size(); ++bi) {
      const RigidBody& b = bodies_[bi];
      float travel = 0.0f;
      if (b.type != RigidBodyType::Static)
        travel =
            (glm::length(b.linearVelocity) + glm::length(b.angularVelocity) * b.boundingRadius) *
            dt;
      Aabb box = b.worldBounds();
      if (expand(box, travel).overlaps(clothBox)) nearBodies.push_back({bi, travel, box});
    }
    std::vector<uint32_t> nearColliders;
    for (uint32_t k = 0; k < colliders_.size(); ++k)
      if (expand(colliders_[k].shape->bounds(), colliders_[k].maxSurfaceSpeed * dt)
              .overlaps(clothBox))
        nearColliders.push_back(k);
    const float groundStatic =
        combineFriction(cloth.staticFriction, settings_.groundStaticFriction);
    const float groundDynamic =
        combineFriction(cloth.dynamicFriction, settings_.groundDynamicFriction);

    // Particles in chunks of consecutive indices (neighbours on a grid or a well-ordered mesh):
    // each chunk gathers, per near body or collider, the primitives whose boxes come within
    // reach of it with one tree query, and its particles search only those.
    constexpr uint32_t kChunk = 8;
    bodyCandidates_.resize(std::max(bodyCandidates_.size(), nearBodies.size()));
    colliderCandidates_.resize(std::max(colliderCandidates_.size(), nearColliders.size()));
    const uint32_t count = uint32_t(ps.size());
    auto reachOf = [&](uint32_t i) {
      return cloth.radius + settings_.contactMargin + glm::length(ps.velocity[i]) * dt;
    };
    for (uint32_t first = 0; first < count; first += kChunk) {
      const uint32_t last = std::min(first + kChunk, count);
      for (size_t k = 0; k < nearBodies.size(); ++k) {
        const Near& nb = nearBodies[k];
        const RigidBody& b = bodies_[nb.index];
        std::vector<uint32_t>& candidates = bodyCandidates_[k];
        candidates.clear();
        Aabb chunk;
        float reach = 0.0f;
        for (uint32_t i = first; i < last; ++i) {
          float limit = reachOf(i) + nb.travel;
          if (!expand(nb.box, limit).contains(ps.position[i])) continue;
          chunk.grow(b.worldToShape(ps.position[i]));
          reach = std::max(reach, limit);
        }
        if (chunk.min.x > chunk.max.x) continue;  // no particle near this body
        b.shape->bvh().queryBox(expand(chunk, reach),
                                [&](uint32_t item) { candidates.push_back(item); });
      }
      for (size_t k = 0; k < nearColliders.size(); ++k) {
        const DeformingCollider& dc = colliders_[nearColliders[k]];
        std::vector<uint32_t>& candidates = colliderCandidates_[k];
        candidates.clear();
        Aabb chunk;
        float reach = 0.0f;
        for (uint32_t i = first; i < last; ++i) {
          chunk.grow(ps.position[i]);
          reach = std::max(reach, reachOf(i) + dc.maxSurfaceSpeed * dt);
        }
        dc.shape->bvh().queryBox(expand(chunk, reach),
                                 [&](uint32_t item) { candidates.push_back(item); });
      }

      for (uint32_t i = first; i < last; ++i) {
        glm::vec3 x = ps.position[i];
        const float speed = glm::length(ps.velocity[i]);
        float reach = reachOf(i);
        ParticleHint& hint = hints[i];
        if (settings_.groundPlane &&
            glm::dot(settings_.groundNormal, x) - settings_.groundHeight < reach)
          planeContacts_.push_back(
              {ci, i, settings_.groundNormal,
               settings_.groundHeight - glm::dot(settings_.groundNormal, cloth.scratchOrigin),
               groundStatic, groundDynamic});
        ParticleContact c;
        c.cloth = ci;
        c.particle = i;
        for (size_t k = 0; k < nearBodies.size(); ++k) {
          const Near& nb = nearBodies[k];
          if (bodyCandidates_[k].empty()) continue;
          RigidBody& b = bodies_[nb.index];
          float limit = reach + nb.travel;
          if (!expand(nb.box, limit).contains(x)) continue;
          ClosestPoint cp;
          uint32_t prim = UINT32_MAX;
          uint32_t guess = hint.body == nb.index ? hint.bodyPrimitive : UINT32_MAX;
          if (!nearestAmong(*b.shape, bodyCandidates_[k], b.worldToShape(x), limit, &cp, &prim,
                            guess))
            continue;
          hint.body = nb.index;
          hint.bodyPrimitive = prim;
          float mus = combineFriction(cloth.staticFriction, b.staticFriction);
          float mud = combineFriction(cloth.dynamicFriction, b.dynamicFriction);
          if (b.type == RigidBodyType::Static) {
            glm::vec3 n = b.orientation * cp.normal;
            planeContacts_.push_back(
                {ci, i, n, glm::dot(n, b.shapeToWorld(cp.point) - cloth.scratchOrigin), mus, mud});
            continue;
          }
          c.kind = ParticleContact::Kind::Body;
          c.index = nb.index;
          c.anchor = cp.point - b.localCenter;
          c.normal = cp.normal;
          c.staticFriction = mus;
          c.dynamicFriction = mud;
          particleContacts_.push_back(c);
          if (b.type == RigidBodyType::Dynamic && !b.awake && speed > settings_.sleepLinearSpeed)
            b.awake = true;
        }
        for (size_t k = 0; k < nearColliders.size(); ++k) {
          if (colliderCandidates_[k].empty()) continue;
          uint32_t ki = nearColliders[k];
          const DeformingCollider& dc = colliders_[ki];
          float limit = reach + dc.maxSurfaceSpeed * dt;
          ClosestPoint cp;
          uint32_t prim = 0;
          uint32_t guess = hint.collider == ki ? hint.colliderPrimitive : UINT32_MAX;
          if (!nearestAmong(*dc.shape, colliderCandidates_[k], x, limit, &cp, &prim, guess))
            continue;
          hint.collider = ki;
          hint.colliderPrimitive = prim;
          c.kind = ParticleContact::Kind::Deforming;
          c.index = ki;
          c.anchor = cp.point;
          c.normal = cp.normal;
          c.surfaceVelocity = dc.surfaceVelocity(prim, cp.point, cp.normal);
          c.staticFriction = combineFriction(cloth.staticFriction, dc.staticFriction);
          c.dynamicFriction = combineFriction(cloth.dynamicFriction, dc.dynamicFriction);
          particleContacts_.push_back(c);
        }
      }
    }
  }
  stats_.particleContacts = uint32_t(particleContacts_.size() + planeContacts_.size());
}

// A contact that touched in the last step and was not found apart since (referenced: sticking,
// or the pose of its last slide; a contact of a group skipped throughout never touched) and is
// found again between the same features keeps its static friction reference, instead of taking
// a new one at its first correction in this step. With a new one each step, the slip that a step's
// Gauss-Seidel pass left was never undone and added up: the resting stacks crept, and the 1000-body
// pile slumped at about 3 mm/s 15 s after the drop and never fell asleep. Not carried: a contact
// whose normal turned (it slid to another place of the feature), one whose bodies turned since the
// reference (rolling: the body point at the contact is another one; 0.02 rad), and contacts with
// deforming colliders (their surface velocity, which the reference moves with, is the step's own).
void PhysicsWorld::carryFrictionReferences() {
  if (carried_.empty()) return;
  const float kMaxTurn = 0.02f;
  // Neither body turned much since orientations @p qa and @p qb (qb unread against the ground).
  auto turnedLittle = [&](const ContactGroup& g, const glm::quat& qa, const glm::quat& qb) {
    return turnSince(bodies_[g.a].orientation, qa) < kMaxTurn &&
           (g.b == kGround || turnSince(bodies_[g.b].orientation, qb) < kMaxTurn);
  };
  for (const ContactGroup& g : contactGroups_) {
    if (g.deforming) continue;
    // Last step's references of this body pair (or body and ground), a run of carried_.
    auto [from, to] = std::equal_range(carried_.begin(), carried_.end(), CarriedReference{g.a, g.b},
                                       [](const CarriedReference& x, const CarriedReference& y) {
                                         return std::tie(x.a, x.b) < std::tie(y.a, y.b);
                                       });
    if (from == to) continue;
    for (uint32_t ci = g.first; ci < g.end; ++ci) {
      RigidContact& c = bodyContacts_[ci];
      const auto o =
          std::find_if(from, to, [&](const CarriedReference& r) { return r.feature == c.feature; });
      if (o == to || !(glm::dot(o->normal, c.normal) > 0.999f) ||
          !turnedLittle(g, o->refQA, o->refQB))
        continue;
      c.refXA = o->refXA;
      c.refQA = o->refQA;
      c.refXB = o->refXB;
      c.refQB = o->refQB;
      c.referenced = true;
      // Rolling resistance's reference likewise (a body held on a slope crept about 0.5 mm/s
      // with it taken anew each step: the hold's residual of each step stayed).
      if (o->rolled && turnedLittle(g, o->rollQA, o->rollQB)) {
        c.rollQA = o->rollQA;
        c.rollQB = o->rollQB;
        c.rollReferenced = true;
      }
    }
  }
}

// Müller et al. 2020, Algorithm 2, lines 4-12 (with the gyroscopic term of eq. 15).
void PhysicsWorld::integrateBodies(float h) {
  for (RigidBody& b : bodies_) {
    b.previousPosition = b.position;
    b.previousOrientation = b.orientation;
    b.substepMove = glm::vec3(0.0f);
    if (b.type == RigidBodyType::Static) continue;
    if (b.type == RigidBodyType::Dynamic) {
      if (!b.awake) continue;
      b.linearVelocity += h * settings_.gravity;
      b.linearVelocity *= 1.0f / (1.0f + h * b.linearDamping);
      b.linearVelocity = clampLength(b.linearVelocity, settings_.maxLinearSpeed);
      // The gyroscopic term in body axes, where the inertia is constant: R (I^-1 (wl x I wl))
      // with wl = R^T w is the world-frame term, for three products instead of two world
      // inertia tensors.
      glm::mat3 r = glm::mat3_cast(b.orientation);
      glm::vec3 wl = glm::transpose(r) * b.angularVelocity;
      wl += h * (b.inverseInertiaLocal * -glm::cross(wl, b.inertiaLocal * wl));
      glm::vec3 w = r * wl;
      w *= 1.0f / (1.0f + h * b.angularDamping);
      b.angularVelocity = clampLength(w, settings_.maxAngularSpeed);
    }
    b.substepMove = h * b.linearVelocity;
    b.position += b.substepMove;
    glm::vec3 w = b.angularVelocity;
    const float turn = h * glm::length(w);  // once per body: the exact norm is affordable
    b.sweptDistance += h * glm::length(b.linearVelocity) + turn * b.boundingRadius;
    b.sweptAngle += turn;
    glm::quat dq(0.0f, w.x, w.y, w.z);
    b.orientation = glm::normalize(b.orientation + (0.5f * h) * (dq * b.orientation));
  }
}

void PhysicsWorld::refreshInverseInertia() {
  // R I^-1 R^T is a function of the orientation and of movable() alone: a body whose orientation
  // did not change since the last refresh (asleep, not turning) keeps its matrix, bit for bit
  // the one that recomputing would give.
  inverseInertia_.resize(bodies_.size());
  inertiaKey_.resize(bodies_.size(), {~0u, ~0u, ~0u, ~0u});
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const RigidBody& b = bodies_[i];
    const glm::quat q = b.orientation;
    // Compared bit for bit (an orientation is never 0, 0, 0, 0; the first key is a NaN).
    const glm::uvec4 key =
        b.movable() ? glm::uvec4(std::bit_cast<uint32_t>(q.x), std::bit_cast<uint32_t>(q.y),
                                 std::bit_cast<uint32_t>(q.z), std::bit_cast<uint32_t>(q.w))
                    : glm::uvec4(0u);
    if (key == inertiaKey_[i]) continue;
    inertiaKey_[i] = key;
    inverseInertia_[i] = b.inverseInertiaWorld();
  }
}

void PhysicsWorld::solveBodyContacts(float h, float remaining) {
  const glm::mat3 zeroInertia(0.0f);
  const glm::vec3 gn = settings_.groundNormal;
  // The end of this substep since the step start, and how much of an overlap found at detection
  // may be taken out by then.
  const float end = settings_.timeStep - remaining;
  const float released = settings_.maxDepenetrationSpeed * end;
  for (ContactGroup& g : contactGroups_) {
    g.solved = false;
    RigidBody& a = bodies_[g.a];
    RigidBody* b = g.b == kGround ? nullptr : &bodies_[g.b];
    if (!a.movable() && !(b && b->movable())) continue;
    // The bound of ContactGroup since its snapshot; the whole group is skipped when it cannot
    // have closed the smallest gap, each contact when it cannot have closed that contact's. The
    // 0.1 mm spare covers rounding in d (1e-5 m was measured too little in the 1000-body pile,
    // once in 120 steps), so a skip never hides a positive depth: the result is the same as
    // evaluating it.
    glm::vec3 moved = a.position - g.xA;
    if (b) moved -= b->position - g.xB;
    const float tB = g.carryTurn + (b ? b->sweptAngle - g.turnB : 0.0f);
    const float m = g.carry + glm::length(moved) + a.boundingRadius * (a.sweptAngle - g.turnA);
    if (!g.deforming && g.minGap > 0.0f && m + (g.reachMax + m) * tB + 1e-4f < g.minGap) continue;
    const float sweptA0 = a.sweptDistance, sweptB0 = b ? b->sweptDistance : 0.0f;
    const float turnB0 = b ? b->sweptAngle : 0.0f;
    float lowest = INFINITY, reachMax = 0.0f, staticBudget = 0.0f;
    // Each contact measured at the bodies' pose now and corrected at once, one after the other
    // (Gauss-Seidel, Müller et al. 2020, Algorithm 2). Mass splitting within the group (Tonge et
    // al. 2012: each of k contacts 1/k of its correction at the group's starting pose, then the
    // rest one after the other) was needed while static friction undid the slip of a substep
    // only: the first contact of a resting face lifted the body off the others and carried the
    // load and the friction alone, and a star on the ground kept spinning. With the slip taken
    // over the substeps since the contact's reference (below) it is not
    // (FrictionBrakesAStarSpinningOnTheGround passes without it), the pile sinks less without
    // it, and each contact is measured once.
    // The depth of contact c at the bodies' pose now, with its normal and points on a and b.
    auto depth = [&](RigidContact& c, glm::vec3& n, glm::vec3& p1, glm::vec3& p2) {
      const bool deforming = c.collider != kGround;
      const glm::vec3 centre = a.toWorld(c.sampleLocal);
      if (b) {
        n = b->orientation * c.normal;
        p2 = b->toWorld(c.anchor);
        c.reach = glm::length(centre - b->position);
      } else if (deforming) {
        // The deforming surface moves linearly to where it is at the end of the step.
        n = c.normal;
        p2 = c.anchor - remaining * c.surfaceVelocity;
      } else {
        n = gn;
      }
      p1 = centre - c.sampleRadius * n;
      if (!b && !deforming) p2 = p1 - (glm::dot(gn, p1) - settings_.groundHeight) * gn;
      return glm::dot(p2 - p1, n);
    };
    for (uint32_t ci = g.first; ci < g.end; ++ci) {
      RigidContact& c = bodyContacts_[ci];
      c.lambda = 0.0f;
      const bool deforming = c.collider != kGround;
      if (c.gap > 0.0f && !deforming) {
        // The bound since the snapshot plus what this visit's corrections moved the bodies.
        const float mNow =
            m + (a.sweptDistance - sweptA0) + (b ? b->sweptDistance - sweptB0 : 0.0f);
        const float tNow = tB + (b ? b->sweptAngle - turnB0 : 0.0f);
        const float closure = mNow + (c.reach + mNow) * tNow + 1e-4f;
        if (closure < c.gap) {
          c.referenced = c.rollReferenced = false;
          c.gap -= closure;
          c.reach += mNow;
          lowest = std::min(lowest, c.gap);
          reachMax = std::max(reachMax, c.reach);
          continue;
        }
      }
      glm::vec3 n, p1, p2(0.0f);
      const float d = depth(c, n, p1, p2);
      c.gap = -d;
      lowest = std::min(lowest, c.gap);
      reachMax = std::max(reachMax, c.reach);
      if (!(d > 0.0f)) {
        c.referenced = c.rollReferenced = false;
        continue;
      }
      // What is left of the overlap found at detection by the end of this substep, released at
      // maxDepenetrationSpeed, stays: corrected at once, a star created 10 cm into the ground
      // turned about that corner at 98 rad/s and flew 5 m high (the velocity solve caps the
      // corner's normal speed, not the turn). Depth that the step's own motion adds is corrected
      // in full, as before.
      const float dc = d - std::max(0.0f, c.held - released);
      if (!(dc > 0.0f)) {
        c.touched = true;
        continue;
      }
      c.n = n;
      c.rA = p1 - a.position;
      c.rB = b ? p2 - b->position : glm::vec3(0.0f);
      const glm::mat3& iA = inverseInertia_[c.a];
      const glm::mat3& iB = b ? inverseInertia_[c.b] : zeroInertia;
      // Only restitution reads it (solveBodyVelocities: e = 0 ignores it).
      c.vnBefore = 0.0f;
      if (c.restitution > 0.0f) {
        const glm::vec3 vB = b           ? pointVelocity(*b, c.rB)
                             : deforming ? c.surfaceVelocity
                                         : glm::vec3(0.0f);
        c.vnBefore = glm::dot(n, pointVelocity(a, c.rA) - vB);
      }
      const Lever nA = lever(a, iA, c.rA, n), nB = b ? lever(*b, iB, c.rB, n) : Lever{};
      c.turnA = nA.turn;
      c.turnB = nB.turn;
      c.wN = nA.w + nB.w;
      if (!(c.wN > 0.0f)) continue;
      // The first correction of this touch (the first in the step of a contact that nothing was
      // carried for, or the first since the contact was last found apart): its static friction's
      // reference is the bodies' pose at the start of this substep (from the start of the step, a
      // contact first touching late in it counted the flight before as slip and threw a landing
      // body back: a slab landing at 0.5 m/s ended at -2.5 m/s, found in review).
      if (!c.referenced) c.refer(a, b, true, end - h);
      const float lambda = dc / c.wN;
      applyPositionImpulse(a, nA, lambda);
      if (b) applyPositionImpulse(*b, nB, -lambda);
      c.lambda = lambda;
      staticBudget += c.staticFriction * lambda;
      c.touched = true;
      g.solved = true;
    }
    // Rolling resistance, before the contact's static friction: the bodies' relative turn about
    // axes in the contact plane since its reference (RigidContact::rollQA) is undone, as far as the
    // lever arm times the contact's normal multiplier allows (a torque of arm x normal force over
    // the substep; h squared in both multipliers). Static friction then brings the contact point
    // back, so a body held by both returns to the reference pose: a ball of radius R stays put
    // on a slope below atan(arm / R), and rolling is slowed by the full torque (5/7 g arm / R for
    // a solid ball on flat ground). Done in the velocity solve instead, the turn that static
    // friction makes of each substep's slip was left, and a ball on a 2-degree slope held by a
    // 5 mm arm crept at 1.4 mm/s. The ground and deforming colliders do not turn.
    auto holdRolling = [&](RigidContact& c, const glm::mat3& iA, const glm::mat3& iB) {
      if (!c.rollReferenced) c.referRolling(a, b, true);
      glm::quat turn = a.orientation * glm::conjugate(c.rollQA);
      if (b) turn = turn * glm::conjugate(b->orientation * glm::conjugate(c.rollQB));
      // Small-angle rotation vector of the turn (either sign of the quaternion).
      const glm::vec3 theta = (turn.w < 0.0f ? -2.0f : 2.0f) * glm::vec3(turn.x, turn.y, turn.z);
      const glm::vec3 tt = theta - glm::dot(theta, c.n) * c.n;
      const float len = glm::length(tt);
      if (!(len > 1e-9f)) return;
      const glm::vec3 u = tt / len;
      const glm::vec3 turnA = iA * u, turnB = iB * u;
      const float k = glm::dot(u, turnA) + glm::dot(u, turnB);
      if (!(k > 0.0f)) return;
      const float need = len / k, hold = c.rollingResistance * c.lambda;
      const float l = std::min(need, hold);
      if (a.movable()) moveAndTurn(a, glm::vec3(0.0f), -l * turnA);
      if (b && b->movable()) moveAndTurn(*b, glm::vec3(0.0f), l * turnB);
      // Rolling: the pose now is the reference from here on, so that a body that stops is held
      // where it stops, not turned back to where it started rolling.
      if (need > hold) c.referRolling(a, b, false);
    };
    for (uint32_t ci = g.first; ci < g.end; ++ci) {
      RigidContact& c = bodyContacts_[ci];
      if (!(c.lambda > 0.0f)) continue;
      const bool deforming = c.collider != kGround;
      const glm::vec3 n = c.n;
      const glm::mat3& iA = inverseInertia_[c.a];
      const glm::mat3& iB = b ? inverseInertia_[c.b] : zeroInertia;
      // Static friction (section 3.5), after the group's normal corrections: undo the relative
      // tangential motion of the contact points while the needed multiplier stays within the
      // friction cone. The motion is taken since the reference (the contact's first touch, in this
      // step or carried from an earlier one, or its last substep of sliding), not since the start
      // of the substep: what the other contacts' corrections pushed a sticking point along in the
      // substeps since (the normal corrections of a body's other contacts, say) is undone too,
      // where per substep it stayed and added up to a creep (three stars dropped on one another: a
      // body still moving after 5 s in 76 of 120 drops, 16 now). The body point at rA now (R localA
      // = rA, so no turn is needed) against where that body point was at the reference (a deforming
      // surface moved v_surface times the time since).
      if (c.rollingResistance > 0.0f) holdRolling(c, iA, iB);
      const glm::vec3 rA = c.rA, rB = c.rB;
      const glm::vec3 localA = glm::conjugate(a.orientation) * rA;
      const glm::vec3 movedA = (a.position + rA) - (c.refXA + c.refQA * localA);
      glm::vec3 movedB(0.0f);
      if (b) {
        const glm::vec3 localB = glm::conjugate(b->orientation) * rB;
        movedB = (b->position + rB) - (c.refXB + c.refQB * localB);
      } else if (deforming) {
        movedB = (end - c.refTime) * c.surfaceVelocity;
      }
      const glm::vec3 dp = movedA - movedB;
      const glm::vec3 dpt = dp - glm::dot(dp, n) * n;
      const float len = glm::length(dpt);
      if (len <= 1e-9f) continue;
      const glm::vec3 t = dpt / len;
      const Lever tA = lever(a, iA, rA, t), tB = b ? lever(*b, iB, rB, t) : Lever{};
      const float lambdaT = len / (tA.w + tB.w);
      // The friction cone is the group's (Coulomb over the contact patch): the contacts stick
      // while the multipliers they need add up to no more than mu_s times the group's normal
      // multipliers in this substep. Contact by contact (mu_s times its own), a resting body
      // slid: Gauss-Seidel leaves most of the normal correction to the first contacts, while
      // the first one to stick has to stop the whole body, so each one's share fell short; a
      // slab made at rest on a 20-degree incline crept 39 mm in 5 s and at 25 degrees slid away
      // (mu_s 0.6 holds to 31), and a star on a 16-degree static slab crept in 6 of 20 drops.
      if (lambdaT < staticBudget) {
        applyPositionImpulse(a, tA, -lambdaT);
        if (b) applyPositionImpulse(*b, tB, lambdaT);
        staticBudget -= lambdaT;
      } else {
        // Sliding: the points that meet now are the reference from here on, so that a contact
        // that sticks later undoes only the slip since (all of it at once, from the first
        // touch, threw a landing slab back at up to half its speed).
        c.refer(a, b, false, end);
      }
    }
    g.xA = a.position;
    g.turnA = a.sweptAngle;
    if (b) {
      g.xB = b->position;
      g.turnB = b->sweptAngle;
    }
    g.carry =
        g.solved ? (a.sweptDistance - sweptA0) + (b ? b->sweptDistance - sweptB0 : 0.0f) : 0.0f;
    g.carryTurn = g.solved && b ? b->sweptAngle - turnB0 : 0.0f;
    g.minGap = g.deforming ? 0.0f : lowest;
    g.reachMax = reachMax;
  }
}

void PhysicsWorld::solveParticleContacts(float h, float remaining) {
  const glm::mat3 zeroInertia(0.0f);
  // Fixed planes first: the particle alone moves (w_P lambda = d), friction as below.
  for (const PlaneContact& c : planeContacts_) {
    Cloth& cloth = cloths_[c.cloth];
    glm::vec4& x4 = cloth.scratch[c.particle];
    if (x4.w == 0.0f) continue;
    glm::vec3 x(x4);  // relative to cloth.scratchOrigin, as the plane's offset
    const glm::vec3 n = c.normal;
    float d = cloth.radius - (glm::dot(x, n) - c.offset);
    if (!(d > 0.0f)) continue;
    x += d * n;
    glm::vec3 rel = x - glm::vec3(cloth.scratchPrevious[c.particle]);
    glm::vec3 relT = rel - glm::dot(rel, n) * n;
    float len2 = glm::dot(relT, relT);
    if (len2 > 1e-24f) {
      float mus = c.staticFriction * d;
      if (len2 < mus * mus) {
        x -= relT;
      } else {
        float len = std::sqrt(len2);
        x -= relT * std::min(c.dynamicFriction * d / len, 1.0f);
      }
    }
    x4 = glm::vec4(x, x4.w);
  }
  for (const ParticleContact& c : particleContacts_) {
    Cloth& cloth = cloths_[c.cloth];
    glm::vec4& x4 = cloth.scratch[c.particle];
    const float wP = x4.w;
    glm::vec3 x(x4);
    // Written back on every path out of this iteration.
    struct WriteBack {
      glm::vec4& to;
      glm::vec3& from;
      ~WriteBack() { to = glm::vec4(from, to.w); }
    } writeBack{x4, x};
    RigidBody* body = c.kind == ParticleContact::Kind::Body ? &bodies_[c.index] : nullptr;
    glm::vec3 n, surface, surfaceMoved;
    if (body) {
      n = body->orientation * c.normal;
      surface = body->toWorld(c.anchor);
      surfaceMoved = surface - (body->previousPosition + body->previousOrientation * c.anchor);
    } else {
      // The deforming surface moves linearly to where it is at the end of the step.
      n = c.normal;
      surface = c.anchor - remaining * c.surfaceVelocity;
      surfaceMoved = h * c.surfaceVelocity;
    }
    // x is relative to cloth.scratchOrigin, so the surface point is taken there too.
    float d = cloth.radius - glm::dot(x - (surface - cloth.scratchOrigin), n);
    if (!(d > 0.0f)) continue;
    glm::vec3 r = body ? surface - body->position : glm::vec3(0.0f);
    const glm::mat3& iB = body ? inverseInertia_[c.index] : zeroInertia;
    float wB = body ? generalizedInverseMass(*body, iB, r, n) : 0.0f;
    if (!(wP + wB > 0.0f)) continue;
    float lambda = d / (wP + wB);
    x += (wP * lambda) * n;
    if (body) applyPositionImpulse(*body, iB, r, -lambda * n);
    // Friction relative to the surface's own motion over the substep (Macklin et al. 2014,
    // eq. 24-25): static below mu_s d, else kinetic, capped at the whole tangential slip.
    glm::vec3 rel = (x - glm::vec3(cloth.scratchPrevious[c.particle])) - surfaceMoved;
    glm::vec3 relT = rel - glm::dot(rel, n) * n;
    float len = glm::length(relT);
    if (len <= 1e-12f) continue;
    glm::vec3 corr =
        len < c.staticFriction * d ? relT : relT * std::min(c.dynamicFriction * d / len, 1.0f);
    glm::vec3 t = relT / len;
    float wT = wP + (body ? generalizedInverseMass(*body, iB, r, t) : 0.0f);
    glm::vec3 impulse = corr / wT;
    x -= wP * impulse;
    if (body) applyPositionImpulse(*body, iB, r, impulse);
  }
}

// Algorithm 2, lines 15-19: velocities from the pose change over the substep.
void PhysicsWorld::updateBodyVelocities(float h) {
  const float invH = 1.0f / h;
  for (RigidBody& b : bodies_) {
    if (!b.movable()) continue;
    // From the summed moves, not position - previousPosition: 1 km from the origin a float
    // position steps by 6e-5 m, a velocity so derived by 0.037 m/s at 600 substeps a second,
    // and a slab sliding from 1 m/s there never stopped (BodyFarFromTheOriginMovesAsNearIt).
    b.linearVelocity = clampLength(b.substepMove * invH, settings_.maxLinearSpeed);
    glm::quat dq = b.orientation * glm::conjugate(b.previousOrientation);
    glm::vec3 w = 2.0f * invH * glm::vec3(dq.x, dq.y, dq.z);
    b.angularVelocity = clampLength(dq.w >= 0.0f ? w : -w, settings_.maxAngularSpeed);
  }
}

// Section 3.6: restitution and dynamic friction on contacts active in this substep, the normal
// first. Friction is capped on the impulse, mu times the contact's normal impulse (lambda / h of
// the position solve plus the push of this solve's normal correction), and turned into a
// velocity change through the tangential effective mass, so contacts that share a load (the
// corners of a resting face) share its friction too. The position solve's multipliers carry only
// about 0.95 of a resting body's weight (one Gauss-Seidel pass); capped on them alone (friction
// first, as before), a slab sliding from 1 m/s went 5.7% too far on flat ground and 18% too far
// down a 15-degree slope (mu 0.4); now 0.6% and 0.9% (benchmarks/README.md). While the friction
// references were renewed every step this made the resting stacks creep more (14 -> 27-43 of
// 120 moving); carried over (carryFrictionReferences), none of 240 moves either way.
void PhysicsWorld::solveBodyVelocities(float h) {
  const glm::mat3 zeroInertia(0.0f);
  const float restThreshold = 2.0f * glm::length(settings_.gravity) * h;
  for (const ContactGroup& g : contactGroups_) {
    if (!g.solved) continue;
    for (uint32_t ci = g.first; ci < g.end; ++ci) {
      RigidContact& c = bodyContacts_[ci];
      if (!(c.lambda > 0.0f)) continue;
      RigidBody& a = bodies_[c.a];
      RigidBody* b = c.b == kGround ? nullptr : &bodies_[c.b];
      const glm::mat3& iA = inverseInertia_[c.a];
      const glm::mat3& iB = b ? inverseInertia_[c.b] : zeroInertia;
      // An impulse j dir on a (and -j dir on b), with their levers for dir.
      auto apply = [&](const Lever& onA, const Lever& onB, float j) {
        applyVelocityImpulse(a, onA, j);
        if (b) applyVelocityImpulse(*b, onB, -j);
      };
      auto relative = [&] {
        glm::vec3 vB = b                       ? pointVelocity(*b, c.rB)
                       : c.collider != kGround ? c.surfaceVelocity
                                               : glm::vec3(0.0f);
        return pointVelocity(a, c.rA) - vB;
      };
      const glm::vec3 n = c.n;
      float e = std::abs(c.vnBefore) <= restThreshold ? 0.0f : c.restitution;
      float vn = glm::dot(n, relative());
      // Up to the restitution target, and down to it only from above the separation speed
      // limit: a contact impulse that pulls the bodies together (a resting corner that the
      // body's turn lifts, set back to vn = 0) turned bodies about their other contacts, and
      // resting stacks crept (when introduced: three stars dropped on one another, a body still
      // moving after 5 s in 37 of 120 drops with the target alone, 17 with the limit; the
      // pile's median speed at 10 s 5.3 -> 3.6 mm/s); the limit takes the push-out of an overlap
      // down to it (without it bodies created overlapping flew apart, energy grew).
      const float target = std::max(-e * c.vnBefore, 0.0f);
      const float ceiling = std::max(target, settings_.maxSeparationSpeed);
      const float dvn = vn < target ? target - vn : vn > ceiling ? ceiling - vn : 0.0f;
      float push = 0.0f;  // the normal impulse of this correction, when it pushes apart
      if (c.wN > 0.0f && dvn != 0.0f) {
        const float j = dvn / c.wN;
        apply(Lever{n, c.turnA, 0.0f}, Lever{n, c.turnB, 0.0f}, j);
        push = std::max(0.0f, j);
      }
      const glm::vec3 v = relative();
      const glm::vec3 vt = v - glm::dot(n, v) * n;
      const float vtl = glm::length(vt);
      if (vtl > 1e-9f) {
        const glm::vec3 t = vt / vtl;
        const Lever tA = lever(a, iA, c.rA, t), tB = b ? lever(*b, iB, c.rB, t) : Lever{};
        const float w = tA.w + tB.w;
        if (w > 0.0f) apply(tA, tB, -std::min(c.dynamicFriction * (c.lambda / h + push), vtl / w));
      }
    }
  }
}

void PhysicsWorld::updateSleep(float dt) {
  const size_t n = bodies_.size();
  const float lin2 = settings_.sleepLinearSpeed * settings_.sleepLinearSpeed;
  const float ang2 = settings_.sleepAngularSpeed * settings_.sleepAngularSpeed;
  for (RigidBody& b : bodies_) {
    if (b.type != RigidBodyType::Dynamic || !b.awake) continue;
    // Last line of defence: a state that went non-finite restarts at rest where it was.
    if (!finite(b.position) || !std::isfinite(b.orientation.w) || !finite(b.linearVelocity) ||
        !finite(b.angularVelocity)) {
      b.position = finite(b.previousPosition) ? b.previousPosition : glm::vec3(0.0f);
      b.orientation = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      b.linearVelocity = b.angularVelocity = glm::vec3(0.0f);
    }
    bool slow = glm::dot(b.linearVelocity, b.linearVelocity) < lin2 &&
                glm::dot(b.angularVelocity, b.angularVelocity) < ang2;
    b.sleepTime = b.allowSleep && slow ? b.sleepTime + dt : 0.0f;
  }
  // Islands of touching dynamic bodies (union-find, smallest index as root: deterministic).
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const RigidContact& c : bodyContacts_) {
    if (!c.touched || c.b == kGround) continue;
    if (bodies_[c.a].type != RigidBodyType::Dynamic || bodies_[c.b].type != RigidBodyType::Dynamic)
      continue;
    uint32_t ra = find(c.a), rb = find(c.b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<float> minSleep(n, INFINITY);
  std::vector<uint8_t> hasAwake(n, 0), hasAsleep(n, 0);
  for (uint32_t i = 0; i < n; ++i) {
    const RigidBody& b = bodies_[i];
    if (b.type != RigidBodyType::Dynamic) continue;
    uint32_t r = find(i);
    if (b.awake) {
      hasAwake[r] = 1;
      minSleep[r] = std::min(minSleep[r], b.sleepTime);
    } else {
      hasAsleep[r] = 1;
    }
  }
  uint32_t awake = 0;
  for (uint32_t i = 0; i < n; ++i) {
    RigidBody& b = bodies_[i];
    if (b.type != RigidBodyType::Dynamic) continue;
    uint32_t r = find(i);
    if (hasAwake[r] && minSleep[r] >= settings_.timeToSleep) {
      b.awake = false;
      b.linearVelocity = b.angularVelocity = glm::vec3(0.0f);
    } else if (hasAwake[r] && hasAsleep[r] && !b.awake) {
      b.awake = true;
      b.sleepTime = 0.0f;
    }
    awake += b.awake ? 1 : 0;
  }
  stats_.awakeBodies = awake;
}

uint64_t PhysicsWorld::stateHash() const {
  uint64_t h = fnv1a(nullptr, 0);
  for (const RigidBody& b : bodies_) {
    h = fnv1a(&b.position, sizeof(b.position), h);
    h = fnv1a(&b.orientation, sizeof(b.orientation), h);
    h = fnv1a(&b.linearVelocity, sizeof(b.linearVelocity), h);
    h = fnv1a(&b.angularVelocity, sizeof(b.angularVelocity), h);
  }
  for (const Cloth& c : cloths_) {
    h = fnv1a(c.particles.position.data(), c.particles.position.size() * sizeof(glm::vec3), h);
    h = fnv1a(c.particles.velocity.data(), c.particles.velocity.size() * sizeof(glm::vec3), h);
  }
  for (const DeformingCollider& c : colliders_)
    h = fnv1a(c.spheres.data(), c.spheres.size() * sizeof(Sphere), h);
  return h;
}

double PhysicsWorld::kineticEnergy() const {
  double e = 0.0;
  for (const RigidBody& b : bodies_) {
    if (b.type != RigidBodyType::Dynamic) continue;
    glm::mat3 r = glm::mat3_cast(b.orientation);
    glm::vec3 wl = glm::transpose(r) * b.angularVelocity;
    e += 0.5 * double(b.mass) * double(glm::dot(b.linearVelocity, b.linearVelocity));
    e += 0.5 * double(glm::dot(wl, b.inertiaLocal * wl));
  }
  for (const Cloth& c : cloths_)
    for (size_t i = 0; i < c.particles.size(); ++i)
      if (c.particles.inverseMass[i] > 0.0f)
        e += 0.5 * double(c.mass[i]) *
             double(glm::dot(c.particles.velocity[i], c.particles.velocity[i]));
  return e;
}

double PhysicsWorld::potentialEnergy() const {
  double e = 0.0;
  for (const RigidBody& b : bodies_)
    if (b.type == RigidBodyType::Dynamic)
      e -= double(b.mass) * double(glm::dot(settings_.gravity, b.position));
  for (const Cloth& c : cloths_)
    for (size_t i = 0; i < c.particles.size(); ++i)
      if (c.particles.inverseMass[i] > 0.0f)
        e -= double(c.mass[i]) * double(glm::dot(settings_.gravity, c.particles.position[i]));
  return e;
}

}  // namespace spheremesh
