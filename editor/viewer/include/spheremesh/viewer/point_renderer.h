#pragma once
/// @file point_renderer.h
/// Point clouds as splats: one small disc per point in its tangent plane (or facing the viewer
/// when it has no normal), opaque and depth tested.

#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/viewer/frame.h"

namespace spheremesh::viewer {

/// How splats are drawn.
struct PointStyle {
  float radius = 0.01f;                  ///< Disc radius, world units.
  glm::vec3 color{0.35f, 0.75f, 0.55f};  ///< Colour of every splat.
  glm::mat4 model{1.0f};                 ///< Model to world.
};

/// GPU buffers of one point cloud and the splat program.
class PointRenderer {
 public:
  /// Compiles the splat shaders; throws spheremesh::Error with the GL log on failure.
  PointRenderer();
  /// Frees the GL objects.
  ~PointRenderer();
  PointRenderer(const PointRenderer&) = delete;
  PointRenderer& operator=(const PointRenderer&) = delete;

  /// Uploads @p positions and @p normals (same count, or empty: discs face the viewer).
  void upload(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
  /// Draws the splats.
  void draw(const Frame& frame, const PointStyle& style) const;
  /// Points uploaded.
  size_t pointCount() const { return count_; }

 private:
  unsigned program_ = 0, vao_ = 0, quad_ = 0, points_ = 0;
  size_t count_ = 0;
};

/// A splat radius that closes the gaps of @p count points spread over a surface of about the
/// size of a box with diagonal @p diagonal (heuristic: 0.75 diagonal / sqrt(count)).
float defaultSplatRadius(float diagonal, size_t count);

}  // namespace spheremesh::viewer
