// Point-triangle distance after Ericson, "Real-Time Collision Detection" (2005), 5.1.5
// (ClosestPtPointTriangle), and a nearest-triangle BVH over a mesh.
#include "spheremesh/triangle_distance.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define SPHEREMESH_WIDE_SSE 1
#endif

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace spheremesh {
namespace {

using dvec3 = glm::dvec3;

dvec3 closestOnSegmentD(const dvec3& p, const dvec3& a, const dvec3& b) {
  const dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  if (len2 <= 0.0) return a;
  const double t = std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

dvec3 closestOnTriangleD(const dvec3& p, const dvec3& a, const dvec3& b, const dvec3& c) {
  const dvec3 ab = b - a, ac = c - a, bc = c - b;
  const dvec3 n = glm::cross(ab, ac);
  const double n2 = glm::dot(n, n);
  // Degenerate (collinear or coincident corners): the triangle is its edges' union. The bound
  // is relative (sine of the corner angle below 1e-10), so it does not depend on scale; below
  // it the triangle is within 1e-10 edge lengths of a segment.
  const double scale = glm::dot(ab, ab) * glm::dot(ac, ac);
  if (!(n2 > 1e-20 * scale)) {
    const dvec3 q0 = closestOnSegmentD(p, a, b);
    const dvec3 q1 = closestOnSegmentD(p, b, c);
    const dvec3 q2 = closestOnSegmentD(p, c, a);
    const double d0 = glm::dot(p - q0, p - q0), d1 = glm::dot(p - q1, p - q1),
                 d2 = glm::dot(p - q2, p - q2);
    if (d0 <= d1 && d0 <= d2) return q0;
    return d1 <= d2 ? q1 : q2;
  }

  // Vertex and edge Voronoi regions (Ericson 5.1.5). With a non-zero area every edge has a
  // non-zero length, so the divisions below are safe.
  const dvec3 ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * bc;
  // Face region. Ericson weights the corners by va, vb, vc over their sum; that sum loses
  // digits to cancellation on needles, whereas dropping the normal component does not.
  return p - (glm::dot(n, ap) / n2) * n;
}

// Ericson's region method in float, for well-shaped triangles (the mesh BVH's hot path): the
// same branches as closestOnTriangleD, returning the squared distance only.
float fastDistanceSquared(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                          const glm::vec3& c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return glm::dot(ap, ap);
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return glm::dot(bp, bp);
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) {
    const glm::vec3 q = ap - (d1 / (d1 - d3)) * ab;
    return glm::dot(q, q);
  }
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return glm::dot(cp, cp);
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) {
    const glm::vec3 q = ap - (d2 / (d2 - d6)) * ac;
    return glm::dot(q, q);
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
    const glm::vec3 q = bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    return glm::dot(q, q);
  }
  const glm::vec3 n = glm::cross(ab, ac);
  const float h = glm::dot(n, ap);
  return h * h / glm::dot(n, n);
}

}  // namespace

glm::vec3 closestPointOnSegment(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b) {
  return glm::vec3(closestOnSegmentD(dvec3(p), dvec3(a), dvec3(b)));
}

glm::vec3 closestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                 const glm::vec3& c) {
  return glm::vec3(closestOnTriangleD(dvec3(p), dvec3(a), dvec3(b), dvec3(c)));
}

float pointTriangleDistanceSquared(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                   const glm::vec3& c) {
  const dvec3 pd(p);
  const dvec3 q = closestOnTriangleD(pd, dvec3(a), dvec3(b), dvec3(c));
  return float(glm::dot(pd - q, pd - q));
}

TriangleMeshDistance::TriangleMeshDistance(const TriangleMesh& mesh) {
  const size_t n = mesh.triangles.size();
  corners_.resize(3 * n);
  std::vector<Aabb> boxes(n);
  thin_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::uvec3& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      corners_[3 * i + k] = mesh.positions[t[k]];
      boxes[i].grow(corners_[3 * i + k]);
    }
    // Thin triangles (twice the area below 1e-2 of the longest edge squared: needles, slivers,
    // degenerate ones) lose too many digits in float; they take the double path.
    const dvec3 a(corners_[3 * i]), b(corners_[3 * i + 1]), c(corners_[3 * i + 2]);
    const double twiceArea = glm::length(glm::cross(b - a, c - a));
    const double longest2 =
        std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
    thin_[i] = !(twiceArea > 1e-2 * longest2);
  }
  // Leaves of a few triangles: the exact test costs a few box tests.
  BvhSettings settings;
  settings.maxLeafSize = 4;
  bvh_ = Bvh::build(boxes, settings);
  if (!bvh_.nodes().empty()) collapse(0);
}

// Makes the wide node for binary node @p node (its two children, then repeatedly the inner child
// of largest surface area replaced by its two, up to four; a leaf root is the one child of a
// single wide node) and those below it; returns its index in wide_.
uint32_t TriangleMeshDistance::collapse(uint32_t node) {
  const std::vector<Bvh::Node>& nodes = bvh_.nodes();
  std::vector<uint32_t> kids;
  if (nodes[node].leaf()) {
    kids.push_back(node);
  } else {
    kids = {node + 1, nodes[node].offset};
    while (kids.size() < 4) {
      int pick = -1;
      float largest = -1.0f;
      for (size_t k = 0; k < kids.size(); ++k) {
        const Bvh::Node& c = nodes[kids[k]];
        if (c.leaf()) continue;
        const float area = c.box.surfaceArea();
        if (area > largest) largest = area, pick = int(k);
      }
      if (pick < 0) break;
      const uint32_t split = kids[size_t(pick)];
      kids[size_t(pick)] = nodes[split].offset;
      kids.insert(kids.begin() + pick, split + 1);
    }
  }
  const uint32_t index = uint32_t(wide_.size());
  wide_.emplace_back();
  for (int k = 0; k < 4; ++k) {
    // Empty slots get an empty box (min +inf, max -inf): for a finite point its signed distance
    // is +inf, never below a bound.
    const Aabb box = k < int(kids.size()) ? nodes[kids[size_t(k)]].box : Aabb{};
    WideNode& w = wide_[index];
    w.minX[k] = box.min.x, w.minY[k] = box.min.y, w.minZ[k] = box.min.z;
    w.maxX[k] = box.max.x, w.maxY[k] = box.max.y, w.maxZ[k] = box.max.z;
    w.first[k] = 0;
    w.count[k] = 0;
    if (k >= int(kids.size())) continue;
    const Bvh::Node& c = nodes[kids[size_t(k)]];
    if (c.leaf()) {
      w.first[k] = c.offset;
      w.count[k] = c.count;
    } else {
      const uint32_t child = collapse(kids[size_t(k)]);  // may move wide_: index again
      wide_[index].first[k] = child;
    }
  }
  return index;
}

TriangleHit TriangleMeshDistance::nearest(const glm::vec3& p) const {
  return nearest(p, UINT32_MAX);
}

TriangleHit TriangleMeshDistance::nearest(const glm::vec3& p, uint32_t hint) const {
  TriangleHit hit;
  // A non-finite point has no nearest triangle (and would make inf - inf of the empty slots'
  // boxes below, an invalid operation that the tests trap).
  if (wide_.empty() || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    return hit;  // No faces, or a non-finite point.
  uint32_t best = UINT32_MAX;
  auto triangleDistance = [&](uint32_t t) {
    const size_t s = 3 * size_t(t);
    const float d2 =
        thin_[t] ? pointTriangleDistanceSquared(p, corners_[s], corners_[s + 1], corners_[s + 2])
                 : fastDistanceSquared(p, corners_[s], corners_[s + 1], corners_[s + 2]);
    return std::sqrt(d2);
  };
  // A hint's distance, a little above it (1e-5 relative: far more than the rounding of the
  // squared bounds compared below; 1e-30 absolute, for a hint at distance 0), as the search's
  // starting bound: every triangle that the unbounded search could return lies below it, and the
  // traversal order does not depend on the bound, so the first triangle met at the minimum (the
  // answer without a hint) still wins; the bound only prunes boxes that could not hold it.
  // Nothing found (rounding): the hint.
  const bool hinted = hint < triangleCount();
  const float hintDistance = hinted ? triangleDistance(hint) : 0.0f;
  const float limit =
      hinted ? hintDistance * (1.0f + 1e-5f) + 1e-30f : std::numeric_limits<float>::infinity();
  // Ordered depth-first over the wide tree: a node's four boxes are measured at once (signed
  // squared distances, detail::signedDistanceSquaredBox's arithmetic lane by lane), the nearest
  // child below the bound is entered and the others are stacked nearest on top, each dropped on
  // pop once the best has improved past its bound. A box's signed distance never exceeds the
  // distance to a triangle inside it, so nothing that could win is pruned.
  // The squared bound at least the smallest normal float: a hint at distance 0 (the point on
  // the mesh) must still let in the boxes the point lies on (squared distance 0), or a triangle
  // met before the hint in the unhinted walk would be missed.
  float d = limit;
  float bestSq = std::max(detail::signedSquare(limit), std::numeric_limits<float>::min());
  struct Entry {
    uint32_t first, count;  // count 0: inner node first
    float bound;
  };
  Entry stack[3 * Bvh::kMaxDepth + 4];
  int top = 0;
  Entry cur{0, 0, -std::numeric_limits<float>::infinity()};
  const std::vector<uint32_t>& items = bvh_.items();
  const std::vector<Aabb>& itemBoxes = bvh_.itemBoxes();
  for (;;) {
    if (cur.bound < bestSq) {
      if (cur.count != 0) {
        for (uint32_t k = cur.first, end = cur.first + cur.count; k < end; ++k) {
          if (cur.count > 1 && !(detail::signedDistanceSquaredBox(itemBoxes[k], p) < bestSq))
            continue;
          const uint32_t t = items[k];
          const float dt = triangleDistance(t);
          if (dt < d) {
            d = dt;
            bestSq = detail::signedSquare(dt);
            best = t;
          }
        }
      } else {
        const WideNode& n = wide_[cur.first];
        alignas(16) float bound[4];
#ifdef SPHEREMESH_WIDE_SSE
        const __m128 zero = _mm_setzero_ps();
        auto axis = [&](const float* lo, const float* hi, float c) {
          const __m128 pc = _mm_set1_ps(c);
          return _mm_max_ps(_mm_sub_ps(_mm_load_ps(lo), pc), _mm_sub_ps(pc, _mm_load_ps(hi)));
        };
        const __m128 qx = axis(n.minX, n.maxX, p.x), qy = axis(n.minY, n.maxY, p.y),
                     qz = axis(n.minZ, n.maxZ, p.z);
        const __m128 inside = _mm_max_ps(qx, _mm_max_ps(qy, qz));
        const __m128 ox = _mm_max_ps(qx, zero), oy = _mm_max_ps(qy, zero),
                     oz = _mm_max_ps(qz, zero);
        const __m128 outside =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(ox, ox), _mm_mul_ps(oy, oy)), _mm_mul_ps(oz, oz));
        const __m128 in = _mm_sub_ps(zero, _mm_mul_ps(inside, inside));
        const __m128 isInside = _mm_cmple_ps(inside, zero);
        _mm_store_ps(bound, _mm_or_ps(_mm_and_ps(isInside, in), _mm_andnot_ps(isInside, outside)));
#else
        for (int k = 0; k < 4; ++k) {
          Aabb box;
          box.min = {n.minX[k], n.minY[k], n.minZ[k]};
          box.max = {n.maxX[k], n.maxY[k], n.maxZ[k]};
          bound[k] = detail::signedDistanceSquaredBox(box, p);
        }
#endif
        // The children below the bound, nearest first (insertion sort; ties keep slot order).
        Entry next[4];
        int count = 0;
        for (int k = 0; k < 4; ++k) {
          if (!(bound[k] < bestSq)) continue;
          int at = count++;
          for (; at > 0 && next[at - 1].bound > bound[k]; --at) next[at] = next[at - 1];
          next[at] = {n.first[k], n.count[k], bound[k]};
        }
        if (count > 0) {
          for (int k = count - 1; k > 0; --k) stack[top++] = next[k];
          cur = next[0];
          continue;
        }
      }
    }
    if (top == 0) break;
    cur = stack[--top];
  }
  if (best == UINT32_MAX) {
    if (!hinted) return hit;  // Every distance overflowed (a point far beyond float range).
    best = hint;
    d = hintDistance;
  }
  const size_t s = 3 * size_t(best);
  hit.point = closestPointOnTriangle(p, corners_[s], corners_[s + 1], corners_[s + 2]);
  hit.distance = d;
  hit.triangle = best;
  return hit;
}

}  // namespace spheremesh
