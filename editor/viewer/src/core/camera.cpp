#include "spheremesh/viewer/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace spheremesh::viewer {

glm::vec3 Camera::eye() const {
  return target + orientation * glm::vec3(0.0f, 0.0f, distance);
}

glm::mat4 Camera::view() const {
  // Inverse of (translate(eye) * rotate(orientation)).
  glm::mat4 r = glm::mat4_cast(glm::conjugate(orientation));
  return r * glm::translate(glm::mat4(1.0f), -eye());
}

float Camera::farPlane() const {
  float toCenter = glm::length(sceneCenter - eye());
  return toCenter + 1.05f * sceneRadius + 1e-4f * (sceneRadius + distance);
}

float Camera::nearPlane() const {
  float toCenter = glm::length(sceneCenter - eye());
  float front = toCenter - 1.05f * sceneRadius;
  // Orthographic views may look from inside the scene: a negative near plane keeps what is
  // behind the eye plane. Perspective needs near > 0; 1e-3 of far keeps 24-bit depth usable.
  if (orthographic) return front;
  return std::max(front, 1e-3f * farPlane());
}

float Camera::halfHeightAt(float depth) const {
  float t = std::tan(0.5f * fovY);
  return orthographic ? distance * t : depth * t;
}

float Camera::pixelSize(float depth, int viewportHeight) const {
  return 2.0f * halfHeightAt(depth) / float(std::max(viewportHeight, 1));
}

glm::mat4 Camera::projection(float aspect) const {
  float n = nearPlane(), f = farPlane();
  if (orthographic) {
    float h = halfHeightAt(distance);
    return glm::ortho(-h * aspect, h * aspect, -h, h, n, f);
  }
  return glm::perspective(fovY, aspect, n, f);
}

Ray Camera::rayThroughPixel(glm::vec2 pixel, const Viewport& viewport) const {
  float x = 2.0f * pixel.x / float(viewport.width) - 1.0f;
  float y = 1.0f - 2.0f * pixel.y / float(viewport.height);
  float h = halfHeightAt(1.0f);
  Ray ray;
  if (orthographic) {
    h = halfHeightAt(distance);
    glm::vec3 local(x * h * viewport.aspect(), y * h, -nearPlane());
    ray.origin = eye() + orientation * local;
    ray.direction = orientation * glm::vec3(0.0f, 0.0f, -1.0f);
  } else {
    ray.origin = eye();
    ray.direction =
        glm::normalize(orientation * glm::vec3(x * h * viewport.aspect(), y * h, -1.0f));
  }
  return ray;
}

namespace {

// Bell's trackball: the sphere inside radius 1/sqrt(2), a hyperbolic sheet outside, so drags
// beyond the ball keep turning smoothly instead of snapping.
glm::vec3 trackballPoint(glm::vec2 pixel, const Viewport& viewport) {
  float s = 0.5f * float(std::min(viewport.width, viewport.height));
  glm::vec2 p((pixel.x - 0.5f * viewport.width) / s, (0.5f * viewport.height - pixel.y) / s);
  float d2 = glm::dot(p, p);
  float z = d2 <= 0.5f ? std::sqrt(1.0f - d2) : 0.5f / std::sqrt(d2);
  return glm::normalize(glm::vec3(p, z));
}

}  // namespace

void Camera::orbit(glm::vec2 fromPixel, glm::vec2 toPixel, const Viewport& viewport) {
  glm::vec3 a = trackballPoint(fromPixel, viewport), b = trackballPoint(toPixel, viewport);
  glm::vec3 axis = glm::cross(a, b);
  float len = glm::length(axis);
  if (len < 1e-7f) return;
  // Twice the arc angle feels right for a ball a half-viewport across (Shoemake's arcball).
  float angle = 2.0f * std::atan2(len, glm::dot(a, b));
  // The scene turns by +angle about axis in view space, so the camera turns by -angle.
  orientation = glm::normalize(orientation * glm::angleAxis(-angle, axis / len));
}

void Camera::pan(glm::vec2 deltaPixels, const Viewport& viewport) {
  float s = pixelSize(distance, viewport.height);
  target -= orientation * glm::vec3(deltaPixels.x * s, -deltaPixels.y * s, 0.0f);
}

void Camera::zoom(float factor) {
  float r = std::max(sceneRadius, 1e-6f);
  distance = std::clamp(distance * factor, 1e-4f * r, 1e3f * r);
}

void Camera::fit(glm::vec3 center, float radius, float aspect) {
  radius = std::max(radius, 1e-6f);
  target = center;
  sceneCenter = center;
  sceneRadius = radius;
  float halfFov = 0.5f * fovY;
  if (aspect < 1.0f) halfFov = std::atan(std::tan(halfFov) * aspect);
  // Perspective: the cone of half angle halfFov touches the sphere. Orthographic, with
  // half-height distance * tan(fovY / 2), this leaves the same small margin.
  distance = 1.02f * radius / std::sin(halfFov);
}

void Camera::fit(const Bounds& bounds, float aspect) {
  fit(0.5f * (bounds.min + bounds.max), 0.5f * glm::length(bounds.max - bounds.min), aspect);
}

}  // namespace spheremesh::viewer
