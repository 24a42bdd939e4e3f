#include "spheremesh/viewer/impostor.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace spheremesh::viewer {

ImpostorQuad impostorQuad(glm::vec3 center, float radius, bool orthographic, float nearPlane) {
  ImpostorQuad quad;
  const glm::vec2 corner[4] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
  if (orthographic) {
    float z = std::min(center.z + radius, -nearPlane);
    for (int i = 0; i < 4; ++i)
      quad.corners[i] = glm::vec3(glm::vec2(center) + corner[i] * radius, z);
    quad.visible = true;
    return quad;
  }
  float d2 = glm::dot(center, center);
  float d = std::sqrt(d2);
  if (d <= radius * 1.0001f) return quad;
  glm::vec3 w = center / d;
  glm::vec3 up = std::abs(w.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  glm::vec3 u = glm::normalize(glm::cross(up, w));
  glm::vec3 v = glm::cross(w, u);
  // The quad's plane is perpendicular to w; its centre has view depth dq * (-w.z).
  float dq = d - radius;
  if (-w.z > 1e-3f) dq = std::max(dq, std::min(d, 1.001f * nearPlane / -w.z));
  // Tangent cone: half angle asin(r / d); its cross-section at distance dq has radius
  // dq * tan = dq * r / sqrt(d^2 - r^2), which the square circumscribes.
  float h = dq * radius / std::sqrt(d2 - radius * radius);
  for (int i = 0; i < 4; ++i) quad.corners[i] = w * dq + (u * corner[i].x + v * corner[i].y) * h;
  quad.visible = true;
  return quad;
}

std::optional<float> raySphere(glm::vec3 origin, glm::vec3 direction, glm::vec3 center,
                               float radius, float tMin) {
  glm::vec3 oc = origin - center;
  float b = glm::dot(oc, direction);
  // c via (|oc| - r)(|oc| + r) loses less when the origin is far from a small sphere.
  float len = glm::length(oc);
  float c = (len - radius) * (len + radius);
  float h = b * b - c;
  if (h < 0.0f) return std::nullopt;
  h = std::sqrt(h);
  if (-b - h >= tMin) return -b - h;
  if (-b + h >= tMin) return -b + h;
  return std::nullopt;
}

}  // namespace spheremesh::viewer
