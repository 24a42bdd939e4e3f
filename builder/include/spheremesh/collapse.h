#pragma once
/// @file collapse.h
/// The connectivity of a sphere-mesh under edge collapse (Thiery, Guy, Boubekeur 2013,
/// section 3.1): merging two spheres into one turns their elements into fewer, simpler ones.
/// Used by the automatic builder and shared with the editor.

#include <cstdint>
#include <vector>

#include "spheremesh/sphere_mesh.h"

namespace spheremesh {

/// Segments and triangles over a fixed set of sphere indices, updated in place by merge().
/// Invariants (as canonicalize() establishes them): no element repeats a sphere, no two
/// elements join the same spheres, no segment is a side of a triangle.
class ElementGraph {
 public:
  /// An empty graph over no spheres.
  ElementGraph() = default;
  /// A graph over @p sphereCount spheres holding the canonical form of the given elements;
  /// indices must be in range (throws spheremesh::Error otherwise).
  ElementGraph(size_t sphereCount, const std::vector<Segment>& segments,
               const std::vector<Triangle>& triangles);

  /// Merges sphere @p removed into sphere @p kept (which stays): the segment (kept, removed)
  /// disappears; a triangle with both becomes a segment (whichever two corners coincide); a
  /// segment that becomes a side of a remaining triangle disappears; duplicates go (the
  /// element created first stays). Triangles keep their orientation. Cost: linear in the
  /// number of elements at the two spheres.
  void merge(uint32_t kept, uint32_t removed);

  /// Number of spheres the graph is over (merged spheres included).
  size_t sphereCount() const { return trianglesOf_.size(); }
  /// Live segments.
  size_t segmentCount() const { return liveSegments_; }
  /// Live triangles.
  size_t triangleCount() const { return liveTriangles_; }
  /// Live segments in creation order.
  std::vector<Segment> segments() const;
  /// Live triangles in creation order.
  std::vector<Triangle> triangles() const;

 private:
  std::vector<Segment> segments_;
  std::vector<Triangle> triangles_;
  std::vector<char> segmentAlive_, triangleAlive_;
  // Element ids at each sphere; may hold dead ids (dropped when that sphere is merged).
  std::vector<std::vector<uint32_t>> segmentsOf_, trianglesOf_;
  size_t liveSegments_ = 0, liveTriangles_ = 0;
};

/// The editor's collapse: @p mesh with sphere @p removed merged into sphere @p kept, which
/// becomes @p merged; the removed sphere is dropped (higher indices shift down by one) and the
/// result is canonical. Throws spheremesh::Error for an index out of range or kept == removed.
SphereMesh collapseSpheres(const SphereMesh& mesh, uint32_t kept, uint32_t removed,
                           const Sphere& merged);

}  // namespace spheremesh
