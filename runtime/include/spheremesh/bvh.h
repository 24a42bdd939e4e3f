#pragma once
/// @file bvh.h
/// Axis-aligned boxes and a compact bounding-volume hierarchy over them: a flat node array built
/// by a deterministic surface-area-heuristic split, with nearest-item (best-first pruned
/// depth-first) and overlap traversals. Generic: the items are whatever the caller boxed
/// (sphere-mesh primitives, mesh triangles); the caller supplies the exact per-item test.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace spheremesh {

/// An axis-aligned box; the default box is empty (min = +inf, max = -inf), so grow() from it works.
struct Aabb {
  glm::vec3 min{std::numeric_limits<float>::infinity()};   ///< Lower corner.
  glm::vec3 max{-std::numeric_limits<float>::infinity()};  ///< Upper corner.

  /// True when the box holds no point (some min > max), as the default box.
  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  /// Centre of the box (meaningless for an empty box).
  glm::vec3 center() const { return 0.5f * (min + max); }
  /// Edge lengths of the box.
  glm::vec3 extent() const { return max - min; }
  /// Surface area (0 for an empty or flat box), the SAH cost measure.
  float surfaceArea() const {
    if (empty()) return 0.0f;
    glm::vec3 e = extent();
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
  /// Enlarges the box to hold @p p.
  void grow(glm::vec3 p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  /// Enlarges the box to hold @p b.
  void grow(const Aabb& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  /// True when @p p is inside or on the box.
  bool contains(glm::vec3 p) const {
    return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y &&
           p.z <= max.z;
  }
  /// True when the boxes share at least a point (touching counts).
  bool overlaps(const Aabb& b) const {
    return min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y && b.min.y <= max.y &&
           min.z <= b.max.z && b.min.z <= max.z;
  }
};

/// The smallest box holding both @p a and @p b.
inline Aabb merge(const Aabb& a, const Aabb& b) {
  return {glm::min(a.min, b.min), glm::max(a.max, b.max)};
}

/// The box of a sphere (centre @p c, radius @p r).
inline Aabb sphereBox(glm::vec3 c, float r) {
  return {c - glm::vec3(r), c + glm::vec3(r)};
}

/// Squared Euclidean distance from @p p to box @p b (0 inside).
inline float distanceSquared(const Aabb& b, glm::vec3 p) {
  glm::vec3 q = glm::max(glm::max(b.min - p, p - b.max), glm::vec3(0.0f));
  return glm::dot(q, q);
}

/// Exact signed distance from @p p to box @p b (negative inside: minus the depth), after Quilez's
/// sdBox. It bounds from below the signed distance of any set inside @p b, which is what makes it
/// a valid pruning bound for a minimum of signed distances, negative ones included.
inline float signedDistance(const Aabb& b, glm::vec3 p) {
  glm::vec3 q = glm::max(b.min - p, p - b.max);
  glm::vec3 out = glm::max(q, glm::vec3(0.0f));
  float inside = std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
  return std::sqrt(glm::dot(out, out)) + inside;
}

/// Settings for Bvh::build().
struct BvhSettings {
  uint32_t maxLeafSize = 2;    ///< A node with this many items or fewer becomes a leaf.
  float traversalCost = 1.0f;  ///< SAH cost of visiting a node, relative to one item test.
};

/// A bounding-volume hierarchy over caller-owned boxes, as a flat array of nodes in depth-first
/// order (the left child of an inner node follows it). Immutable after build(), so const queries
/// are thread-safe. Item indices are those of the box span given to build(). The build keeps the
/// depth under kMaxDepth (median splits take over deep down), so traversal stacks are fixed-size.
class Bvh {
 public:
  /// Upper bound on the depth of any tree build() makes (the traversal stack size).
  static constexpr int kMaxDepth = 64;

  /// One node: its box, and either its items (leaf) or the index of its right child (inner).
  struct Node {
    Aabb box;             ///< Box of everything below.
    uint32_t offset = 0;  ///< Leaf: first entry in items(); inner: index of the right child.
    uint32_t count = 0;   ///< Leaf: number of items (> 0); inner: 0.
    /// True for a leaf.
    bool leaf() const { return count != 0; }
  };

  /// Builds the hierarchy over @p boxes (empty boxes are allowed and never reported). The same
  /// input always gives the same tree (ties are broken by item index).
  static Bvh build(std::span<const Aabb> boxes, const BvhSettings& settings = {});

  /// The nodes; nodes()[0] is the root (empty when built over no boxes).
  const std::vector<Node>& nodes() const { return nodes_; }
  /// Item indices referenced by the leaves (each item exactly once).
  const std::vector<uint32_t>& items() const { return items_; }
  /// The items' boxes, parallel to items() (kept so overlap queries test each item exactly).
  const std::vector<Aabb>& itemBoxes() const { return itemBoxes_; }
  /// Box of everything (empty when there are no items).
  Aabb bounds() const { return nodes_.empty() ? Aabb{} : nodes_[0].box; }
  /// True when built over no items.
  bool empty() const { return nodes_.empty(); }
  /// Depth of the tree (1 for a single leaf, 0 when empty), for diagnostics.
  uint32_t depth() const;

  /// Minimum over items of @p itemDistance(item, best) -> float, where best is the smallest value
  /// so far; an item may return any value >= best when it can tell early that it will not win.
  /// @p itemDistance must never return less than the signed distance from @p p to the item's box
  /// (true of any signed distance of a set inside the box). Items whose box lower bound is not
  /// below the current best (initially @p limit) are skipped. Returns @p limit when nothing is
  /// below it; @p bestItem (when given) receives the winner or UINT32_MAX.
  template <class ItemDistance>
  float nearest(glm::vec3 p, ItemDistance&& itemDistance,
                float limit = std::numeric_limits<float>::infinity(),
                uint32_t* bestItem = nullptr) const;

  /// Calls @p visit(item) for every item whose box contains @p p; stops early when visit returns
  /// false (visit may also return void). Returns false when stopped early.
  template <class Visit>
  bool queryPoint(glm::vec3 p, Visit&& visit) const;

  /// Calls @p visit(item) for every item whose box overlaps @p box; stops early as queryPoint().
  template <class Visit>
  bool queryBox(const Aabb& box, Visit&& visit) const;

 private:
  template <class Test, class Visit>
  bool query(Test&& test, Visit&& visit) const;

  std::vector<Node> nodes_;
  std::vector<uint32_t> items_;
  std::vector<Aabb> itemBoxes_;
};

// ---- template implementations ----------------------------------------------------------------

namespace detail {
template <class Visit>
bool callVisit(Visit& visit, uint32_t item) {
  if constexpr (std::is_void_v<decltype(visit(item))>) {
    visit(item);
    return true;
  } else {
    return static_cast<bool>(visit(item));
  }
}
}  // namespace detail

namespace detail {
// sign(s) s^2 of the signed box distance: monotone in it, so ordering and pruning are unchanged,
// and it needs no square root.
inline float signedDistanceSquaredBox(const Aabb& b, glm::vec3 p) {
  // Scalar on purpose: each line is two subtractions and a max, with no vector temporaries.
  float qx = std::max(b.min.x - p.x, p.x - b.max.x);
  float qy = std::max(b.min.y - p.y, p.y - b.max.y);
  float qz = std::max(b.min.z - p.z, p.z - b.max.z);
  float inside = std::max(qx, std::max(qy, qz));
  if (inside <= 0.0f) return -inside * inside;
  qx = std::max(qx, 0.0f);
  qy = std::max(qy, 0.0f);
  qz = std::max(qz, 0.0f);
  return qx * qx + qy * qy + qz * qz;
}
inline float signedSquare(float s) {
  return s * std::abs(s);
}
}  // namespace detail

template <class ItemDistance>
float Bvh::nearest(glm::vec3 p, ItemDistance&& itemDistance, float limit,
                   uint32_t* bestItem) const {
  float best = limit;
  float bestSq = detail::signedSquare(limit);
  uint32_t winner = UINT32_MAX;
  if (nodes_.empty()) {
    if (bestItem) *bestItem = winner;
    return best;
  }
  // Ordered depth-first: descend into the nearer child first, keep the farther one on a stack
  // with its bound so that it is dropped on pop once the best has improved past it. Bounds are
  // compared as signed squares (see detail::signedDistanceSquaredBox).
  struct Entry {
    uint32_t node;
    float bound;
  };
  Entry stack[kMaxDepth];
  int top = 0;
  uint32_t node = 0;
  float bound = detail::signedDistanceSquaredBox(nodes_[0].box, p);
  for (;;) {
    if (bound < bestSq) {
      const Node& n = nodes_[node];
      if (n.leaf()) {
        for (uint32_t k = n.offset, end = n.offset + n.count; k < end; ++k) {
          if (n.count > 1 && !(detail::signedDistanceSquaredBox(itemBoxes_[k], p) < bestSq))
            continue;
          uint32_t item = items_[k];
          float d = itemDistance(item, best);
          if (d < best) {
            best = d;
            bestSq = detail::signedSquare(d);
            winner = item;
          }
        }
      } else {
        uint32_t left = node + 1, right = n.offset;
        float bl = detail::signedDistanceSquaredBox(nodes_[left].box, p);
        float br = detail::signedDistanceSquaredBox(nodes_[right].box, p);
        if (br < bl) {
          std::swap(left, right);
          std::swap(bl, br);
        }
        if (br < bestSq) stack[top++] = {right, br};
        node = left;
        bound = bl;
        continue;
      }
    }
    if (top == 0) break;
    --top;
    node = stack[top].node;
    bound = stack[top].bound;
  }
  if (bestItem) *bestItem = winner;
  return best;
}

template <class Test, class Visit>
bool Bvh::query(Test&& test, Visit&& visit) const {
  if (nodes_.empty()) return true;
  uint32_t stack[kMaxDepth];
  int top = 0;
  uint32_t node = 0;
  for (;;) {
    const Node& n = nodes_[node];
    if (test(n.box)) {
      if (n.leaf()) {
        for (uint32_t k = n.offset, end = n.offset + n.count; k < end; ++k)
          if (test(itemBoxes_[k]) && !detail::callVisit(visit, items_[k])) return false;
      } else {
        stack[top++] = n.offset;
        node = node + 1;
        continue;
      }
    }
    if (top == 0) return true;
    node = stack[--top];
  }
}

template <class Visit>
bool Bvh::queryPoint(glm::vec3 p, Visit&& visit) const {
  return query([p](const Aabb& b) { return b.contains(p); }, visit);
}

template <class Visit>
bool Bvh::queryBox(const Aabb& box, Visit&& visit) const {
  return query([&box](const Aabb& b) { return b.overlaps(box); }, visit);
}

}  // namespace spheremesh
