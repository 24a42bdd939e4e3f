#pragma once
/// @file scenes.h
/// The demo scenes, GL-free (runtime only), so the windowed demos, their headless runs, the
/// determinism test and the simulation benchmark all build exactly the same worlds:
///  - cloth over a static sphere-mesh (a dome of wedges ringed by round cones, 60 primitives);
///  - cloth held at its corners over an animated sphere-mesh (a heaving, pulsing sheet of
///    wedges and a sweeping capsule arm) that pushes up into it;
///  - sphere-mesh rigid bodies (capsules, tapered cones, slabs, dumbbells, tripods) tumbling onto
///    static sphere-mesh scenery (a ramp and a ring of capsules).
/// Header-only on purpose: tests and benchmarks include it by relative path without linking
/// anything of demos/.

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "spheremesh/physics_world.h"

namespace spheremesh::demo {

/// A dome of wedges (centre sphere, two rings of @p sectors spheres) on a ring of round cones:
/// 3 * sectors wedges + sectors cones (60 primitives for 15 sectors), apex at height @p top.
inline SphereMesh domeMesh(int sectors = 15, float radius = 0.6f, float top = 0.9f) {
  SphereMesh m;
  const float pi = std::numbers::pi_v<float>;
  m.spheres.push_back({{0, top, 0}, 0.07f});
  for (int ring = 1; ring <= 2; ++ring)
    for (int s = 0; s < sectors; ++s) {
      float a = 2 * pi * (s + 0.5f * (ring - 1)) / sectors;
      float rr = radius * ring / 2.0f;
      float y = top - 0.35f * float(ring * ring) / 4.0f * 1.6f;
      float bump = 0.02f * std::sin(3.0f * a);
      m.spheres.push_back({{rr * std::cos(a), y + bump, rr * std::sin(a)}, 0.05f + 0.015f * ring});
    }
  auto ringIndex = [sectors](int ring, int s) {
    return uint32_t(1 + (ring - 1) * sectors + ((s % sectors) + sectors) % sectors);
  };
  for (int s = 0; s < sectors; ++s) {
    m.triangles.push_back({0, ringIndex(1, s + 1), ringIndex(1, s)});
    m.triangles.push_back({ringIndex(1, s), ringIndex(1, s + 1), ringIndex(2, s)});
    m.triangles.push_back({ringIndex(1, s + 1), ringIndex(2, s + 1), ringIndex(2, s)});
  }
  // A rim of round cones around the base, slightly below and outside the dome's edge.
  uint32_t base = uint32_t(m.spheres.size());
  for (int s = 0; s < sectors; ++s) {
    float a = 2 * pi * (s + 0.5f) / sectors;
    float rim = radius * 1.12f;
    m.spheres.push_back({{rim * std::cos(a), 0.12f, rim * std::sin(a)}, 0.06f + 0.03f * (s % 2)});
  }
  for (int s = 0; s < sectors; ++s)
    m.segments.push_back({base + uint32_t(s), base + uint32_t((s + 1) % sectors)});
  return m;
}

/// The animated collider: a 3 x 3 sheet of wedges whose spheres heave in a travelling wave and
/// pulse in radius, and a capsule arm sweeping round under the cloth; @p frames keyframes over a
/// @p period second loop.
inline std::shared_ptr<const DeformingShape> animatedBlob(int frames = 48, float period = 3.0f) {
  SphereMesh m;
  const int n = 3;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.spheres.push_back({{0, 0, 0}, 0.1f});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      uint32_t a = uint32_t(j * n + i), b = a + 1, c = a + n, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  uint32_t arm = uint32_t(m.spheres.size());
  m.spheres.push_back({{0, 0, 0}, 0.1f});
  m.spheres.push_back({{0, 0, 0}, 0.1f});
  m.segments.push_back({arm, arm + 1});
  const float pi = std::numbers::pi_v<float>;
  std::vector<SphereKeyframe> keys;
  for (int f = 0; f <= frames; ++f) {
    float t = period * float(f) / float(frames), ph = 2 * pi * float(f) / float(frames);
    SphereKeyframe k;
    k.time = t;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        float x = -0.45f + 0.45f * i, z = -0.45f + 0.45f * j;
        float y = 0.62f + 0.2f * std::sin(ph + 1.3f * i + 0.7f * j);
        float r = 0.09f + 0.04f * std::sin(2 * ph + i + 2.0f * j);
        k.spheres.push_back({{x, y, z}, r});
      }
    float a = ph;
    k.spheres.push_back({{0.1f * std::cos(a), 0.25f, 0.1f * std::sin(a)}, 0.08f});
    k.spheres.push_back({{0.85f * std::cos(a), 0.5f, 0.85f * std::sin(a)}, 0.06f});
    keys.push_back(std::move(k));
  }
  return std::make_shared<const DeformingShape>(m, std::move(keys), true);
}

/// Which scene.
enum class Scene { Cloth, AnimatedCloth, Rigid };

/// Scene size knobs (the defaults are the demo; tests use smaller ones).
struct SceneSettings {
  uint32_t clothResolution = 64;  ///< Particles along each side of the cloth.
  uint32_t bodyCount = 60;        ///< Dynamic bodies in the rigid scene.
  int substeps = 10;              ///< XPBD substeps per 1/60 s step.
};

/// Fills @p world (created with worldSettings(@p settings)) with @p scene.
inline void buildScene(PhysicsWorld& world, Scene scene, const SceneSettings& settings = {}) {
  if (scene == Scene::Cloth || scene == Scene::AnimatedCloth) {
    uint32_t n = settings.clothResolution;
    ClothDef cloth = makeGridCloth({-1.0f, 1.4f, -1.0f}, {2.0f, 0, 0}, {0, 0.05f, 2.0f}, n, n);
    cloth.thickness = 0.02f;
    cloth.bendCompliance = 2e-3f;
    if (scene == Scene::Cloth) {
      RigidBodyDef dome;
      dome.type = RigidBodyType::Static;
      dome.shape = std::make_shared<const Shape>(domeMesh());
      world.createBody(dome);
    } else {
      DeformingColliderDef def;
      def.animation = animatedBlob();
      world.createDeformingCollider(def);
      // A trampoline held at its corners, the blob heaving up into it from below.
      cloth = makeGridCloth({-1.0f, 0.8f, -1.0f}, {2.0f, 0, 0}, {0, 0, 2.0f}, n, n);
      cloth.thickness = 0.02f;
      cloth.bendCompliance = 2e-3f;
      cloth.stretchCompliance = 2e-6f;
      cloth.pinned = {0, n - 1, n * (n - 1), n * n - 1};
    }
    world.createCloth(cloth);
    return;
  }
  // Rigid: a ramp and a ring of capsules as static scenery, bodies dropped in a loose grid.
  RigidBodyDef ramp;
  ramp.type = RigidBodyType::Static;
  {
    SphereMesh m;
    m.spheres = {{{-0.8f, 0, -0.7f}, 0.06f},
                 {{0.8f, 0, -0.7f}, 0.06f},
                 {{0.8f, 0, 0.7f}, 0.06f},
                 {{-0.8f, 0, 0.7f}, 0.06f}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    ramp.shape = std::make_shared<const Shape>(m);
  }
  ramp.position = {-0.9f, 0.55f, 0};
  ramp.orientation = glm::angleAxis(-0.45f, glm::vec3(0, 0, 1));
  world.createBody(ramp);
  RigidBodyDef ring;
  ring.type = RigidBodyType::Static;
  {
    SphereMesh m;
    const int k = 10;
    for (int i = 0; i < k; ++i) {
      float a = 2 * std::numbers::pi_v<float> * i / k;
      m.spheres.push_back({{1.4f * std::cos(a), 0.12f, 1.4f * std::sin(a)}, 0.12f});
    }
    for (int i = 0; i < k; ++i) m.segments.push_back({uint32_t(i), uint32_t((i + 1) % k)});
    ring.shape = std::make_shared<const Shape>(m);
  }
  ring.position = {0.6f, 0, 0};
  world.createBody(ring);

  std::vector<std::shared_ptr<const Shape>> shapes;
  {
    SphereMesh capsule;  // 1 cone
    capsule.spheres = {{{-0.15f, 0, 0}, 0.07f}, {{0.15f, 0, 0}, 0.07f}};
    capsule.segments = {{0, 1}};
    SphereMesh cone;  // tapered
    cone.spheres = {{{-0.14f, 0, 0}, 0.1f}, {{0.16f, 0, 0}, 0.04f}};
    cone.segments = {{0, 1}};
    SphereMesh slab;  // 2 wedges
    slab.spheres = {{{-0.15f, 0, -0.1f}, 0.04f},
                    {{0.15f, 0, -0.1f}, 0.04f},
                    {{0.15f, 0, 0.1f}, 0.04f},
                    {{-0.15f, 0, 0.1f}, 0.04f}};
    slab.triangles = {{0, 1, 2}, {0, 2, 3}};
    SphereMesh dumbbell;  // 2 balls on a thin bar
    dumbbell.spheres = {{{-0.17f, 0, 0}, 0.08f}, {{0.17f, 0, 0}, 0.08f}, {{0, 0, 0}, 0.03f}};
    dumbbell.segments = {{0, 2}, {2, 1}};
    SphereMesh tripod;  // three cones from a hub
    tripod.spheres = {{{0, 0, 0}, 0.06f},
                      {{0.18f, -0.05f, 0}, 0.035f},
                      {{-0.09f, -0.05f, 0.156f}, 0.035f},
                      {{-0.09f, -0.05f, -0.156f}, 0.035f},
                      {{0, 0.16f, 0}, 0.03f}};
    tripod.segments = {{0, 1}, {0, 2}, {0, 3}, {0, 4}};
    for (const SphereMesh* m : {&capsule, &cone, &slab, &dumbbell, &tripod})
      shapes.push_back(std::make_shared<const Shape>(*m));
  }
  for (uint32_t i = 0; i < settings.bodyCount; ++i) {
    RigidBodyDef d;
    d.shape = shapes[i % shapes.size()];
    uint32_t layer = i / 16, cell = i % 16;
    d.position = {-1.0f + 0.4f * float(cell % 4) + 0.05f * float(layer % 2), 1.3f + 0.35f * layer,
                  -0.6f + 0.4f * float(cell / 4)};
    d.orientation = glm::angleAxis(0.9f * float(i), glm::normalize(glm::vec3(1.0f, 0.5f, 0.3f)));
    d.angularVelocity = {0.5f * float(i % 3), 0.3f, -0.4f * float(i % 2)};
    d.restitution = 0.15f;
    d.density = 600.0f;
    world.createBody(d);
  }
}

/// The world settings every scene uses.
inline PhysicsSettings worldSettings(const SceneSettings& settings = {}) {
  PhysicsSettings w;
  w.substeps = settings.substeps;
  return w;
}

}  // namespace spheremesh::demo
