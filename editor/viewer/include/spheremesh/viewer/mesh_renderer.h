#pragma once
/// @file mesh_renderer.h
/// The target triangle mesh, drawn semi-transparent over the opaque impostors (depth tested
/// against them, so their intersections show), optionally coloured by a per-vertex scalar.

#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/triangle_mesh.h"
#include "spheremesh/viewer/frame.h"

namespace spheremesh::viewer {

/// How the mesh is drawn.
struct MeshStyle {
  float opacity = 0.35f;                ///< Alpha of every fragment, in [0, 1].
  glm::vec3 color{0.55f, 0.7f, 0.95f};  ///< Colour when not coloured by scalar.
  bool colorByScalar = false;           ///< Use the uploaded scalars with viridis.
  glm::vec2 scalarRange{0.0f, 0.0f};    ///< Scalars mapped to 0 and 1; auto when equal.
  /// Blend only the nearest mesh layer (a depth-only pass first, then colour with depth equal),
  /// which reads better on non-convex meshes than every layer blended in arbitrary order. The
  /// depth-only pass writes depth: draw it after everything opaque.
  bool nearestLayerOnly = true;
  glm::mat4 model{1.0f};  ///< Model to world (rigid or uniformly scaled).
};

/// GPU buffers of one triangle mesh and its program.
class MeshRenderer {
 public:
  /// Compiles the mesh shaders; throws spheremesh::Error with the GL log on failure.
  MeshRenderer();
  /// Frees the GL objects.
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  /// Uploads @p mesh with area-weighted vertex normals and, when @p scalars is not empty, one
  /// scalar per vertex (throws spheremesh::Error when the count differs).
  void upload(const TriangleMesh& mesh, std::span<const float> scalars = {});
  /// Draws with alpha blending, depth test on; restores blending and depth mask after.
  void draw(const Frame& frame, const MeshStyle& style) const;
  /// Smallest and largest uploaded scalar ((0, 0) when none).
  glm::vec2 scalarBounds() const { return scalarBounds_; }
  /// Triangles uploaded.
  size_t triangleCount() const { return indexCount_ / 3; }

 private:
  unsigned program_ = 0, vao_ = 0, vertices_ = 0, indices_ = 0;
  size_t indexCount_ = 0;
  bool hasScalars_ = false;
  glm::vec2 scalarBounds_{0.0f};
};

}  // namespace spheremesh::viewer
