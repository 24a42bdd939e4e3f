#pragma once
/// @file sphere_mesh_view.h
/// A sphere-mesh on screen: its spheres plus interpolated spheres sampled densely enough for
/// the current zoom (re-sampled when the pixel size or the blend range moves enough), with the
/// boundary/structure blend of the seed paper's Figure 4.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/viewer/camera.h"
#include "spheremesh/viewer/sampling.h"
#include "spheremesh/viewer/sphere_renderer.h"
#include "spheremesh/viewer/wedge_face_renderer.h"

namespace spheremesh::viewer {

/// Settings of a SphereMeshView; change them freely between frames.
struct SphereMeshViewStyle {
  float blend = 0.0f;               ///< 0: boundary (true radii), 1: structure (thin elements).
  float thinRadius = 0.0f;          ///< Structure radius, world units; 0: 0.4% of the diagonal.
  float pixelTolerance = 0.5f;      ///< Deepest valley between samples allowed, in pixels.
  size_t maxInstances = 3'000'000;  ///< Sampling budget (see SamplingSettings::maxInstances).
  SamplingColors colors;            ///< Colours per kind of sphere.
  int highlight = -1;     ///< Sphere of S drawn highlighted (e.g. the picked one), -1: none.
  glm::mat4 model{1.0f};  ///< Model to world.
};

/// Owns the sampled instances of one sphere-mesh and draws them. Needs a current GL context.
class SphereMeshView {
 public:
  /// Creates the renderer (compiles shaders); the mesh starts empty.
  SphereMeshView() = default;

  /// Replaces the sphere-mesh (indices must be in range); it is re-sampled on the next
  /// update(). Cheap enough to call on every frame of an editing drag.
  void setMesh(const SphereMesh& mesh);
  /// The sphere-mesh shown.
  const SphereMesh& mesh() const { return mesh_; }
  /// Re-samples when needed for @p camera in @p viewport: the pixel size at the mesh's nearest
  /// bound changed by more than 1.5x, the blend left the sampled range, or the mesh or style
  /// changed. Returns true when it re-sampled.
  bool update(const Camera& camera, const Viewport& viewport);
  /// Draws the current sampling.
  void draw(const Frame& frame) const;
  /// The structure radius in effect (style.thinRadius, or its default).
  float thinRadius() const;
  /// Instances drawn.
  size_t instanceCount() const { return renderer_.instanceCount(); }
  /// Flat wedge-face triangles drawn (two per triangle element whose wedge has them).
  size_t faceTriangleCount() const { return faces_.triangleCount(); }
  /// The tolerance of the current sampling, world units (after the instance budget).
  float tolerance() const { return sampledTolerance_; }

  SphereMeshViewStyle style;  ///< How it is drawn.

 private:
  // The triangles whose wedge has flat faces at both ends of the blend range and at @p blend.
  std::vector<uint8_t> trianglesWithFaces(float low, float high, float blend) const;
  // Rebuilds the wedge faces of the flagged triangles at the current blend; false when one of
  // them has none there (the sampling must then cover its interior).
  bool rebuildFaces();

  SphereMesh mesh_;
  SphereRenderer renderer_;
  WedgeFaceRenderer faces_;
  std::vector<uint8_t> facesDrawn_;
  float facesBlend_ = -1.0f;
  bool dirty_ = true;
  float sampledTolerance_ = 0.0f, requestedTolerance_ = 0.0f;
  float sampledLow_ = 0.0f, sampledHigh_ = 0.0f, sampledThin_ = -1.0f;
  float sampledPixelTolerance_ = 0.0f;
  size_t sampledBudget_ = 0;
  SamplingColors lastColors_;
};

}  // namespace spheremesh::viewer
