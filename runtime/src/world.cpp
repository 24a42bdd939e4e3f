// The collision world (see world.h): bodies in slots with generations, one DynamicTree proxy per
// body whose fat box absorbs small motions, and queries that go broad phase -> exact shape test.

#include "spheremesh/world.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"
#include "validation.h"

namespace spheremesh {

Aabb World::fatten(const Aabb& b) const {
  const float m = settings_.aabbMargin + settings_.aabbMarginFraction * glm::length(b.extent());
  return {b.min - glm::vec3(m), b.max + glm::vec3(m)};
}

bool World::interacts(const Body& a, const Body& b) const {
  if (a.type != BodyType::Dynamic && b.type != BodyType::Dynamic) return false;
  return (a.layer & b.mask) != 0 && (b.layer & a.mask) != 0;
}

BodyId World::createBody(const BodyDef& def) {
  assert(def.shape);
  uint32_t index;
  if (!freeSlots_.empty()) {
    index = freeSlots_.back();
    freeSlots_.pop_back();
  } else {
    index = uint32_t(bodies_.size());
    bodies_.emplace_back();
  }
  Body& b = bodies_[index];
  b.shape = def.shape;
  b.transform = def.transform;
  b.box = transformBox(def.transform, def.shape->bounds());
  b.layer = def.layer;
  b.mask = def.mask;
  b.userData = def.userData;
  b.type = def.type;
  b.alive = true;
  b.proxy = tree_.create(fatten(b.box), index);
  markMoved(index);  // a reused slot may be listed already (its destruction marked it)
  return {index, b.generation};
}

bool World::valid(BodyId id) const {
  return id.index < bodies_.size() && bodies_[id.index].alive &&
         bodies_[id.index].generation == id.generation;
}

void World::destroyBody(BodyId id) {
  if (!valid(id)) return;
  Body& b = bodies_[id.index];
  tree_.destroy(b.proxy);
  b.alive = false;
  b.proxy = DynamicTree::kNull;
  ++b.generation;
  markMoved(id.index);  // its pairs go at the next updatePairs()
  freeSlots_.push_back(id.index);
}

void World::setTransform(BodyId id, const Transform& t) {
  assert(valid(id));
  Body& b = bodies_[id.index];
  b.transform = t;
  b.box = transformBox(t, b.shape->bounds());
  const Aabb& fat = tree_.box(b.proxy);
  // Still inside the fat box: nothing to do (the incremental part of the broad phase).
  if (fat.contains(b.box.min) && fat.contains(b.box.max)) return;
  tree_.move(b.proxy, fatten(b.box));
  markMoved(id.index);
}

void World::shiftOrigin(glm::vec3 newOrigin) {
  if (!detail::finite(newOrigin)) throw Error("shiftOrigin: the new origin is not finite");
  // Every fat box moved by the same subtraction (rounding is monotonic): the boxes that
  // overlapped still do, so the pair list stays right. Each body then moves like any other:
  // only one whose recomputed box a rounding leaves outside its shifted fat box is re-inserted.
  tree_.shift(newOrigin);
  for (uint32_t i = 0; i < bodies_.size(); ++i) {
    if (!bodies_[i].alive) continue;
    Transform t = bodies_[i].transform;
    t.translation -= newOrigin;
    setTransform(idOf(i), t);
  }
}

void World::markMoved(uint32_t index) {
  if (bodies_[index].moved) return;
  bodies_[index].moved = true;
  moved_.push_back(index);
}

void World::updatePairs() {
  auto less = [](const BodyPair& x, const BodyPair& y) {
    return x.a.index < y.a.index || (x.a.index == y.a.index && x.b.index < y.b.index);
  };
  // Pairs of unmoved bodies keep their fat boxes, so they still overlap; the rest are redone.
  std::erase_if(pairs_, [&](const BodyPair& p) {
    return bodies_[p.a.index].moved || bodies_[p.b.index].moved;
  });
  std::vector<BodyPair> fresh;
  for (uint32_t i : moved_) {
    const Body& a = bodies_[i];
    if (!a.alive) continue;
    tree_.query(tree_.box(a.proxy), [&](int32_t proxy) {
      const uint32_t j = tree_.userData(proxy);
      const Body& b = bodies_[j];
      // Two moved bodies find each other twice: keep it from the smaller index.
      if (j == i || (b.moved && j < i)) return true;
      if (interacts(a, b))
        fresh.push_back(i < j ? BodyPair{idOf(i), idOf(j)} : BodyPair{idOf(j), idOf(i)});
      return true;
    });
  }
  for (uint32_t i : moved_) bodies_[i].moved = false;
  moved_.clear();
  std::sort(fresh.begin(), fresh.end(), less);
  const size_t mid = pairs_.size();
  pairs_.insert(pairs_.end(), fresh.begin(), fresh.end());
  std::inplace_merge(pairs_.begin(), pairs_.begin() + std::ptrdiff_t(mid), pairs_.end(), less);
}

ShapeInstance World::instance(BodyId id) const {
  const Body& b = bodies_[id.index];
  return {b.shape, b.transform};
}

Aabb World::bounds(BodyId id) const {
  return bodies_[id.index].box;
}

std::vector<BodyId> World::bodies() const {
  std::vector<BodyId> out;
  for (uint32_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].alive) out.push_back(idOf(i));
  return out;
}

std::optional<WorldRayHit> World::raycast(const Ray& ray, QueryFilter filter) const {
  const float len = glm::length(ray.direction);
  if (!(len > 0.0f) || !std::isfinite(len)) return std::nullopt;
  const glm::vec3 d = ray.direction / len;
  std::optional<WorldRayHit> best;
  // The tree clips the ray to the best hit so far, so farther bodies are culled.
  tree_.raycast(ray.origin, d, ray.maxDistance, [&](int32_t proxy, float maxT) {
    const uint32_t index = tree_.userData(proxy);
    const Body& b = bodies_[index];
    if (!passes(b, filter)) return maxT;
    std::optional<RayHit> h =
        spheremesh::raycast(ShapeInstance{b.shape, b.transform}, Ray{ray.origin, d, maxT});
    if (!h) return maxT;
    best = WorldRayHit{idOf(index), *h};
    return h->distance;
  });
  return best;
}

bool World::raycastAny(const Ray& ray, QueryFilter filter) const {
  const float len = glm::length(ray.direction);
  if (!(len > 0.0f) || !std::isfinite(len)) return false;
  const glm::vec3 d = ray.direction / len;
  bool hit = false;
  tree_.raycast(ray.origin, d, ray.maxDistance, [&](int32_t proxy, float maxT) {
    const Body& b = bodies_[tree_.userData(proxy)];
    if (!passes(b, filter)) return maxT;
    if (!spheremesh::raycastAny(ShapeInstance{b.shape, b.transform}, Ray{ray.origin, d, maxT}))
      return maxT;
    hit = true;
    return 0.0f;  // stop
  });
  return hit;
}

size_t World::raycastAll(const Ray& ray, std::vector<WorldRayHit>& out, QueryFilter filter) const {
  const float len = glm::length(ray.direction);
  if (!(len > 0.0f) || !std::isfinite(len)) return 0;
  const glm::vec3 d = ray.direction / len;
  const size_t before = out.size();
  tree_.raycast(ray.origin, d, ray.maxDistance, [&](int32_t proxy, float maxT) {
    const uint32_t index = tree_.userData(proxy);
    const Body& b = bodies_[index];
    if (!passes(b, filter)) return maxT;
    std::optional<RayHit> h =
        spheremesh::raycast(ShapeInstance{b.shape, b.transform}, Ray{ray.origin, d, maxT});
    if (h) out.push_back({idOf(index), *h});
    return maxT;
  });
  std::sort(out.begin() + std::ptrdiff_t(before), out.end(),
            [](const WorldRayHit& x, const WorldRayHit& y) {
              return x.hit.distance < y.hit.distance ||
                     (x.hit.distance == y.hit.distance && x.body.index < y.body.index);
            });
  return out.size() - before;
}

size_t World::overlapSphere(glm::vec3 center, float radius, std::vector<BodyId>& out,
                            QueryFilter filter) const {
  const size_t before = out.size();
  tree_.query(sphereBox(center, radius), [&](int32_t proxy) {
    const uint32_t index = tree_.userData(proxy);
    const Body& b = bodies_[index];
    if (passes(b, filter) && b.box.overlaps(sphereBox(center, radius)) &&
        signedDistance(ShapeInstance{b.shape, b.transform}, center) < radius)
      out.push_back(idOf(index));
    return true;
  });
  std::sort(out.begin() + std::ptrdiff_t(before), out.end(),
            [](BodyId x, BodyId y) { return x.index < y.index; });
  return out.size() - before;
}

size_t World::overlapBox(const Aabb& box, std::vector<BodyId>& out, QueryFilter filter) const {
  const size_t before = out.size();
  tree_.query(box, [&](int32_t proxy) {
    const uint32_t index = tree_.userData(proxy);
    const Body& b = bodies_[index];
    if (!passes(b, filter) || !b.box.overlaps(box)) return true;
    // Exact: the box is the convex hull of its eight corners (zero-radius spheres), so the
    // primitive-box signed distance is a hull distance; cheap sufficient tests first.
    const Shape& s = *b.shape;
    const Aabb local = transformBox(inverse(b.transform), box);
    std::array<Sphere, 8> corners;
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 w(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
                        k & 4 ? box.max.z : box.min.z);
      corners[k] = {toLocal(b.transform, w), 0.0f};
    }
    const glm::vec3 centre = toLocal(b.transform, box.center());
    bool hit = false;
    s.bvh().queryBox(local, [&](uint32_t i) {
      const Primitive& prim = s.primitives()[i];
      if (signedDistance(prim, centre) < 0.0f) return !(hit = true);
      for (const Sphere& c : cornerSpheres(prim))
        if (c.radius > 0.0f && box.contains(toWorld(b.transform, c.center))) return !(hit = true);
      hit = hullDistance(cornerSpheres(prim), corners).distance < 0.0f;
      return !hit;
    });
    if (hit) out.push_back(idOf(index));
    return true;
  });
  std::sort(out.begin() + std::ptrdiff_t(before), out.end(),
            [](BodyId x, BodyId y) { return x.index < y.index; });
  return out.size() - before;
}

size_t World::overlapShape(const ShapeInstance& query, std::vector<BodyId>& out,
                           QueryFilter filter) const {
  const size_t before = out.size();
  const Aabb qbox = spheremesh::bounds(query);
  tree_.query(qbox, [&](int32_t proxy) {
    const uint32_t index = tree_.userData(proxy);
    const Body& b = bodies_[index];
    if (passes(b, filter) && b.box.overlaps(qbox) &&
        overlaps(ShapeInstance{b.shape, b.transform}, query))
      out.push_back(idOf(index));
    return true;
  });
  std::sort(out.begin() + std::ptrdiff_t(before), out.end(),
            [](BodyId x, BodyId y) { return x.index < y.index; });
  return out.size() - before;
}

size_t World::broadPhasePairs(std::vector<BodyPair>& out) const {
  const size_t before = out.size();
  for (uint32_t i = 0; i < bodies_.size(); ++i) {
    const Body& a = bodies_[i];
    // Only dynamic bodies look for partners, so static-static pairs cost nothing.
    if (!a.alive || a.type != BodyType::Dynamic) continue;
    tree_.query(tree_.box(a.proxy), [&](int32_t proxy) {
      const uint32_t j = tree_.userData(proxy);
      if (j == i) return true;
      const Body& b = bodies_[j];
      // A dynamic pair is found from both ends: keep it once (from the smaller index).
      if (b.type == BodyType::Dynamic && j < i) return true;
      if (interacts(a, b))
        out.push_back(i < j ? BodyPair{idOf(i), idOf(j)} : BodyPair{idOf(j), idOf(i)});
      return true;
    });
  }
  std::sort(out.begin() + std::ptrdiff_t(before), out.end(),
            [](const BodyPair& x, const BodyPair& y) {
              return x.a.index < y.a.index || (x.a.index == y.a.index && x.b.index < y.b.index);
            });
  return out.size() - before;
}

size_t World::overlappingPairs(std::vector<BodyPair>& out) const {
  std::vector<BodyPair> candidates;
  broadPhasePairs(candidates);
  const size_t before = out.size();
  for (const BodyPair& p : candidates) {
    const Body& a = bodies_[p.a.index];
    const Body& b = bodies_[p.b.index];
    if (a.box.overlaps(b.box) &&
        overlaps(ShapeInstance{a.shape, a.transform}, ShapeInstance{b.shape, b.transform}))
      out.push_back(p);
  }
  return out.size() - before;
}

}  // namespace spheremesh
