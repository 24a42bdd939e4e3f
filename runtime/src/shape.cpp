// A compiled sphere-mesh: primitives plus a BVH. The union's signed distance is the minimum of
// the primitives' (DESIGN.md, "What a sphere-mesh is"); the BVH prunes with the signed box
// distance, a lower bound of the signed distance of anything inside a box, negative included.

#include "spheremesh/shape.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

// Steps of repeated nearest-boundary projection before falling back to the march.
constexpr int kProjectionSteps = 32;
// Steps of the inside march (each moves by the union's depth, which never crosses the boundary).
constexpr int kMarchSteps = 256;

}  // namespace

float Shape::boundedDistance(uint32_t i, glm::vec3 p, float best) const {
  const Primitive& prim = primitives_[i];
  // Bounding-sphere lower bound |p - c| - R: when it cannot beat best, skip the exact distance
  // (compared squared: |p - c| >= best + R).
  float reach = best + prim.boundingSphere.radius;
  glm::vec3 w = p - prim.boundingSphere.center;
  if (reach <= 0.0f || glm::dot(w, w) >= reach * reach) return INFINITY;
  return spheremesh::signedDistance(prim, p);
}

Shape::Shape(const SphereMesh& input) {
  validateOrThrow(input);
  if (input.empty()) throw Error("sphere-mesh has no spheres: nothing to compile into a shape");
  mesh_ = canonicalize(input);
  std::vector<char> used(mesh_.spheres.size(), 0);
  for (const Segment& s : mesh_.segments) used[s.a] = used[s.b] = 1;
  for (const Triangle& t : mesh_.triangles) used[t.a] = used[t.b] = used[t.c] = 1;
  for (uint32_t i = 0; i < mesh_.spheres.size(); ++i) {
    if (used[i]) continue;
    primitives_.push_back(makeSphere(mesh_.spheres[i]));
    sources_.push_back({PrimitiveKind::Sphere, i});
  }
  for (uint32_t i = 0; i < mesh_.segments.size(); ++i) {
    const Segment& s = mesh_.segments[i];
    primitives_.push_back(makeRoundCone(mesh_.spheres[s.a], mesh_.spheres[s.b]));
    sources_.push_back({PrimitiveKind::RoundCone, i});
  }
  for (uint32_t i = 0; i < mesh_.triangles.size(); ++i) {
    const Triangle& t = mesh_.triangles[i];
    primitives_.push_back(makeWedge(mesh_.spheres[t.a], mesh_.spheres[t.b], mesh_.spheres[t.c]));
    sources_.push_back({PrimitiveKind::Wedge, i});
  }
  std::vector<Aabb> boxes;
  boxes.reserve(primitives_.size());
  for (const Primitive& p : primitives_) {
    boxes.push_back(spheremesh::bounds(p));
    bounds_.grow(boxes.back());
  }
  // Float distances carry errors of a few ulps of the coordinates involved: scale the boundary
  // tolerance by the largest of the shape's size and its distance from the origin.
  float scale = std::max({glm::length(bounds_.extent()), std::abs(bounds_.min.x),
                          std::abs(bounds_.min.y), std::abs(bounds_.min.z), std::abs(bounds_.max.x),
                          std::abs(bounds_.max.y), std::abs(bounds_.max.z), 1e-20f});
  // Pruning boxes grow by a few ulps so that the rounded box distance stays a lower bound of the
  // rounded primitive distance.
  const glm::vec3 pad(4e-7f * scale);
  for (Aabb& b : boxes) b = {b.min - pad, b.max + pad};
  bvh_ = Bvh::build(boxes, {.maxLeafSize = 4});
  tolerance_ = 4e-6f * scale;
}

float Shape::nearest(glm::vec3 p, uint32_t* winner) const {
  return bvh_.nearest(
      p, [&](uint32_t i, float best) { return boundedDistance(i, p, best); }, INFINITY, winner);
}

float Shape::signedDistance(glm::vec3 p) const {
  return nearest(p, nullptr);
}

ShapeClosest Shape::closest(glm::vec3 p) const {
  uint32_t winner = 0;
  nearest(p, &winner);
  ClosestPoint c = spheremesh::closest(primitives_[winner], p);
  return {c.distance, c.point, c.normal, winner};
}

bool Shape::contains(glm::vec3 p) const {
  // queryPoint stops (returns false) at the first primitive that contains p.
  return !bvh_.queryPoint(p, [&](uint32_t i) { return !spheremesh::contains(primitives_[i], p); });
}

glm::vec3 Shape::projectToBoundary(glm::vec3 p) const {
  ShapeClosest first = closest(p);
  // Outside (or on) the union: the nearest primitive's closest point is on the union's boundary,
  // since a primitive containing it would be nearer to p.
  if (first.distance >= -tolerance_) return first.point;
  glm::vec3 x = first.point;
  glm::vec3 direction = first.normal;
  for (int step = 0; step < kProjectionSteps; ++step) {
    // Project out of the primitive x is shallowest in: the shortest move that leaves one.
    uint32_t pick = UINT32_MAX;
    float pickDepth = 0.0f;
    bvh_.queryPoint(x, [&](uint32_t i) {
      float d = spheremesh::signedDistance(primitives_[i], x);
      if (d < -tolerance_ && (pick == UINT32_MAX || d > pickDepth)) {
        pick = i;
        pickDepth = d;
      }
    });
    if (pick == UINT32_MAX) return x;
    ClosestPoint c = spheremesh::closest(primitives_[pick], x);
    x = c.point;
    direction = c.normal;
  }
  // Fallback: march outward along the last normal. Inside the union the distance to its
  // boundary is at least minus the union's signed distance (each primitive's depth), so a step
  // of that length never crosses it.
  for (int step = 0; step < kMarchSteps; ++step) {
    float d = signedDistance(x);
    if (d >= -tolerance_) break;
    x += std::max(-d, 0.5f * tolerance_) * direction;
  }
  return x;
}

void Shape::signedDistances(std::span<const glm::vec3> points, std::span<float> out) const {
  assert(points.size() == out.size());
  const size_t n = std::min(points.size(), out.size());
  for (size_t i = 0; i < n; ++i) out[i] = signedDistance(points[i]);
}

}  // namespace spheremesh
