#pragma once
/// @file dynamic_tree.h
/// An incrementally updated AABB tree for a broad phase (after Box2D's b2DynamicTree, Erin Catto;
/// the same idea as Bullet's btDbvt): leaves hold fattened boxes so that small motions need no
/// update, insertion picks the sibling of least enlarged area, and AVL-style rotations keep it
/// balanced. Not thread-safe for writes; const queries may run in parallel.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/bvh.h"

namespace spheremesh {

/// A dynamic AABB tree of proxies (each a box and a caller's 32-bit value).
class DynamicTree {
 public:
  /// Marks "no node".
  static constexpr int32_t kNull = -1;

  /// Adds a proxy with box @p box (stored as given: fatten it first if wanted); returns its id.
  int32_t create(const Aabb& box, uint32_t userData);
  /// Removes proxy @p id (its id may be reused by a later create()).
  void destroy(int32_t id);
  /// Replaces the box of proxy @p id (remove and reinsert); O(log n).
  void move(int32_t id, const Aabb& box);
  /// Moves every box by -@p offset (a new origin at @p offset): the tree's shape is unchanged.
  void shift(glm::vec3 offset);
  /// The stored box of proxy @p id.
  const Aabb& box(int32_t id) const { return nodes_[id].box; }
  /// The caller's value of proxy @p id.
  uint32_t userData(int32_t id) const { return nodes_[id].userData; }
  /// Number of live proxies.
  uint32_t proxyCount() const { return proxies_; }
  /// Height of the tree (0 when empty or a single leaf), for diagnostics.
  int height() const { return root_ == kNull ? 0 : nodes_[root_].height; }

  /// Calls @p visit(id) for every proxy whose box overlaps @p box; visit returns false to stop.
  template <class Visit>
  void query(const Aabb& box, Visit&& visit) const;

  /// Calls @p visit(id, maxT) -> float for every proxy whose box the segment origin + t * dir,
  /// t in [0, maxT], meets; visit returns the new maxT (clip to a hit; 0 stops; maxT goes on).
  /// @p dir need not be unit; t is in units of |dir|.
  template <class Visit>
  void raycast(glm::vec3 origin, glm::vec3 dir, float maxT, Visit&& visit) const;

 private:
  struct Node {
    Aabb box;
    uint32_t userData = 0;
    int32_t parent = kNull;  // also the free-list link
    int32_t child1 = kNull, child2 = kNull;
    int32_t height = -1;  // 0 for leaves, -1 for free nodes
    bool leaf() const { return child1 == kNull; }
  };
  int32_t allocate();
  void release(int32_t id);
  void insertLeaf(int32_t leaf);
  void removeLeaf(int32_t leaf);
  int32_t balance(int32_t a);

  std::vector<Node> nodes_;
  int32_t root_ = kNull;
  int32_t free_ = kNull;
  uint32_t proxies_ = 0;
};

// ---- template implementations ----------------------------------------------------------------

template <class Visit>
void DynamicTree::query(const Aabb& box, Visit&& visit) const {
  if (root_ == kNull) return;
  std::vector<int32_t> stack;
  stack.reserve(64);
  stack.push_back(root_);
  while (!stack.empty()) {
    const int32_t id = stack.back();
    stack.pop_back();
    const Node& n = nodes_[id];
    if (!n.box.overlaps(box)) continue;
    if (n.leaf()) {
      if (!visit(id)) return;
    } else {
      stack.push_back(n.child1);
      stack.push_back(n.child2);
    }
  }
}

template <class Visit>
void DynamicTree::raycast(glm::vec3 origin, glm::vec3 dir, float maxT, Visit&& visit) const {
  if (root_ == kNull) return;
  glm::vec3 inv;
  for (int i = 0; i < 3; ++i)
    inv[i] = dir[i] != 0.0f ? 1.0f / dir[i] : (std::signbit(dir[i]) ? -1e30f : 1e30f);
  std::vector<int32_t> stack;
  stack.reserve(64);
  stack.push_back(root_);
  while (!stack.empty()) {
    const int32_t id = stack.back();
    stack.pop_back();
    const Node& n = nodes_[id];
    const glm::vec3 t1 = (n.box.min - origin) * inv, t2 = (n.box.max - origin) * inv;
    const glm::vec3 lo = glm::min(t1, t2), hi = glm::max(t1, t2);
    const float tn = std::max(std::max(lo.x, lo.y), std::max(lo.z, 0.0f));
    const float tf = std::min(std::min(hi.x, hi.y), std::min(hi.z, maxT));
    if (tn > tf) continue;
    if (n.leaf()) {
      maxT = visit(id, maxT);
      if (maxT <= 0.0f) return;
    } else {
      stack.push_back(n.child1);
      stack.push_back(n.child2);
    }
  }
}

}  // namespace spheremesh
