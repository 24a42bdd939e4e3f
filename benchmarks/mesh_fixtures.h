#pragma once
// Meshes shared by the benchmarks (no Bullet, no GL): the procedural 60-primitive sphere-mesh,
// a paper mesh read through the runtime's own reader, and a crude sphere-mesh over vertex
// clusters of a mesh (a stand-in for a builder result with a known primitive count).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"
#include "spheremesh/triangle_mesh_io.h"

namespace fixtures {

using namespace spheremesh;

/// A 60-primitive sphere-mesh: 24 wedges, 30 round cones, 6 isolated spheres.
inline SphereMesh proceduralMesh() {
  SphereMesh mesh;
  // A 4 x 5 sheet of spheres, gently curved, two wedges per cell: 24 triangles.
  const int rows = 4, cols = 5;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      mesh.spheres.push_back({{0.5f * j, 0.5f * i, 0.15f * std::sin(1.3f * j + 0.7f * i)},
                              0.08f + 0.04f * float((i + 2 * j) % 3)});
  auto at = [&](int i, int j) { return uint32_t(i * cols + j); };
  for (int i = 0; i + 1 < rows; ++i)
    for (int j = 0; j + 1 < cols; ++j) {
      mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  // Two tapered chains hanging off the sheet, 15 segments each: 30 round cones.
  for (int chain = 0; chain < 2; ++chain) {
    uint32_t prev = at(chain == 0 ? 0 : rows - 1, cols - 1);
    for (int k = 1; k <= 15; ++k) {
      float s = float(k);
      glm::vec3 c(2.0f + 0.18f * s, chain == 0 ? -0.1f * s : 1.5f + 0.1f * s,
                  0.3f * std::sin(0.6f * s + float(chain)));
      mesh.spheres.push_back({c, 0.14f - 0.006f * s});
      uint32_t cur = uint32_t(mesh.spheres.size() - 1);
      mesh.segments.push_back({prev, cur});
      prev = cur;
    }
  }
  // Loose spheres around: 6 sphere primitives.
  for (int k = 0; k < 6; ++k)
    mesh.spheres.push_back({{-0.4f + 0.5f * k, 2.2f, 0.2f * float(k % 2)}, 0.1f + 0.02f * k});
  return mesh;
}

/// The mesh file at @p path read by the runtime's reader, or an empty mesh when it is missing
/// or unreadable (benchmarks then skip).
inline TriangleMesh readMesh(const std::string& path) {
  try {
    return parseTriangleMesh(readFile(path), path);
  } catch (const Error&) {
    return {};
  }
}

// A crude sphere-mesh over @p clusters vertex clusters of @p mesh (see the file comment).
inline SphereMesh crudeModel(const TriangleMesh& mesh, size_t clusters) {
  const size_t n = mesh.positions.size();
  std::vector<glm::vec3> normal(n, glm::vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 f = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                   mesh.positions[t.z] - mesh.positions[t.x]);
    for (int k = 0; k < 3; ++k) normal[t[k]] += f;
  }
  // Farthest-point seeds, then nearest-seed assignment.
  std::vector<size_t> seeds = {0};
  std::vector<float> d2(n, std::numeric_limits<float>::infinity());
  std::vector<uint32_t> owner(n, 0);
  for (size_t s = 0; s < clusters; ++s) {
    const glm::vec3 c = mesh.positions[seeds[s]];
    for (size_t i = 0; i < n; ++i) {
      const float d = glm::dot(mesh.positions[i] - c, mesh.positions[i] - c);
      if (d < d2[i]) {
        d2[i] = d;
        owner[i] = uint32_t(s);
      }
    }
    if (s + 1 < clusters)
      seeds.push_back(size_t(std::max_element(d2.begin(), d2.end()) - d2.begin()));
  }
  std::vector<glm::vec3> centroid(clusters, glm::vec3(0.0f)), nsum(clusters, glm::vec3(0.0f));
  std::vector<float> count(clusters, 0.0f), spread(clusters, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    centroid[owner[i]] += mesh.positions[i];
    nsum[owner[i]] += normal[i];
    count[owner[i]] += 1.0f;
  }
  for (size_t s = 0; s < clusters; ++s) centroid[s] /= std::max(1.0f, count[s]);
  for (size_t i = 0; i < n; ++i)
    spread[owner[i]] += glm::length(mesh.positions[i] - centroid[owner[i]]);
  // Push the centre inward by half the cluster's spread (a one-sided patch of the body; a
  // cluster around a leg has a cancelling normal sum and stays on the axis), then take the
  // radius that reaches the cluster's vertices on average.
  std::vector<glm::vec3> centre(clusters);
  std::vector<float> reach(clusters, 0.0f);
  for (size_t s = 0; s < clusters; ++s) {
    const float r = 0.5f * spread[s] / std::max(1.0f, count[s]);
    const float len = glm::length(nsum[s]);
    const glm::vec3 inward = len > 0 ? -nsum[s] / len : glm::vec3(0.0f);
    centre[s] = centroid[s] + r * inward * std::min(1.0f, len / std::max(1e-30f, count[s]));
  }
  for (size_t i = 0; i < n; ++i)
    reach[owner[i]] += glm::length(mesh.positions[i] - centre[owner[i]]);
  SphereMesh model;
  for (size_t s = 0; s < clusters; ++s)
    model.spheres.push_back({centre[s], reach[s] / std::max(1.0f, count[s])});
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = owner[t[k]], b = owner[t[(k + 1) % 3]];
      if (a != b) edges.insert({std::min(a, b), std::max(a, b)});
    }
  for (const auto& [a, b] : edges) model.segments.push_back({a, b});
  return model;
}

}  // namespace fixtures
