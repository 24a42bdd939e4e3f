#pragma once
/// @file raycast.h
/// Exact ray casts against sphere-mesh primitives and shapes, in closed form: a sphere is a
/// quadratic; a round cone is the quadratic of its lateral cone restricted to the band between
/// its tangent circles plus the two cap spheres (Quilez, "Rounded cone - intersection"; Embree's
/// round-line intersector); a wedge is the nearest of its two tangent triangles and its three
/// edge cones (libigl's SphereMeshWedge). Shape casts walk the shape's eight-wide BVH front to back
/// (Shape::wideNodes(); RayTraversal::Binary walks the binary one, with the same answers); a first
/// or any hit from outside the shape's bounds (by its boundaryTolerance()) walks its boundary
/// pieces instead (Shape::rayPieces(): each corner sphere, edge cone's lateral surface and tangent
/// triangle once), which agree with the per-primitive walk to float rounding.
///
/// Conventions: a ray's direction may have any non-zero length and is normalised, so every
/// distance is in model units along the unit direction. A ray with a zero (or non-finite)
/// direction never hits. A ray whose origin is inside the solid reports the point where it
/// leaves the solid (the union, not just the primitive it starts in), with RayHit::exit set.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/primitive.h"
#include "spheremesh/shape.h"

namespace spheremesh {

/// A ray (or a segment, with a finite maxDistance).
struct Ray {
  glm::vec3 origin{0.0f};                 ///< Start point, model units.
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  ///< Any non-zero length (normalised by the casts).
  float maxDistance = std::numeric_limits<float>::infinity();  ///< Along the unit direction.
};

/// Marks "no primitive" in RayHit::primitive.
inline constexpr uint32_t kNoPrimitive = UINT32_MAX;

/// One crossing of the solid's boundary by a ray.
struct RayHit {
  float distance = std::numeric_limits<float>::infinity();  ///< Along the unit direction, >= 0.
  glm::vec3 point{0.0f};                                    ///< origin + distance * unit dir.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  ///< Outward unit normal of the solid at point.
  uint32_t primitive = kNoPrimitive;   ///< Index into Shape::primitives(); kNoPrimitive: miss.
  bool exit = false;  ///< True when the ray leaves the solid here (for a first hit: the origin
                      ///< was inside); false when it enters.
  /// True for a hit (false for the default value that the batch casts write for a miss).
  bool hit() const { return primitive != kNoPrimitive; }
};

/// Where the line origin + t * unitDir runs through one convex primitive: t in [enter, exit].
struct RayInterval {
  float enter = 0.0f;  ///< Entry parameter (negative when the origin is inside or past it).
  float exit = 0.0f;   ///< Exit parameter (>= enter; equal for a grazing touch).
};

/// Intersects the whole line origin + t * @p unitDir (t of any sign) with @p prim; nothing when
/// the line misses it. @p unitDir must be unit length (asserted in debug builds).
std::optional<RayInterval> intersectLine(const Primitive& prim, glm::vec3 origin,
                                         glm::vec3 unitDir);

/// First boundary crossing of @p ray with @p prim within [0, maxDistance] (its exit when the
/// origin is inside it).
std::optional<RayHit> raycast(const Primitive& prim, const Ray& ray);

/// First boundary crossing of @p ray with the shape's solid within [0, maxDistance]; when the
/// origin is inside the solid, the point where the ray leaves the union (RayHit::exit = true).
std::optional<RayHit> raycast(const Shape& shape, const Ray& ray);

/// True when @p ray meets the solid within [0, maxDistance] or starts inside it (occlusion);
/// stops at the first primitive found.
bool raycastAny(const Shape& shape, const Ray& ray);

/// Every crossing of the union's boundary within [0, maxDistance], in order of distance:
/// entries (exit = false) alternate with exits (exit = true); the first is an exit when the
/// origin is inside. Overlapping primitives merge, so the seams inside the solid are not
/// reported. Appends to @p out and returns the number appended.
size_t raycastAll(const Shape& shape, const Ray& ray, std::vector<RayHit>& out);

/// raycast() for each ray of @p rays into @p hits (same size; asserted); a miss writes a default
/// RayHit (hit() == false).
void raycast(const Shape& shape, std::span<const Ray> rays, std::span<RayHit> hits);

/// raycastAny() for each ray into @p occluded (same size; asserted): 1 occluded, 0 clear.
void raycastAny(const Shape& shape, std::span<const Ray> rays, std::span<uint8_t> occluded);

}  // namespace spheremesh
