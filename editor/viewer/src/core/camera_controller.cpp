#include "spheremesh/viewer/camera_controller.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace spheremesh::viewer {

namespace {
// A press that moves less than this (pixels) before release is a click, not a drag.
constexpr float kClickSlop = 3.0f;
}  // namespace

void CameraController::mouseButton(int button, bool down, bool shift, glm::vec2 pixel) {
  if (down) {
    if (drag_ != Drag::None) return;
    drag_ = (button == 0 && !shift) ? Drag::Orbit : Drag::Pan;
    last_ = pressed_ = pixel;
    moved_ = false;
    if (button == 0 && shift) moved_ = true;  // shift+click pans, never picks
    return;
  }
  if (drag_ == Drag::None) return;
  if (button == 0 && drag_ == Drag::Orbit && !moved_) click_ = pixel;
  drag_ = Drag::None;
}

void CameraController::cursorMoved(glm::vec2 pixel, Camera& camera, const Viewport& viewport) {
  if (drag_ == Drag::None) return;
  if (glm::length(pixel - pressed_) > kClickSlop) moved_ = true;
  if (!moved_) return;
  if (drag_ == Drag::Orbit)
    camera.orbit(last_, pixel, viewport);
  else
    camera.pan(pixel - last_, viewport);
  last_ = pixel;
}

void CameraController::scrolled(float steps, Camera& camera) {
  camera.zoom(std::pow(0.85f, steps));
}

std::optional<glm::vec2> CameraController::takeClick() {
  std::optional<glm::vec2> c = click_;
  click_.reset();
  return c;
}

}  // namespace spheremesh::viewer
