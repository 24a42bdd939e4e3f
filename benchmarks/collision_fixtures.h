#pragma once
// Shared fixtures of the collision benchmarks (bench_raycast, bench_pair, bench_world): the
// procedural ~60-primitive sphere-mesh of bench_distance, a minimal OBJ reader for the shared
// meshes, and conversions of sphere-mesh primitives to Bullet shapes (one btMultiSphereShape
// per primitive: Bullet's multi-sphere is the convex hull of its spheres, the same solid).

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "spheremesh/shape.h"
#include "spheremesh/triangle_mesh.h"

#if SPHEREMESH_HAVE_BULLET
#include <btBulletCollisionCommon.h>
#endif

namespace fixtures {

using namespace spheremesh;

// A 4 x 5 gently curved sheet of 24 wedges, two tapered chains of 15 round cones, 6 loose
// spheres: 60 primitives, about 2.7 x 3.5 x 0.9 units.
inline SphereMesh proceduralMesh() {
  SphereMesh mesh;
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
  for (int k = 0; k < 6; ++k)
    mesh.spheres.push_back({{-0.4f + 0.5f * k, 2.2f, 0.2f * float(k % 2)}, 0.1f + 0.02f * k});
  return mesh;
}

// Positions and faces of an OBJ file (fan-triangulated, negative indices relative); empty when
// the file cannot be read.
inline TriangleMesh readObj(const std::string& path) {
  TriangleMesh m;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      glm::vec3 p;
      ls >> p.x >> p.y >> p.z;
      m.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<uint32_t> idx;
      std::string tok;
      while (ls >> tok) {
        const long i = std::stol(tok.substr(0, tok.find('/')));
        idx.push_back(uint32_t(i < 0 ? long(m.positions.size()) + i : i - 1));
      }
      for (size_t k = 2; k < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k - 1], idx[k]});
    }
  }
  return m;
}

#if SPHEREMESH_HAVE_BULLET

inline btVector3 bt(glm::vec3 v) {
  return {v.x, v.y, v.z};
}

// A btMultiSphereShape over the evaluated corner spheres of @p prim. Bullet adds no margin to a
// multi-sphere beyond its radii (its margin is the radius part), so the solid is the same.
inline std::unique_ptr<btMultiSphereShape> multiSphere(const Primitive& prim) {
  btVector3 pos[3];
  btScalar rad[3];
  for (int i = 0; i < prim.cornerCount; ++i) {
    pos[i] = bt(prim.corners[i].center);
    rad[i] = prim.corners[i].radius;
  }
  return std::make_unique<btMultiSphereShape>(pos, rad, prim.cornerCount);
}

// A Bullet compound of one multi-sphere per primitive of @p shape (owns its children).
struct BulletCompound {
  std::vector<std::unique_ptr<btMultiSphereShape>> children;
  std::unique_ptr<btCompoundShape> compound;
  explicit BulletCompound(const Shape& shape) {
    compound = std::make_unique<btCompoundShape>(true, int(shape.primitives().size()));
    btTransform id;
    id.setIdentity();
    for (const Primitive& p : shape.primitives()) {
      children.push_back(multiSphere(p));
      compound->addChildShape(id, children.back().get());
    }
  }
};

// A btBvhTriangleMeshShape of @p mesh (owns the index arrays).
struct BulletTriangleMesh {
  std::vector<int> indices;
  std::vector<btScalar> vertices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  explicit BulletTriangleMesh(const TriangleMesh& mesh) {
    for (const glm::uvec3& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) indices.push_back(int(t[k]));
    for (const glm::vec3& p : mesh.positions) vertices.insert(vertices.end(), {p.x, p.y, p.z});
    array = std::make_unique<btTriangleIndexVertexArray>(
        int(mesh.triangles.size()), indices.data(), int(3 * sizeof(int)),
        int(mesh.positions.size()), vertices.data(), int(3 * sizeof(btScalar)));
    shape = std::make_unique<btBvhTriangleMeshShape>(array.get(), true);
  }
};

#endif

}  // namespace fixtures
