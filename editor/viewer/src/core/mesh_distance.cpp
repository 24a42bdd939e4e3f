#include "spheremesh/viewer/mesh_distance.h"

#include <cmath>

#include "spheremesh/shape.h"

namespace spheremesh::viewer {

std::vector<float> vertexDistances(const TriangleMesh& mesh, const SphereMesh& sphereMesh) {
  ShapeSettings settings;
  // The candidate grid costs a few milliseconds once and makes each query about 4x cheaper, so
  // it pays from a few thousand vertices (the Shape leaves it out past 256 primitives anyway).
  settings.candidateGrid = mesh.positions.size() > 2000;
  settings.rayPieces = false;  // distances only: no ray casts
  const Shape shape(sphereMesh, settings);
  std::vector<float> d(mesh.positions.size());
  shape.signedDistances(mesh.positions, d);
  for (float& x : d) x = std::abs(x);
  return d;
}

}  // namespace spheremesh::viewer
