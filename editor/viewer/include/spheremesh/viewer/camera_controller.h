#pragma once
/// @file camera_controller.h
/// Mouse and keys to camera: left drag orbits (trackball), right or middle drag (or shift+left)
/// pans, the wheel zooms, F fits, O toggles orthographic. A click that does not drag is
/// reported, for picking. Plain inputs (no GLFW types), so any window layer can feed it.

#include <optional>

#include <glm/vec2.hpp>

#include "spheremesh/viewer/camera.h"

namespace spheremesh::viewer {

/// Turns input events into camera moves.
class CameraController {
 public:
  /// A press (@p down true) or release of mouse @p button (0 left, 1 right, 2 middle) at
  /// @p pixel; @p shift turns a left drag into a pan.
  void mouseButton(int button, bool down, bool shift, glm::vec2 pixel);
  /// The cursor moved to @p pixel; drags move @p camera.
  void cursorMoved(glm::vec2 pixel, Camera& camera, const Viewport& viewport);
  /// Wheel by @p steps (positive: away from the user, zooms in).
  void scrolled(float steps, Camera& camera);
  /// A left click released without dragging since the last call, at that pixel.
  std::optional<glm::vec2> takeClick();

 private:
  enum class Drag { None, Orbit, Pan };
  Drag drag_ = Drag::None;
  glm::vec2 last_{0.0f}, pressed_{0.0f};
  bool moved_ = false;
  std::optional<glm::vec2> click_;
};

}  // namespace spheremesh::viewer
