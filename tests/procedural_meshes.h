#pragma once
// Procedural triangle meshes for the builder tests (outward, counter-clockwise): surfaces of
// revolution (UV sphere, capsule), a torus and a box with gridded faces.

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/triangle_mesh.h"

namespace spheremesh::procedural {

/// Pi as a float, for the meshes' angles.
inline constexpr float kPi = 3.14159265358979f;

// ---- Procedural meshes (outward, counter-clockwise) ----

// A closed surface of revolution around z from a profile (radius, z) running bottom to top,
// with the two poles as single vertices.
inline TriangleMesh revolve(const std::vector<glm::vec2>& profile, int slices) {
  TriangleMesh m;
  const int rings = static_cast<int>(profile.size());
  m.positions.push_back({0, 0, profile.front().y});
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < slices; ++s) {
      const float a = 2.0f * kPi * s / slices;
      m.positions.push_back({profile[r].x * std::cos(a), profile[r].x * std::sin(a), profile[r].y});
    }
  m.positions.push_back({0, 0, profile.back().y});
  const uint32_t top = static_cast<uint32_t>(m.positions.size() - 1);
  auto at = [&](int r, int s) {
    return static_cast<uint32_t>(1 + (r - 1) * slices + (s % slices));
  };
  for (int s = 0; s < slices; ++s) m.triangles.push_back({0, at(1, s + 1), at(1, s)});
  for (int r = 1; r < rings - 2; ++r)
    for (int s = 0; s < slices; ++s) {
      m.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  for (int s = 0; s < slices; ++s)
    m.triangles.push_back({top, at(rings - 2, s), at(rings - 2, s + 1)});
  return m;
}

inline TriangleMesh makeUvSphere(float radius, int slices, int stacks) {
  std::vector<glm::vec2> profile;
  for (int i = 0; i <= stacks; ++i) {
    const float t = -0.5f * kPi + kPi * i / stacks;
    profile.push_back({radius * std::cos(t), radius * std::sin(t)});
  }
  profile.front().x = profile.back().x = 0.0f;
  return revolve(profile, slices);
}

// Capsule along z: cylinder of half-length h, hemispherical caps of radius r.
inline TriangleMesh makeCapsule(float r, float h, int slices, int capStacks, int bodyRings) {
  std::vector<glm::vec2> profile;
  for (int i = 0; i <= capStacks; ++i) {
    const float t = -0.5f * kPi + 0.5f * kPi * i / capStacks;
    profile.push_back({r * std::cos(t), -h + r * std::sin(t)});
  }
  for (int i = 1; i < bodyRings; ++i) profile.push_back({r, -h + 2.0f * h * i / bodyRings});
  for (int i = 0; i <= capStacks; ++i) {
    const float t = 0.5f * kPi * i / capStacks;
    profile.push_back({r * std::cos(t), h + r * std::sin(t)});
  }
  profile.front().x = profile.back().x = 0.0f;
  return revolve(profile, slices);
}

// Torus around z: major radius, minor radius, nu x nv grid.
inline TriangleMesh makeTorus(float major, float minor, int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float u = 2.0f * kPi * i / nu, v = 2.0f * kPi * j / nv;
      const float rr = major + minor * std::cos(v);
      m.positions.push_back({rr * std::cos(u), rr * std::sin(u), minor * std::sin(v)});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Box [-e, e] with each face an n x n grid; faces have their own vertices (welded by prepare).
inline TriangleMesh makeBox(glm::vec3 e, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          glm::vec3 p;
          p[axis] = side * e[axis];
          p[u] = e[u] * (-1.0f + 2.0f * i / n);
          p[v] = e[v] * (-1.0f + 2.0f * j / n);
          m.positions.push_back(p);
        }
      auto at = [&](int i, int j) { return base + static_cast<uint32_t>(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // (u, v, axis) is right-handed, so counter-clockwise in (u, v) faces +axis.
          if (side > 0) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
    }
  return m;
}

}  // namespace spheremesh::procedural
