#pragma once
/// @file world.h
/// A collision world: bodies (static, kinematic, dynamic) that place shared Shapes, a broad phase
/// (a DynamicTree of fattened boxes, updated only when a body leaves its fat box), and world
/// queries: ray casts, overlap tests against a shape, a sphere or a box, and every overlapping
/// pair for a solver. Bodies are reached through small handles (Box2D style) and created from a
/// BodyDef value. Filtering: two bodies may interact when (a.layer & b.mask) and (b.layer &
/// a.mask) are both non-zero, and not both are non-dynamic. Writes are not thread-safe; const
/// queries may run in parallel.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/dynamic_tree.h"
#include "spheremesh/pair_query.h"
#include "spheremesh/raycast.h"
#include "spheremesh/shape_instance.h"

namespace spheremesh {

/// How a body moves.
enum class BodyType : uint8_t {
  Static,     ///< Never moves (setTransform() still works, at the cost of a tree update).
  Kinematic,  ///< Moved by the caller; not pushed by contacts.
  Dynamic,    ///< Moved by a solver; interacts with every type.
};

/// A handle to a body: index plus generation, so a stale handle is detected (valid() false).
struct BodyId {
  uint32_t index = UINT32_MAX;  ///< Slot in the world.
  uint32_t generation = 0;      ///< Bumped each time the slot is reused.
  /// Handles compare by value.
  bool operator==(const BodyId&) const = default;
};

/// What a body is made of; fill the fields you need and pass to World::createBody().
struct BodyDef {
  const Shape* shape = nullptr;      ///< Shared shape (not owned; must outlive the body).
  Transform transform;               ///< Initial placement.
  BodyType type = BodyType::Static;  ///< How it moves.
  uint32_t layer = 1;                ///< Category bits of this body.
  uint32_t mask = 0xffffffffu;       ///< Categories it interacts with.
  uint64_t userData = 0;             ///< The caller's value.
};

/// Settings of a World.
struct WorldSettings {
  /// Fat-box margin as a fraction of a body's box diagonal (plus aabbMargin): motion within it
  /// needs no broad-phase update.
  float aabbMarginFraction = 0.1f;
  float aabbMargin = 0.0f;  ///< Absolute fat-box margin, world units.
};

/// A ray hit in the world: which body, and the hit in world space.
struct WorldRayHit {
  BodyId body;  ///< The body hit.
  RayHit hit;   ///< Distance, point, normal (world), primitive of the body's shape.
};

/// A pair of bodies whose fat boxes overlap (broad phase) or whose solids overlap (exact).
struct BodyPair {
  BodyId a;  ///< The body with the smaller index.
  BodyId b;  ///< The other.
  /// Pairs compare by value.
  bool operator==(const BodyPair&) const = default;
};

/// Query filter: bodies whose layer & mask == 0 are skipped.
struct QueryFilter {
  uint32_t mask = 0xffffffffu;  ///< Layers to report.
};

/// The collision world.
class World {
 public:
  /// An empty world.
  explicit World(const WorldSettings& settings = {}) : settings_(settings) {}

  /// Adds a body; @p def.shape must not be null (asserted).
  BodyId createBody(const BodyDef& def);
  /// Removes a body; its handle becomes invalid. A stale handle is ignored.
  void destroyBody(BodyId id);
  /// True when @p id names a live body.
  bool valid(BodyId id) const;
  /// Moves a body (teleport); the broad phase updates when it leaves its fat box.
  void setTransform(BodyId id, const Transform& t);
  /// Moves the world's origin to @p newOrigin (in the coordinates in use until now): every
  /// body's translation becomes translation - newOrigin, and the broad phase moves with them
  /// (its boxes shifted in place, its pairs kept). Far from the origin float positions
  /// step coarsely (6e-5 m 1 km out); keep the origin near the action. Throws spheremesh::Error
  /// for a non-finite @p newOrigin, changing nothing.
  void shiftOrigin(glm::vec3 newOrigin);
  /// Where a body is.
  const Transform& transform(BodyId id) const { return bodies_[id.index].transform; }
  /// The body's shape placed in the world.
  ShapeInstance instance(BodyId id) const;
  /// The body's type.
  BodyType type(BodyId id) const { return bodies_[id.index].type; }
  /// The caller's value given at creation.
  uint64_t userData(BodyId id) const { return bodies_[id.index].userData; }
  /// The body's tight world box (the shape's bounds transformed).
  Aabb bounds(BodyId id) const;
  /// The body's fat box in the broad phase.
  const Aabb& fatBounds(BodyId id) const { return tree_.box(bodies_[id.index].proxy); }
  /// Number of live bodies.
  uint32_t bodyCount() const { return tree_.proxyCount(); }
  /// Every live body (in slot order).
  std::vector<BodyId> bodies() const;
  /// The broad-phase tree (for diagnostics and debug drawing).
  const DynamicTree& broadPhase() const { return tree_; }

  /// Closest hit of @p ray against every body passing @p filter (exact, as raycast()).
  std::optional<WorldRayHit> raycast(const Ray& ray, QueryFilter filter = {}) const;
  /// True when @p ray hits any body passing @p filter (or starts inside one).
  bool raycastAny(const Ray& ray, QueryFilter filter = {}) const;
  /// Every body hit by @p ray (first hit per body), appended to @p out in order of distance.
  size_t raycastAll(const Ray& ray, std::vector<WorldRayHit>& out, QueryFilter filter = {}) const;

  /// Bodies whose solid overlaps the ball (centre, radius), appended to @p out.
  size_t overlapSphere(glm::vec3 center, float radius, std::vector<BodyId>& out,
                       QueryFilter filter = {}) const;
  /// Bodies whose solid overlaps the box @p box (exact: the box's signed distance bounds every
  /// primitive from below, and a primitive overlaps the box when its closest point to the box
  /// does), appended to @p out.
  size_t overlapBox(const Aabb& box, std::vector<BodyId>& out, QueryFilter filter = {}) const;
  /// Bodies whose solid overlaps the placed shape @p query, appended to @p out.
  size_t overlapShape(const ShapeInstance& query, std::vector<BodyId>& out,
                      QueryFilter filter = {}) const;

  /// Every filtered pair of bodies whose fat boxes overlap (broad phase), appended to @p out,
  /// sorted by (a.index, b.index). Recomputed from scratch (const, thread-safe); a solver
  /// stepping every frame wants updatePairs() instead.
  size_t broadPhasePairs(std::vector<BodyPair>& out) const;
  /// Brings pairs() up to date incrementally: only bodies created or whose fat box moved since
  /// the last call are queried again, the other pairs are kept (their fat boxes did not change).
  void updatePairs();
  /// The broad-phase pairs as of the last updatePairs() (same content and order as
  /// broadPhasePairs() then).
  const std::vector<BodyPair>& pairs() const { return pairs_; }
  /// Every filtered pair of bodies whose solids overlap (broad phase, then the exact shape test),
  /// appended to @p out, sorted.
  size_t overlappingPairs(std::vector<BodyPair>& out) const;

 private:
  struct Body {
    const Shape* shape = nullptr;
    Transform transform;
    Aabb box;  // tight world box
    int32_t proxy = DynamicTree::kNull;
    uint32_t generation = 0;
    uint32_t layer = 0, mask = 0;
    uint64_t userData = 0;
    BodyType type = BodyType::Static;
    bool alive = false;
    bool moved = false;  // fat box changed since the last updatePairs()
  };
  void markMoved(uint32_t index);
  Aabb fatten(const Aabb& b) const;
  bool passes(const Body& b, QueryFilter f) const { return (b.layer & f.mask) != 0; }
  bool interacts(const Body& a, const Body& b) const;
  BodyId idOf(uint32_t index) const { return {index, bodies_[index].generation}; }

  WorldSettings settings_;
  std::vector<Body> bodies_;
  std::vector<uint32_t> freeSlots_;
  DynamicTree tree_;
  std::vector<uint32_t> moved_;  // bodies with moved set, for updatePairs()
  std::vector<BodyPair> pairs_;  // sorted by (a.index, b.index)
};

}  // namespace spheremesh
