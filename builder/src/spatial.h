#pragma once
// Private spatial helpers of the builder: a static k-d tree over points (the proximity pairs)
// and a bounding-volume hierarchy over triangles (the radius-bound rays).

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/ext/vector_uint3.hpp>
#include <glm/vec3.hpp>

namespace spheremesh::detail {

// Static 3-d tree over points, built once by median splits (deterministic).
class KdTree {
 public:
  explicit KdTree(const std::vector<glm::dvec3>& points);
  // Appends to out the indices of at most k points (k = 0: all) other than `self` within
  // `radius` of `q`, nearest first (ties by index).
  void nearest(const glm::dvec3& q, double radius, size_t k, uint32_t self,
               std::vector<uint32_t>& out) const;

 private:
  struct Node {
    uint32_t begin, end;  // range in order_
    int axis;             // -1 for a leaf
    double split;
    uint32_t left, right;
  };
  uint32_t build(uint32_t begin, uint32_t end, int depth);
  const std::vector<glm::dvec3>& points_;
  std::vector<uint32_t> order_;
  std::vector<Node> nodes_;
};

// Bounding-volume hierarchy over a triangle soup for first-hit ray casts.
class TriangleBvh {
 public:
  TriangleBvh(const std::vector<glm::dvec3>& positions, const std::vector<glm::uvec3>& triangles);
  // Distance along the unit direction `d` from `o` to the first triangle hit beyond `tMin`,
  // skipping triangles that have vertex `skipVertex`; infinity when none.
  double firstHit(const glm::dvec3& o, const glm::dvec3& d, double tMin, uint32_t skipVertex) const;

 private:
  struct Node {
    glm::dvec3 lo, hi;
    uint32_t begin, end;   // triangle range in order_ for a leaf
    uint32_t left, right;  // children; left == UINT32_MAX for a leaf
  };
  uint32_t build(uint32_t begin, uint32_t end, std::vector<glm::dvec3>& centroids);
  const std::vector<glm::dvec3>& positions_;
  const std::vector<glm::uvec3>& triangles_;
  std::vector<uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace spheremesh::detail
