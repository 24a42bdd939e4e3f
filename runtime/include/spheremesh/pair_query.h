#pragma once
/// @file pair_query.h
/// Overlap, distance and contact queries between convex sphere-mesh primitives and between
/// shapes (both non-convex unions of primitives), exact for every pairing.
///
/// Primitive pairs: each primitive is the convex hull of its corner spheres, so their Minkowski
/// difference A - B is the hull of the spheres (a_i - b_j, ra_i + rb_j), whose support function
/// is F(n) = max_k (c_k . n + r_k). The signed distance (gap when apart, minus the minimum
/// translation distance when overlapping) is -min over unit n of F(n) (the separating-axis
/// theorem for convex bodies; van den Bergen 2003, ch. 4). The minimiser has at most three active
/// terms, so it is one of finitely many closed-form candidates: -c_k / |c_k| for one term, the
/// minimiser on the circle where two terms are equal, the two tangent directions where three are
/// (the wedge's tangent-plane formula of DESIGN.md). We evaluate F exactly at every candidate and
/// keep the smallest: no iteration, no tolerance, penetration included (where GJK + EPA on the
/// support function would converge only approximately). A sphere against anything uses the exact
/// point distance instead.
///
/// Shapes: a BVH-vs-BVH traversal finds the primitive pairs whose boxes can be within reach; the
/// shape distance is the smallest primitive-pair signed distance (for overlapping shapes: the
/// deepest primitive pair, not the union's translation distance), and the contact manifold has a
/// contact per overlapping primitive pair plus corner-sphere contacts where they overlap over an
/// area. Everything is in world space through ShapeInstance; const and thread-safe.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/primitive.h"
#include "spheremesh/shape_instance.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh {

/// Signed distance between two convex bodies with witness points.
struct PairDistance {
  float distance = 0.0f;   ///< > 0: the gap; < 0: minus the penetration depth (minimum
                           ///< translation distance); model or world units as the inputs.
  glm::vec3 pointA{0.0f};  ///< On A's boundary: the point of A nearest B (deepest in B when
                           ///< overlapping).
  glm::vec3 pointB{0.0f};  ///< On B's boundary; pointB = pointA + distance * normal.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Unit, from A toward B: translating B by -distance *
                                       ///< normal makes them touch.
};

/// Exact signed distance between the convex hulls of two sets of spheres, with at most 24 sphere
/// pairs (asserted): primitives (up to 3 corners), or a primitive and a box as 8 points. The
/// work grows as the cube of the pair count (about 0.1 ms at 24).
PairDistance hullDistance(std::span<const Sphere> a, std::span<const Sphere> b);
/// Exact signed distance between two primitives (sphere, round cone, wedge; any pairing).
PairDistance pairDistance(const Primitive& a, const Primitive& b);

/// The corner spheres of a primitive moved by @p t (centres mapped, radii scaled).
std::array<Sphere, 3> transformCorners(const Primitive& prim, const Transform& t);

/// A shape-level distance: the pair's distance and which primitives it came from.
struct ShapeDistance {
  PairDistance pair;                 ///< Distance, points and normal, world space (A toward B).
  uint32_t primitiveA = UINT32_MAX;  ///< Primitive of A (index into its shape's primitives()).
  uint32_t primitiveB = UINT32_MAX;  ///< Primitive of B, or 0 for a single query primitive.
};

/// One contact point between two bodies, world space.
struct Contact {
  glm::vec3 pointA{0.0f};              ///< On A's surface.
  glm::vec3 pointB{0.0f};              ///< On B's surface.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Unit, from A toward B.
  float depth = 0.0f;       ///< Penetration depth along normal (> 0 overlapping; < 0 a gap
                            ///< within the margin asked for).
  uint32_t primitiveA = 0;  ///< Primitive of A.
  uint32_t primitiveB = 0;  ///< Primitive of B (0 for a single query primitive).
};

/// Contacts of two primitives whose signed distance is below @p margin, appended to @p out: the
/// deepest point, plus a point per corner sphere of either one that is itself within @p margin
/// of the other with a normal within 30 degrees of the deepest one's (so that primitives lying
/// on each other get points spread over the area they share). Returns the number appended.
size_t primitiveContacts(const Primitive& a, const Primitive& b, float margin,
                         std::vector<Contact>& out);

/// True when the instance's solid and the world-space primitive @p query overlap (a sphere,
/// capsule or tapered capsule: makeSphere(), makeRoundCone(); or a wedge).
bool overlaps(const ShapeInstance& shape, const Primitive& query);
/// Smallest primitive-pair signed distance between the instance and @p query (A = shape,
/// B = query), or nothing when every primitive is farther than @p maxDistance.
std::optional<ShapeDistance> distance(const ShapeInstance& shape, const Primitive& query,
                                      float maxDistance = std::numeric_limits<float>::infinity());
/// Contacts (see primitiveContacts()) of every primitive of the instance within @p margin of
/// @p query, appended to @p out; returns the number appended.
size_t contacts(const ShapeInstance& shape, const Primitive& query, float margin,
                std::vector<Contact>& out);

/// True when some primitive of @p a overlaps some primitive of @p b.
bool overlaps(const ShapeInstance& a, const ShapeInstance& b);
/// Smallest primitive-pair signed distance between two instances, or nothing when none is
/// within @p maxDistance.
std::optional<ShapeDistance> distance(const ShapeInstance& a, const ShapeInstance& b,
                                      float maxDistance = std::numeric_limits<float>::infinity());
/// The contact manifold of two instances: the contacts of every primitive pair within
/// @p margin, appended to @p out; returns the number appended.
size_t contacts(const ShapeInstance& a, const ShapeInstance& b, float margin,
                std::vector<Contact>& out);

/// Keeps at most @p maxPoints of @p contacts (in place): the deepest, then repeatedly the one
/// farthest from those kept (a spread-out subset for a solver). Order of the rest is unspecified.
void reduceContacts(std::vector<Contact>& contacts, size_t maxPoints);

}  // namespace spheremesh
