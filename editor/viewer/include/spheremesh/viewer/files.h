#pragma once
/// @file files.h
/// The viewer's file inputs: sphere-meshes, triangle meshes (the target drawn beside the
/// sphere-mesh) and point clouds with normals. Every reader throws spheremesh::Error with a
/// one-line message that starts with the path.

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh::viewer {

/// Points with optional normals (empty, or one unit normal per point).
struct PointCloud {
  std::vector<glm::vec3> positions;  ///< Point positions.
  std::vector<glm::vec3> normals;    ///< Unit normals, empty when the file had none.
};

/// Reads a sphere-mesh file (any format runtime's readSphereMesh() knows) and validates it.
SphereMesh readSphereMeshFile(const std::string& path);

/// Reads a triangle mesh: through the builder's readTriangleMesh() (OBJ, OFF, PLY, STL) when
/// it is built, else through the viewer's own OBJ/OFF reader (polygons fanned into triangles).
TriangleMesh readTriangleMeshFile(const std::string& path);

/// Reads the vertex element of a PLY (ascii, binary_little_endian or binary_big_endian):
/// x, y, z and, when present, nx, ny, nz (float or double); faces and other elements ignored.
PointCloud readPointCloudPly(const std::string& path);

/// True when readTriangleMeshFile() goes through the builder (else the viewer's fallback).
bool usesBuilderMeshReader();

}  // namespace spheremesh::viewer
