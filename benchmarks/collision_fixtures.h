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

#include "mesh_fixtures.h"
#include "spheremesh/shape.h"
#include "spheremesh/triangle_mesh.h"

#if SPHEREMESH_HAVE_BULLET
#include <btBulletCollisionCommon.h>
#endif

namespace fixtures {

using namespace spheremesh;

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
