// Dynamic AABB tree after Box2D v2.4's b2DynamicTree (Erin Catto, zlib licence; the algorithm is
// re-implemented here, not copied): sibling choice by the area cost of inserting there plus the
// enlargement inherited by the ancestors, and single AVL rotations on the way back up.

#include "spheremesh/dynamic_tree.h"

#include <algorithm>
#include <cassert>

namespace spheremesh {
namespace {

// Half the surface area (the constant does not change any comparison).
inline float perimeter(const Aabb& b) {
  const glm::vec3 e = b.max - b.min;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

}  // namespace

int32_t DynamicTree::allocate() {
  if (free_ == kNull) {
    nodes_.emplace_back();
    nodes_.back().height = 0;
    return int32_t(nodes_.size() - 1);
  }
  const int32_t id = free_;
  free_ = nodes_[id].parent;
  nodes_[id] = Node{};
  nodes_[id].height = 0;
  return id;
}

void DynamicTree::release(int32_t id) {
  nodes_[id].parent = free_;
  nodes_[id].height = -1;
  free_ = id;
}

int32_t DynamicTree::create(const Aabb& box, uint32_t userData) {
  const int32_t id = allocate();
  nodes_[id].box = box;
  nodes_[id].userData = userData;
  insertLeaf(id);
  ++proxies_;
  return id;
}

void DynamicTree::destroy(int32_t id) {
  assert(id >= 0 && size_t(id) < nodes_.size() && nodes_[id].leaf());
  removeLeaf(id);
  release(id);
  --proxies_;
}

void DynamicTree::shift(glm::vec3 offset) {
  // Each box on its own: subtracting the same value keeps the order of floats (rounding is
  // monotonic), so a parent still holds its children and overlapping boxes still overlap. Free
  // nodes too: their boxes are unread, and one pass keeps it simple.
  for (Node& node : nodes_) {
    node.box.min -= offset;
    node.box.max -= offset;
  }
}

void DynamicTree::move(int32_t id, const Aabb& box) {
  removeLeaf(id);
  nodes_[id].box = box;
  insertLeaf(id);
}

void DynamicTree::insertLeaf(int32_t leaf) {
  if (root_ == kNull) {
    root_ = leaf;
    nodes_[leaf].parent = kNull;
    return;
  }
  // Descend to the sibling that minimises the cost of the new parent plus the ancestors' growth.
  const Aabb leafBox = nodes_[leaf].box;
  int32_t index = root_;
  while (!nodes_[index].leaf()) {
    const Node& n = nodes_[index];
    const float area = perimeter(n.box);
    const float combined = perimeter(merge(n.box, leafBox));
    const float cost = 2.0f * combined;                // a new parent here
    const float inherited = 2.0f * (combined - area);  // growth pushed onto the ancestors
    auto childCost = [&](int32_t c) {
      const Aabb m = merge(leafBox, nodes_[c].box);
      return nodes_[c].leaf() ? perimeter(m) + inherited
                              : perimeter(m) - perimeter(nodes_[c].box) + inherited;
    };
    const float c1 = childCost(n.child1), c2 = childCost(n.child2);
    if (cost < c1 && cost < c2) break;
    index = c1 < c2 ? n.child1 : n.child2;
  }
  const int32_t sibling = index;
  const int32_t oldParent = nodes_[sibling].parent;
  const int32_t parent = allocate();
  nodes_[parent].parent = oldParent;
  nodes_[parent].box = merge(leafBox, nodes_[sibling].box);
  nodes_[parent].height = nodes_[sibling].height + 1;
  nodes_[parent].child1 = sibling;
  nodes_[parent].child2 = leaf;
  nodes_[sibling].parent = parent;
  nodes_[leaf].parent = parent;
  if (oldParent == kNull) {
    root_ = parent;
  } else if (nodes_[oldParent].child1 == sibling) {
    nodes_[oldParent].child1 = parent;
  } else {
    nodes_[oldParent].child2 = parent;
  }
  // Refit and rebalance up to the root.
  for (index = nodes_[leaf].parent; index != kNull; index = nodes_[index].parent) {
    index = balance(index);
    Node& n = nodes_[index];
    n.height = 1 + std::max(nodes_[n.child1].height, nodes_[n.child2].height);
    n.box = merge(nodes_[n.child1].box, nodes_[n.child2].box);
  }
}

void DynamicTree::removeLeaf(int32_t leaf) {
  if (leaf == root_) {
    root_ = kNull;
    return;
  }
  const int32_t parent = nodes_[leaf].parent;
  const int32_t grand = nodes_[parent].parent;
  const int32_t sibling =
      nodes_[parent].child1 == leaf ? nodes_[parent].child2 : nodes_[parent].child1;
  if (grand == kNull) {
    root_ = sibling;
    nodes_[sibling].parent = kNull;
    release(parent);
    return;
  }
  if (nodes_[grand].child1 == parent)
    nodes_[grand].child1 = sibling;
  else
    nodes_[grand].child2 = sibling;
  nodes_[sibling].parent = grand;
  release(parent);
  for (int32_t index = grand; index != kNull; index = nodes_[index].parent) {
    index = balance(index);
    Node& n = nodes_[index];
    n.box = merge(nodes_[n.child1].box, nodes_[n.child2].box);
    n.height = 1 + std::max(nodes_[n.child1].height, nodes_[n.child2].height);
  }
}

// A single left or right rotation at @p a when its children's heights differ by more than one;
// returns the node now at a's place.
int32_t DynamicTree::balance(int32_t iA) {
  Node& A = nodes_[iA];
  if (A.leaf() || A.height < 2) return iA;
  const int32_t iB = A.child1, iC = A.child2;
  const int32_t diff = nodes_[iC].height - nodes_[iB].height;
  auto rotate = [&](int32_t iUp, int32_t iStay, bool upIsChild2) {
    // iUp (a child of A) moves to A's place; its taller child stays under it, the shorter one
    // goes to A.
    Node& U = nodes_[iUp];
    const int32_t iF = U.child1, iG = U.child2;
    U.child1 = iA;
    U.parent = A.parent;
    A.parent = iUp;
    if (U.parent == kNull)
      root_ = iUp;
    else if (nodes_[U.parent].child1 == iA)
      nodes_[U.parent].child1 = iUp;
    else
      nodes_[U.parent].child2 = iUp;
    const bool fTaller = nodes_[iF].height > nodes_[iG].height;
    const int32_t keep = fTaller ? iF : iG, give = fTaller ? iG : iF;
    U.child2 = keep;
    if (upIsChild2)
      A.child2 = give;
    else
      A.child1 = give;
    nodes_[give].parent = iA;
    A.box = merge(nodes_[iStay].box, nodes_[give].box);
    U.box = merge(A.box, nodes_[keep].box);
    A.height = 1 + std::max(nodes_[iStay].height, nodes_[give].height);
    U.height = 1 + std::max(A.height, nodes_[keep].height);
    return iUp;
  };
  if (diff > 1) return rotate(iC, iB, true);
  if (diff < -1) return rotate(iB, iC, false);
  return iA;
}

}  // namespace spheremesh
