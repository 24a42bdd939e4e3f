#pragma once
/// @file frame.h
/// What every renderer needs to draw one frame: matrices, projection kind, near plane, light.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "spheremesh/viewer/camera.h"

namespace spheremesh::viewer {

/// The per-frame drawing state shared by the renderers; build it with makeFrame().
struct Frame {
  glm::mat4 view{1.0f};        ///< World to view.
  glm::mat4 projection{1.0f};  ///< View to clip.
  bool orthographic = false;   ///< Projection kind (the impostors cast rays accordingly).
  float nearPlane = 0.1f;      ///< Near plane distance along -Z, view space.
  Viewport viewport;           ///< Pixels drawn into.
  glm::vec3 lightDirection{0.35f, 0.55f, 0.76f};  ///< View space, unit, towards the light.
};

/// The frame @p camera sees in @p viewport (a headlight from the upper right).
Frame makeFrame(const Camera& camera, const Viewport& viewport);

}  // namespace spheremesh::viewer
