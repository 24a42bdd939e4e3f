#pragma once
/// @file mesh_distance.h
/// Per-vertex distances of a target mesh to a sphere-mesh, for colouring the mesh (the seed
/// paper's Figure 5). GL-free.

#include <vector>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh::viewer {

/// Exact distance of each vertex of @p mesh to the solid of @p sphereMesh: |signed distance|
/// through the runtime's Shape, as the assessment measures mesh -> sphere-mesh, so the colours
/// agree with the Hausdorff figures (a vertex inside the solid is as far off as one outside).
/// Throws spheremesh::Error for an invalid or empty sphere-mesh.
std::vector<float> vertexDistances(const TriangleMesh& mesh, const SphereMesh& sphereMesh);

}  // namespace spheremesh::viewer
