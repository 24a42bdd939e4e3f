#pragma once
/// @file camera.h
/// The orbit camera shared by the viewer, the editor and the demos: trackball orbit, pan, zoom,
/// fit-to-view, perspective or orthographic projection, and rays through pixels for picking.
/// GL-free (GLM only), so it is unit-tested without a context.

#include <glm/ext/quaternion_float.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/sphere_mesh.h"

namespace spheremesh::viewer {

/// A ray in world space; direction is unit length.
struct Ray {
  glm::vec3 origin{0.0f};                  ///< Start point.
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  ///< Unit direction.
};

/// Size in pixels of what is drawn into (a framebuffer or a window).
struct Viewport {
  int width = 1;   ///< Pixels across, >= 1.
  int height = 1;  ///< Pixels down, >= 1.

  /// Width over height.
  float aspect() const { return float(width) / float(height > 0 ? height : 1); }
};

/// An orbit camera looking at target from distance along its orientation's +Z (view space is
/// right-handed, looking down -Z, as OpenGL). A plain value: fields may be set directly.
struct Camera {
  glm::vec3 target{0.0f};  ///< The point orbited around and looked at.
  float distance = 3.0f;   ///< Eye to target, > 0; also sizes the ortho view.
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  ///< Rotation from view space to world space.
  float fovY = 0.6981317f;      ///< Vertical field of view (perspective), radians.
  bool orthographic = false;    ///< Orthographic instead of perspective.
  glm::vec3 sceneCenter{0.0f};  ///< Centre of a sphere bounding the scene...
  float sceneRadius = 1.0f;     ///< ...and its radius: they set near and far.

  /// The eye position in world space.
  glm::vec3 eye() const;
  /// World-to-view matrix.
  glm::mat4 view() const;
  /// View-to-clip matrix for a viewport of @p aspect (width / height), OpenGL conventions.
  glm::mat4 projection(float aspect) const;
  /// Near plane distance along -Z in view space (may be negative in orthographic mode, where
  /// the eye plane may cut the scene).
  float nearPlane() const;
  /// Far plane distance along -Z in view space.
  float farPlane() const;
  /// Half the height of the view volume in world units at view depth @p depth (> 0); constant
  /// (distance * tan(fovY / 2)) in orthographic mode, so toggling keeps the target's size.
  float halfHeightAt(float depth) const;
  /// World size of one pixel at view depth @p depth for a viewport @p viewportHeight pixels high.
  float pixelSize(float depth, int viewportHeight) const;
  /// The ray through @p pixel (window coordinates: x right, y down, in pixels; pixel centres at
  /// +0.5). Perspective rays start at the eye; orthographic ones on the near plane.
  Ray rayThroughPixel(glm::vec2 pixel, const Viewport& viewport) const;

  /// Trackball rotation (Shoemake's arcball with Bell's hyperbolic rim) for a drag from
  /// @p fromPixel to @p toPixel: the scene turns as if grabbed at the cursor.
  void orbit(glm::vec2 fromPixel, glm::vec2 toPixel, const Viewport& viewport);
  /// Moves the target so the scene follows a drag of @p deltaPixels (x right, y down).
  void pan(glm::vec2 deltaPixels, const Viewport& viewport);
  /// Multiplies the distance by @p factor (< 1 zooms in), kept within the scene's scale.
  void zoom(float factor);
  /// Looks at the sphere (@p center, @p radius) from the current direction so it fills the
  /// viewport of @p aspect, and makes it the scene sphere (near/far follow).
  void fit(glm::vec3 center, float radius, float aspect);
  /// fit() for the bounding sphere of @p bounds.
  void fit(const Bounds& bounds, float aspect);
};

}  // namespace spheremesh::viewer
