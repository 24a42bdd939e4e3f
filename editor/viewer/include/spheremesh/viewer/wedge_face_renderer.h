#pragma once
/// @file wedge_face_renderer.h
/// The flat faces of a sphere-mesh's wedges (each triangle's two tangent triangles), drawn as
/// opaque geometry lit like the impostors. A wedge's interior is then exact and costs two
/// triangles instead of a 2D grid of interpolated-sphere impostors, which overdrew every pixel
/// hundreds of times (benchmarks/README.md, "Viewer frame time").

#include <cstddef>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "spheremesh/viewer/frame.h"

namespace spheremesh::viewer {

/// GPU buffer of wedge faces and their program. Needs a current GL context.
class WedgeFaceRenderer {
 public:
  /// Compiles the face shaders; throws spheremesh::Error with the GL log on failure.
  WedgeFaceRenderer();
  /// Frees the GL objects.
  ~WedgeFaceRenderer();
  WedgeFaceRenderer(const WedgeFaceRenderer&) = delete;             ///< Owns GL objects.
  WedgeFaceRenderer& operator=(const WedgeFaceRenderer&) = delete;  ///< Owns GL objects.

  /// Uploads triangles: three positions each, with a unit normal per position.
  void upload(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals);
  /// Draws them opaque, depth tested and written, in @p color, placed by @p model.
  void draw(const Frame& frame, const glm::mat4& model, const glm::vec4& color) const;
  /// Triangles uploaded.
  size_t triangleCount() const { return vertexCount_ / 3; }

 private:
  unsigned program_ = 0, vao_ = 0, vertices_ = 0;
  size_t vertexCount_ = 0;
};

}  // namespace spheremesh::viewer
