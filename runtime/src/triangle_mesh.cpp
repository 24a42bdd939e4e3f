#include "spheremesh/triangle_mesh.h"

#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "spheremesh/error.h"

namespace spheremesh {

void validateOrThrow(const TriangleMesh& mesh, const std::string& context) {
  const std::string prefix = context.empty() ? std::string() : context + ": ";
  if (mesh.triangles.empty()) throw Error(prefix + "mesh has no faces");
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(prefix + "vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  const size_t n = mesh.positions.size();
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] >= n)
        throw Error(prefix + "face " + std::to_string(f) + ": vertex index " +
                    std::to_string(mesh.triangles[f][k]) + " out of range (" + std::to_string(n) +
                    " vertices)");
}

float boundingBoxDiagonal(const TriangleMesh& mesh) {
  if (mesh.positions.empty()) return 0.0f;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return glm::length(hi - lo);
}

}  // namespace spheremesh
