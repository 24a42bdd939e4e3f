#pragma once
/// @file triangle_mesh.h
/// A plain indexed triangle mesh: the input the builder consumes and the target the assessment
/// measures against. No connectivity structure; readers are in triangle_mesh_io.h (OBJ, OFF,
/// PLY, STL) and gltf_io.h (tinygltf).

#include <string>
#include <vector>

#include <glm/ext/vector_uint3.hpp>
#include <glm/vec3.hpp>

namespace spheremesh {

/// An indexed triangle soup/mesh: positions and counter-clockwise (outward) triangles.
struct TriangleMesh {
  std::vector<glm::vec3> positions;   ///< Vertex positions.
  std::vector<glm::uvec3> triangles;  ///< Vertex indices, three per face.
};

/// Throws spheremesh::Error naming the first problem: no faces, a non-finite position, or an
/// index out of range. @p context (usually a file name) prefixes the message.
void validateOrThrow(const TriangleMesh& mesh, const std::string& context = {});

/// Length of the diagonal of @p mesh's bounding box (0 for an empty mesh); the unit in which
/// Table 1 of the seed paper reports distances.
float boundingBoxDiagonal(const TriangleMesh& mesh);

}  // namespace spheremesh
