// The world against brute force: every query (ray casts, sphere/box/shape overlaps, broad-phase
// and exact pairs) must equal a loop over all bodies with the per-instance exact queries, after
// creation, after small and large moves (the incremental fat-box updates) and after destroying
// and recreating bodies. Debug drawing is checked through counting callbacks.

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/debug_draw.h"
#include "spheremesh/error.h"
#include "spheremesh/world.h"

namespace spheremesh {
namespace {

SphereMesh capsule() {
  SphereMesh m;
  m.spheres = {{{0, 0, -0.5f}, 0.3f}, {{0, 0, 0.5f}, 0.2f}};
  m.segments = {{0, 1}};
  return m;
}

SphereMesh plate() {
  SphereMesh m;
  m.spheres = {{{-1, -1, 0}, 0.1f}, {{1, -1, 0}, 0.15f}, {{0, 1, 0}, 0.1f}, {{0, 0, 0.8f}, 0.2f}};
  m.triangles = {{0, 1, 2}};
  return m;
}

SphereMesh ball() {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, 0.5f}};
  return m;
}

struct Scene {
  Shape shapes[3] = {Shape(capsule()), Shape(plate()), Shape(ball())};
  World world;
  std::mt19937 rng{17};
  std::uniform_real_distribution<float> u{-1.0f, 1.0f};

  Transform randomTransform(float spread) {
    return {glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng))),
            spread * glm::vec3(u(rng), u(rng), u(rng)), 0.5f + 0.5f * (u(rng) + 1.0f)};
  }
  BodyId add(int k) {
    BodyDef def;
    def.shape = &shapes[k % 3];
    def.transform = randomTransform(10.0f);
    def.type =
        k % 4 == 0 ? BodyType::Static : (k % 4 == 1 ? BodyType::Kinematic : BodyType::Dynamic);
    def.layer = 1u << (k % 3);
    def.mask = k % 5 == 0 ? 0x3u : 0xffu;
    def.userData = uint64_t(k);
    return world.createBody(def);
  }
};

bool interacts(const World& w, BodyId a, BodyId b, const Scene& s) {
  (void)s;
  if (w.type(a) != BodyType::Dynamic && w.type(b) != BodyType::Dynamic) return false;
  auto layer = [&](BodyId id) { return 1u << (w.userData(id) % 3); };
  auto mask = [&](BodyId id) { return w.userData(id) % 5 == 0 ? 0x3u : 0xffu; };
  return (layer(a) & mask(b)) && (layer(b) & mask(a));
}

void checkAll(Scene& s, int rays) {
  World& w = s.world;
  const std::vector<BodyId> ids = w.bodies();
  // Rays.
  for (int k = 0; k < rays; ++k) {
    glm::vec3 o = 14.0f * glm::vec3(s.u(s.rng), s.u(s.rng), s.u(s.rng));
    glm::vec3 target = 8.0f * glm::vec3(s.u(s.rng), s.u(s.rng), s.u(s.rng));
    Ray ray{o, target - o, 40.0f};
    QueryFilter f{k % 2 ? 0xffu : 0x1u};
    std::optional<WorldRayHit> want;
    std::vector<std::pair<float, uint32_t>> all;
    bool any = false;
    for (BodyId id : ids) {
      if (!((1u << (w.userData(id) % 3)) & f.mask)) continue;
      auto h = raycast(w.instance(id), ray);
      if (h) all.push_back({h->distance, id.index});
      if (h && (!want || h->distance < want->hit.distance)) want = WorldRayHit{id, *h};
      any = any || raycastAny(w.instance(id), ray);
    }
    auto got = w.raycast(ray, f);
    ASSERT_EQ(bool(got), bool(want)) << k;
    if (got) {
      EXPECT_NEAR(got->hit.distance, want->hit.distance, 1e-4f);
    }
    EXPECT_EQ(w.raycastAny(ray, f), any);
    std::vector<WorldRayHit> gotAll;
    w.raycastAll(ray, gotAll, f);
    ASSERT_EQ(gotAll.size(), all.size());
  }
  // Sphere, box and shape overlaps.
  for (int k = 0; k < 30; ++k) {
    glm::vec3 c = 9.0f * glm::vec3(s.u(s.rng), s.u(s.rng), s.u(s.rng));
    float r = 0.5f + 1.5f * (s.u(s.rng) + 1.0f);
    std::vector<BodyId> got, want;
    w.overlapSphere(c, r, got);
    for (BodyId id : ids)
      if (signedDistance(w.instance(id), c) < r) want.push_back(id);
    std::sort(want.begin(), want.end(), [](BodyId x, BodyId y) { return x.index < y.index; });
    EXPECT_EQ(got, want);

    Aabb box{c - glm::vec3(r, 0.5f * r, 0.3f * r), c + glm::vec3(0.4f * r, r, 0.6f * r)};
    got.clear();
    w.overlapBox(box, got);
    std::set<uint32_t> gotSet;
    for (BodyId id : got) gotSet.insert(id.index);
    // Grid oracle over the box: a grid point inside a body proves overlap; every grid point
    // farther than the grid's half-diagonal proves separation.
    const int n = 10;
    const glm::vec3 step = box.extent() / float(n);
    const float halfDiag = 0.5f * glm::length(step);
    for (BodyId id : ids) {
      float minSd = INFINITY;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
          for (int l = 0; l <= n; ++l)
            minSd = std::min(minSd,
                             signedDistance(w.instance(id), box.min + step * glm::vec3(i, j, l)));
      if (minSd < -1e-4f) {
        EXPECT_TRUE(gotSet.count(id.index)) << "box " << k;
      }
      if (minSd > halfDiag + 1e-4f) {
        EXPECT_FALSE(gotSet.count(id.index)) << "box " << k;
      }
    }

    ShapeInstance q{&s.shapes[k % 3], s.randomTransform(8.0f)};
    got.clear();
    want.clear();
    w.overlapShape(q, got);
    for (BodyId id : ids)
      if (overlaps(w.instance(id), q)) want.push_back(id);
    std::sort(want.begin(), want.end(), [](BodyId x, BodyId y) { return x.index < y.index; });
    EXPECT_EQ(got, want);
  }
  // Pairs.
  std::vector<BodyPair> broad, exact;
  w.broadPhasePairs(broad);
  w.overlappingPairs(exact);
  std::set<std::pair<uint32_t, uint32_t>> wantBroad, wantExact, gotBroad, gotExact;
  for (size_t i = 0; i < ids.size(); ++i)
    for (size_t j = i + 1; j < ids.size(); ++j) {
      if (!interacts(w, ids[i], ids[j], s)) continue;
      if (w.fatBounds(ids[i]).overlaps(w.fatBounds(ids[j])))
        wantBroad.insert({ids[i].index, ids[j].index});
      if (overlaps(w.instance(ids[i]), w.instance(ids[j])))
        wantExact.insert({ids[i].index, ids[j].index});
    }
  for (const BodyPair& p : broad) gotBroad.insert({p.a.index, p.b.index});
  for (const BodyPair& p : exact) gotExact.insert({p.a.index, p.b.index});
  EXPECT_EQ(broad.size(), gotBroad.size());  // no duplicates
  w.updatePairs();
  EXPECT_EQ(w.pairs(), broad);  // the incremental pair list equals the full recomputation
  EXPECT_EQ(gotBroad, wantBroad);
  EXPECT_EQ(gotExact, wantExact);
  EXPECT_GT(wantExact.size(), 0u);
}

TEST(World, QueriesMatchBruteForce) {
  Scene s;
  for (int k = 0; k < 400; ++k) s.add(k);
  EXPECT_EQ(s.world.bodyCount(), 400u);
  EXPECT_LT(s.world.broadPhase().height(), 30);
  checkAll(s, 200);
}

TEST(World, IncrementalMovesDestroyAndReuse) {
  Scene s;
  std::vector<BodyId> ids;
  for (int k = 0; k < 300; ++k) ids.push_back(s.add(k));
  for (int round = 0; round < 3; ++round) {
    for (size_t i = 0; i < ids.size(); ++i) {
      Transform t = s.world.transform(ids[i]);
      if (i % 3 == 0) t.translation += 0.02f * glm::vec3(s.u(s.rng), s.u(s.rng), s.u(s.rng));
      if (i % 7 == 0) t = s.randomTransform(10.0f);  // a jump out of the fat box
      s.world.setTransform(ids[i], t);
    }
    for (size_t i = round; i < ids.size(); i += 11) {
      s.world.destroyBody(ids[i]);
      EXPECT_FALSE(s.world.valid(ids[i]));
      BodyId fresh = s.add(int(i));
      EXPECT_TRUE(s.world.valid(fresh));
      EXPECT_EQ(fresh.index, ids[i].index);  // the slot is reused, the handle is not
      EXPECT_NE(fresh.generation, ids[i].generation);
      ids[i] = fresh;
    }
    checkAll(s, 60);
  }
  s.world.destroyBody(BodyId{});  // a null handle is ignored
}

// shiftOrigin() moves every body and the broad phase by the same offset: the translations are
// the old ones minus the shift, the fat boxes too (bit for bit, the tree's shape unchanged: no
// body re-inserted), every query still equals brute force over the moved bodies (with free tree
// nodes left by destroyed bodies), the overlapping pairs are the same bodies as before, and a
// non-finite shift throws and moves nothing. With no fat margin (WorldSettings{0, 0}) the tight
// boxes recomputed after the shift can poke out of the shifted ones by a rounding: those bodies
// are re-inserted, and the incremental pair list still equals the full recomputation.
TEST(World, ShiftOriginMovesBodiesAndBroadPhaseTogether) {
  for (bool margin : {true, false}) {
    Scene s;
    if (!margin) s.world = World(WorldSettings{0.0f, 0.0f});
    std::vector<BodyId> ids;
    for (int k = 0; k < 300; ++k) ids.push_back(s.add(k));
    for (size_t i = 0; i < ids.size(); i += 13) s.world.destroyBody(ids[i]);
    s.world.updatePairs();
    std::vector<BodyPair> before;
    s.world.overlappingPairs(before);
    std::vector<Transform> was;
    std::vector<Aabb> fatWas;
    for (BodyId id : s.world.bodies()) {
      was.push_back(s.world.transform(id));
      fatWas.push_back(s.world.fatBounds(id));
    }
    const int height = s.world.broadPhase().height();
    const glm::vec3 shift(3.5f, -2.25f, 1.75f);
    s.world.shiftOrigin(shift);
    const std::vector<BodyId> live = s.world.bodies();
    int reinserted = 0;
    for (size_t i = 0; i < live.size(); ++i) {
      EXPECT_EQ(s.world.transform(live[i]).translation, was[i].translation - shift);
      const Aabb& fat = s.world.fatBounds(live[i]);
      reinserted += fat.min != fatWas[i].min - shift || fat.max != fatWas[i].max - shift;
    }
    if (margin) {
      EXPECT_EQ(reinserted, 0);
      EXPECT_EQ(s.world.broadPhase().height(), height);
    }
    std::vector<BodyPair> after;
    s.world.overlappingPairs(after);
    EXPECT_EQ(after, before) << "margin " << margin;
    checkAll(s, 60);
    EXPECT_THROW(s.world.shiftOrigin(glm::vec3(NAN, 0.0f, 0.0f)), Error);
    EXPECT_EQ(s.world.transform(live[0]).translation, was[0].translation - shift);
    if (!margin) {
      EXPECT_GT(reinserted, 0);  // the branch ran
    }
  }
}

struct Counter {
  int spheres = 0, segments = 0, boxes = 0, points = 0;
};

TEST(DebugDraw, CallbacksSeeShapesContactsAndRays) {
  Scene s;
  for (int k = 0; k < 6; ++k) s.add(k);
  Counter count;
  DebugDraw draw;
  draw.context = &count;
  draw.drawSphere = [](glm::vec3, float, DebugColor, void* c) {
    ++static_cast<Counter*>(c)->spheres;
  };
  draw.drawSegment = [](glm::vec3, glm::vec3, DebugColor, void* c) {
    ++static_cast<Counter*>(c)->segments;
  };
  draw.drawBox = [](const Aabb&, DebugColor, void* c) { ++static_cast<Counter*>(c)->boxes; };
  draw.drawPoint = [](glm::vec3, float, DebugColor, void* c) {
    ++static_cast<Counter*>(c)->points;
  };
  draw.drawBroadPhase = true;
  drawWorld(draw, s.world);
  // 2 capsules (2 spheres, 1 edge), 2 plates (3 + 1 spheres, 3 edges + 6 tangent edges), 2 balls.
  EXPECT_EQ(count.spheres, 2 * 2 + 2 * 4 + 2 * 1);
  EXPECT_EQ(count.segments, 2 * 1 + 2 * (3 + 6));
  EXPECT_EQ(count.boxes, 6);
  Contact c;
  drawContacts(draw, std::span<const Contact>(&c, 1));
  EXPECT_EQ(count.points, 2);
  drawRay(draw, Ray{{0, 0, 5}, {0, 0, -1}}, std::nullopt);
  EXPECT_EQ(count.segments, 2 * 1 + 2 * (3 + 6) + 1 + 1);
}

}  // namespace
}  // namespace spheremesh
