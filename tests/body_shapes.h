#pragma once
// Sphere-mesh shapes for the simulation tests (rigid bodies, origin shifts): a ball and a slab.

#include <memory>

#include <glm/glm.hpp>

#include "spheremesh/shape.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh::test {

/// A ball of radius @p r about the origin.
inline std::shared_ptr<const Shape> sphere(float r) {
  SphereMesh m;
  m.spheres = {{{0, 0, 0}, r}};
  return std::make_shared<const Shape>(m);
}

/// Rectangle @p a (x) by @p b (z) in the plane y = 0 swept by radius @p r (a box-like slab 2r
/// thick), its spheres moved by @p offset.
inline SphereMesh slabMesh(float a, float b, float r, glm::vec3 offset = glm::vec3(0.0f)) {
  SphereMesh m;
  m.spheres = {{{-a / 2, 0, -b / 2}, r},
               {{a / 2, 0, -b / 2}, r},
               {{a / 2, 0, b / 2}, r},
               {{-a / 2, 0, b / 2}, r}};
  for (Sphere& s : m.spheres) s.center += offset;
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

/// slabMesh() about the origin, as a shape.
inline std::shared_ptr<const Shape> slab(float a, float b, float r) {
  return std::make_shared<const Shape>(slabMesh(a, b, r));
}

}  // namespace spheremesh::test
