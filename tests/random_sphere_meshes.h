#pragma once
// Seeded random sphere-meshes for the geometry and query tests.

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "spheremesh/sphere_mesh.h"

namespace spheremesh::test_support {

/// A random sphere-mesh whose elements join nearby spheres (like a built one), plus a few
// isolated spheres, a duplicate segment side and zero radii to exercise canonicalisation.
inline SphereMesh randomMesh(uint32_t seed, int sphereCount = 40) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), r(0.0f, 0.25f);
  SphereMesh mesh;
  for (int i = 0; i < sphereCount; ++i)
    mesh.spheres.push_back({{u(rng), u(rng), u(rng)}, i % 7 == 0 ? 0.0f : r(rng)});
  auto nearest = [&](uint32_t i, int k) {
    std::vector<uint32_t> order(mesh.spheres.size());
    for (uint32_t j = 0; j < order.size(); ++j) order[j] = j;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      float da = glm::length(mesh.spheres[a].center - mesh.spheres[i].center);
      float db = glm::length(mesh.spheres[b].center - mesh.spheres[i].center);
      return da < db || (da == db && a < b);
    });
    return order[1 + k];
  };
  std::set<std::pair<uint32_t, uint32_t>> segs;
  std::set<std::array<uint32_t, 3>> tris;
  for (uint32_t i = 0; i + 4 < mesh.spheres.size(); ++i) {
    int pick = int(rng() % 3);
    if (pick == 0) {
      uint32_t j = nearest(i, int(rng() % 2));
      if (segs.insert(std::minmax(i, j)).second) mesh.segments.push_back({i, j});
    } else if (pick == 1) {
      uint32_t j = nearest(i, 0), k = nearest(i, 1);
      std::array<uint32_t, 3> key{i, j, k};
      std::sort(key.begin(), key.end());
      if (tris.insert(key).second) mesh.triangles.push_back({i, j, k});
    }
  }
  return mesh;
}

}  // namespace spheremesh::test_support
