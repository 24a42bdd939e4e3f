#pragma once
/// @file collapse.h
/// The connectivity of a sphere-mesh under edge collapse (Thiery, Guy, Boubekeur 2013,
/// section 3.1): merging two spheres into one turns their elements into fewer, simpler ones.
/// Used by the automatic builder and shared with the editor.

#include <cstdint>
#include <functional>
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

/// The queue of the greedy collapse (TGB13 section 3.1), shared by the builder and the editor's
/// "collapse N more": candidate pairs of live spheres, popped cheapest first with a total
/// tie-break (so the order never depends on how the pairs were queued), stale once either
/// sphere changed; each sphere's partner list follows the merges (the merged sphere's partners
/// are the union of both). The caller owns the spheres' geometry and the cost.
class CollapseQueue {
 public:
  /// Cost of collapsing candidate pair (i, j), i < j, at the spheres' current state.
  using Cost = std::function<double(uint32_t i, uint32_t j)>;
  /// A queue over @p sphereCount spheres, all alive, with no partners yet.
  CollapseQueue(uint32_t sphereCount, Cost cost);

  /// Makes @p a and @p b partners (candidates once start() runs); repeats are harmless.
  void addPartners(uint32_t a, uint32_t b);
  /// Drops repeated partners and queues every partner pair at its cost; returns the number of
  /// distinct pairs.
  size_t start();
  /// The cheapest live candidate, left in the queue (see drop()); false when none is left.
  bool peek(uint32_t& i, uint32_t& j, double& cost);
  /// Removes the candidate the last successful peek() returned.
  void drop();
  /// Records that sphere @p j was merged into @p i (the caller has updated i's geometry): j
  /// dies, i takes the union of both partner lists, and i's pairs are queued at their new cost.
  void merged(uint32_t i, uint32_t j);
  /// True while sphere @p v has not been merged into another.
  bool alive(uint32_t v) const { return alive_[v] != 0; }

 private:
  struct Candidate {
    double cost;
    uint32_t i, j;  // i < j
    uint32_t vi, vj;
  };
  // Min-heap order with a total tie-break.
  struct LaterFirst {
    bool operator()(const Candidate& x, const Candidate& y) const;
  };
  void push(uint32_t i, uint32_t j);
  bool valid(const Candidate& c) const;
  void compactIfStale();

  Cost cost_;
  std::vector<std::vector<uint32_t>> partners_;
  std::vector<uint32_t> version_;
  std::vector<char> alive_;
  std::vector<Candidate> heap_;
  size_t sizeAfterCompaction_ = 0;
};

/// The sphere-mesh left after collapses: the spheres @p alive says are live (in index order)
/// with @p graph's elements renumbered to them, in canonical form.
SphereMesh collapsedSphereMesh(const std::vector<Sphere>& spheres, const std::vector<char>& alive,
                               const ElementGraph& graph);

/// The editor's collapse: @p mesh with sphere @p removed merged into sphere @p kept, which
/// becomes @p merged; the removed sphere is dropped (higher indices shift down by one) and the
/// result is canonical. Throws spheremesh::Error for an index out of range or kept == removed.
SphereMesh collapseSpheres(const SphereMesh& mesh, uint32_t kept, uint32_t removed,
                           const Sphere& merged);

}  // namespace spheremesh
