#pragma once
/// @file triangle_distance.h
/// Exact point-triangle closest point and a BVH over a triangle mesh answering nearest-triangle
/// queries: the sphere-mesh -> mesh half of the assessment (seed paper, section 5).
///
/// Point-triangle: the Voronoi-region method of Ericson, "Real-Time Collision Detection"
/// (2005), section 5.1.5, evaluated in double precision, with the interior case done as an
/// orthogonal projection onto the plane (accurate for needles) and degenerate triangles
/// (collinear or coincident corners) reduced to their three edges.

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/bvh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// Closest point of a point on a segment [a, b]; a zero-length segment gives a.
glm::vec3 closestPointOnSegment(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b);

/// Closest point of @p p on the closed triangle (a, b, c), exact up to rounding for any
/// triangle, degenerate ones (collinear, coincident corners, needles) included.
glm::vec3 closestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                 const glm::vec3& c);

/// Squared Euclidean distance of @p p to the closed triangle (a, b, c).
float pointTriangleDistanceSquared(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                   const glm::vec3& c);

/// The answer of a nearest-triangle query.
struct TriangleHit {
  glm::vec3 point{0.0f};                                    ///< Closest point on the mesh.
  float distance = std::numeric_limits<float>::infinity();  ///< Unsigned distance to it.
  uint32_t triangle = UINT32_MAX;  ///< Index of the triangle holding it (UINT32_MAX: no faces).
};

/// Unsigned distance from points to a triangle mesh through a BVH over its triangles' boxes
/// (bvh.h), with the exact point-triangle test at the leaves (in float for well-shaped
/// triangles, in double for thin ones, so distances agree with pointTriangleDistanceSquared()
/// to float rounding, not bit for bit). Copies what it needs from the mesh
/// at construction; the mesh may go away afterwards. Queries are const and thread-safe.
class TriangleMeshDistance {
 public:
  /// An empty structure (every query answers "no triangle").
  TriangleMeshDistance() = default;
  /// Builds the BVH over @p mesh's triangles; indices must be in range (validateOrThrow).
  explicit TriangleMeshDistance(const TriangleMesh& mesh);

  /// Nearest point of the mesh to @p p, its distance and triangle (no triangle and an infinite
  /// distance for an empty mesh or a non-finite @p p). Ties go to the triangle met first in the
  /// (deterministic) traversal.
  TriangleHit nearest(const glm::vec3& p) const;

  /// The same answer as nearest(p), sooner when @p hint (a triangle index, such as
  /// the previous answer for a point that has moved a little) is near: its distance bounds the
  /// search from the start. An out-of-range hint (UINT32_MAX) is no hint.
  TriangleHit nearest(const glm::vec3& p, uint32_t hint) const;

  /// Unsigned distance from @p p to the mesh (infinity when the mesh has no faces).
  float distance(const glm::vec3& p) const { return nearest(p).distance; }

  /// Number of triangles indexed.
  size_t triangleCount() const { return corners_.size() / 3; }

 private:
  // bvh_ collapsed to four children per node (boxes as structure of arrays, tested four at a
  // time): the queries walk this tree; bvh_ keeps the items (triangle indices and boxes).
  struct WideNode {
    alignas(16) float minX[4], minY[4], minZ[4], maxX[4], maxY[4], maxZ[4];
    uint32_t first[4];  // inner: the child's index in wide_; leaf: its first entry in bvh_ items
    uint32_t count[4];  // leaf: its number of items; inner and empty slots: 0
  };
  uint32_t collapse(uint32_t node);

  Bvh bvh_;
  std::vector<WideNode> wide_;
  std::vector<glm::vec3> corners_;  // Three per triangle, in mesh order.
  std::vector<uint8_t> thin_;       // Per triangle: evaluate in double (see the source).
};

}  // namespace spheremesh
