#include "spatial.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace spheremesh::detail {
namespace {
constexpr uint32_t kLeaf = UINT32_MAX;
}

KdTree::KdTree(const std::vector<glm::dvec3>& points) : points_(points), order_(points.size()) {
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(2 * points.size() / 8 + 2);
  if (!points.empty()) build(0, static_cast<uint32_t>(points.size()), 0);
}

uint32_t KdTree::build(uint32_t begin, uint32_t end, int depth) {
  const uint32_t id = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({begin, end, -1, 0.0, 0, 0});
  if (end - begin <= 8 || depth > 60) return id;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (uint32_t i = begin; i < end; ++i) {
    lo = glm::min(lo, points_[order_[i]]);
    hi = glm::max(hi, points_[order_[i]]);
  }
  const glm::dvec3 ext = hi - lo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](uint32_t a, uint32_t b) {
                     return std::make_pair(points_[a][axis], a) <
                            std::make_pair(points_[b][axis], b);
                   });
  const double split = points_[order_[mid]][axis];
  const uint32_t left = build(begin, mid, depth + 1);
  const uint32_t right = build(mid, end, depth + 1);
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

void KdTree::nearest(const glm::dvec3& q, double radius, size_t k, uint32_t self,
                     std::vector<uint32_t>& out) const {
  if (nodes_.empty()) return;
  // Max-heap of the best so far, ordered by (distance^2, index) so ties break by index.
  std::priority_queue<std::pair<double, uint32_t>> best;
  double r2 = radius * radius;
  auto visit = [&](auto&& self_, uint32_t nodeId) -> void {
    const Node& n = nodes_[nodeId];
    if (n.axis < 0) {
      for (uint32_t i = n.begin; i < n.end; ++i) {
        const uint32_t j = order_[i];
        if (j == self) continue;
        const glm::dvec3 d = points_[j] - q;
        const double d2 = glm::dot(d, d);
        if (d2 >= r2) continue;
        const std::pair<double, uint32_t> item{d2, j};
        if (k == 0 || best.size() < k) {
          best.push(item);
        } else if (item < best.top()) {
          best.pop();
          best.push(item);
        }
        if (k != 0 && best.size() == k)
          r2 = std::min(r2, std::nextafter(best.top().first, INFINITY));
      }
      return;
    }
    const double diff = q[n.axis] - n.split;
    const uint32_t nearChild = diff < 0.0 ? n.left : n.right;
    const uint32_t farChild = diff < 0.0 ? n.right : n.left;
    self_(self_, nearChild);
    if (diff * diff < r2 || diff == 0.0) self_(self_, farChild);
  };
  visit(visit, 0);
  const size_t first = out.size();
  while (!best.empty()) {
    out.push_back(best.top().second);
    best.pop();
  }
  std::reverse(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

TriangleBvh::TriangleBvh(const std::vector<glm::dvec3>& positions,
                         const std::vector<glm::uvec3>& triangles)
    : positions_(positions), triangles_(triangles), order_(triangles.size()) {
  std::iota(order_.begin(), order_.end(), 0u);
  std::vector<glm::dvec3> centroids(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i)
    centroids[i] =
        (positions[triangles[i][0]] + positions[triangles[i][1]] + positions[triangles[i][2]]) /
        3.0;
  nodes_.reserve(2 * triangles.size() / 4 + 2);
  if (!triangles.empty()) build(0, static_cast<uint32_t>(triangles.size()), centroids);
}

uint32_t TriangleBvh::build(uint32_t begin, uint32_t end, std::vector<glm::dvec3>& centroids) {
  const uint32_t id = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({glm::dvec3(INFINITY), glm::dvec3(-INFINITY), begin, end, kLeaf, kLeaf});
  glm::dvec3 lo(INFINITY), hi(-INFINITY), clo(INFINITY), chi(-INFINITY);
  for (uint32_t i = begin; i < end; ++i) {
    const glm::uvec3& t = triangles_[order_[i]];
    for (int k = 0; k < 3; ++k) {
      lo = glm::min(lo, positions_[t[k]]);
      hi = glm::max(hi, positions_[t[k]]);
    }
    clo = glm::min(clo, centroids[order_[i]]);
    chi = glm::max(chi, centroids[order_[i]]);
  }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  if (end - begin <= 4) return id;
  const glm::dvec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](uint32_t a, uint32_t b) {
                     return std::make_pair(centroids[a][axis], a) <
                            std::make_pair(centroids[b][axis], b);
                   });
  const uint32_t left = build(begin, mid, centroids);
  const uint32_t right = build(mid, end, centroids);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

double TriangleBvh::firstHit(const glm::dvec3& o, const glm::dvec3& d, double tMin,
                             uint32_t skipVertex) const {
  double best = INFINITY;
  if (nodes_.empty()) return best;
  // An axis the ray runs parallel to gets no reciprocal: it would be infinite, and 0 * inf a
  // NaN (the tests trap both); the slab test handles that axis by position alone.
  const glm::bvec3 parallel(std::abs(d.x) < 1e-300, std::abs(d.y) < 1e-300, std::abs(d.z) < 1e-300);
  const glm::dvec3 inv(parallel.x ? 0.0 : 1.0 / d.x, parallel.y ? 0.0 : 1.0 / d.y,
                       parallel.z ? 0.0 : 1.0 / d.z);
  std::vector<uint32_t> stack;
  stack.reserve(64);
  stack.push_back(0);
  while (!stack.empty()) {
    const Node& n = nodes_[stack.back()];
    stack.pop_back();
    double t0 = tMin, t1 = best;
    for (int a = 0; a < 3; ++a) {
      if (parallel[a]) {
        if (o[a] < n.lo[a] || o[a] > n.hi[a]) t0 = INFINITY;  // outside this slab: a miss
        continue;
      }
      double ta = (n.lo[a] - o[a]) * inv[a], tb = (n.hi[a] - o[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
    }
    if (t0 > t1) continue;
    if (n.left != kLeaf) {
      stack.push_back(n.left);
      stack.push_back(n.right);
      continue;
    }
    for (uint32_t i = n.begin; i < n.end; ++i) {
      const glm::uvec3& t = triangles_[order_[i]];
      if (t[0] == skipVertex || t[1] == skipVertex || t[2] == skipVertex) continue;
      // Moller-Trumbore, two-sided.
      const glm::dvec3 p0 = positions_[t[0]];
      const glm::dvec3 e1 = positions_[t[1]] - p0, e2 = positions_[t[2]] - p0;
      const glm::dvec3 pv = glm::cross(d, e2);
      const double det = glm::dot(e1, pv);
      // Parallel to the triangle, relative to its size, so 1 / det stays far from overflow.
      if (std::abs(det) <= 1e-14 * glm::length(e1) * glm::length(pv)) continue;
      const double invDet = 1.0 / det;
      const glm::dvec3 tv = o - p0;
      const double u = glm::dot(tv, pv) * invDet;
      if (u < 0.0 || u > 1.0) continue;
      const glm::dvec3 qv = glm::cross(tv, e1);
      const double v = glm::dot(d, qv) * invDet;
      if (v < 0.0 || u + v > 1.0) continue;
      const double dist = glm::dot(e2, qv) * invDet;
      if (dist > tMin && dist < best) best = dist;
    }
  }
  return best;
}

}  // namespace spheremesh::detail
