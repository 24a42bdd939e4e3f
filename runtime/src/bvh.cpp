// BVH build: top-down, surface-area heuristic with a full sorted sweep per axis (MacDonald and
// Booth 1990; Wald 2007), falling back to median splits deep down so the depth stays bounded.
// Sorting breaks ties by item index, so a given input always builds the same tree.

#include "spheremesh/bvh.h"

#include <algorithm>
#include <numeric>

namespace spheremesh {
namespace {

// Below this depth SAH picks the split; deeper, median splits halve the count, which bounds the
// depth by kMedianDepth + log2(items) < Bvh::kMaxDepth for any 32-bit item count.
constexpr int kMedianDepth = 24;

struct Builder {
  std::span<const Aabb> boxes;
  BvhSettings settings;
  std::vector<glm::vec3> centroids;
  std::vector<uint32_t>& items;
  std::vector<Bvh::Node>& nodes;
  std::vector<float> rightArea;  // scratch for the sweep

  void sortAxis(uint32_t begin, uint32_t end, int axis) {
    std::sort(items.begin() + begin, items.begin() + end, [&](uint32_t a, uint32_t b) {
      float ca = centroids[a][axis], cb = centroids[b][axis];
      return ca < cb || (ca == cb && a < b);
    });
  }

  uint32_t build(uint32_t begin, uint32_t end, int depth) {
    uint32_t index = static_cast<uint32_t>(nodes.size());
    nodes.emplace_back();
    Aabb box, centroidBox;
    for (uint32_t k = begin; k < end; ++k) {
      box.grow(boxes[items[k]]);
      centroidBox.grow(centroids[items[k]]);
    }
    nodes[index].box = box;
    const uint32_t n = end - begin;
    if (n <= std::max(settings.maxLeafSize, 1u)) {
      nodes[index].offset = begin;
      nodes[index].count = n;
      return index;
    }
    int bestAxis = 0;
    uint32_t bestSplit = n / 2;
    glm::vec3 spread = centroidBox.extent();
    if (depth >= kMedianDepth) {
      bestAxis = spread.x >= spread.y && spread.x >= spread.z ? 0 : (spread.y >= spread.z ? 1 : 2);
    } else {
      float bestCost = INFINITY;
      for (int axis = 0; axis < 3; ++axis) {
        sortAxis(begin, end, axis);
        Aabb right;
        for (uint32_t i = n; i-- > 1;) {
          right.grow(boxes[items[begin + i]]);
          rightArea[i] = right.surfaceArea();
        }
        Aabb left;
        for (uint32_t i = 1; i < n; ++i) {
          left.grow(boxes[items[begin + i - 1]]);
          float cost = left.surfaceArea() * float(i) + rightArea[i] * float(n - i);
          if (cost < bestCost) {
            bestCost = cost;
            bestAxis = axis;
            bestSplit = i;
          }
        }
      }
    }
    sortAxis(begin, end, bestAxis);
    build(begin, begin + bestSplit, depth + 1);
    uint32_t right = build(begin + bestSplit, end, depth + 1);
    nodes[index].offset = right;
    nodes[index].count = 0;
    return index;
  }
};

}  // namespace

Bvh Bvh::build(std::span<const Aabb> boxes, const BvhSettings& settings) {
  Bvh bvh;
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (!boxes[i].empty()) bvh.items_.push_back(i);
  if (bvh.items_.empty()) return bvh;
  Builder b{boxes, settings, {}, bvh.items_, bvh.nodes_, {}};
  b.centroids.resize(boxes.size());
  // An empty box has no centre (inf - inf); it is never an item, so any value will do.
  for (uint32_t i = 0; i < boxes.size(); ++i)
    b.centroids[i] = boxes[i].empty() ? glm::vec3(0.0f) : boxes[i].center();
  b.rightArea.resize(bvh.items_.size() + 1);
  bvh.nodes_.reserve(2 * bvh.items_.size());
  b.build(0, static_cast<uint32_t>(bvh.items_.size()), 0);
  bvh.nodes_.shrink_to_fit();
  bvh.itemBoxes_.reserve(bvh.items_.size());
  for (uint32_t item : bvh.items_) bvh.itemBoxes_.push_back(boxes[item]);
  return bvh;
}

uint32_t Bvh::depth() const {
  if (nodes_.empty()) return 0;
  uint32_t deepest = 0;
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0u, 1u}};
  while (!stack.empty()) {
    auto [node, d] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, d);
    if (!nodes_[node].leaf()) {
      stack.push_back({node + 1, d + 1});
      stack.push_back({nodes_[node].offset, d + 1});
    }
  }
  return deepest;
}

}  // namespace spheremesh
