#include "spheremesh/viewer/sphere_mesh_view.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace spheremesh::viewer {

namespace {

bool sameColors(const SamplingColors& a, const SamplingColors& b) {
  return a.sphere == b.sphere && a.segment == b.segment && a.triangle == b.triangle;
}

// How far the blend may travel either way before a re-sample: sampling for a range keeps a
// slider drag from re-sampling on every frame.
constexpr float kBlendSlack = 0.1f;

}  // namespace

void SphereMeshView::setMesh(const SphereMesh& mesh) {
  mesh_ = mesh;
  dirty_ = true;
}

float SphereMeshView::thinRadius() const {
  if (style.thinRadius > 0.0f) return style.thinRadius;
  Bounds b = solidBounds(mesh_);
  return 0.004f * glm::length(b.max - b.min);
}

bool SphereMeshView::update(const Camera& camera, const Viewport& viewport) {
  if (mesh_.empty()) {
    if (renderer_.instanceCount() != 0) renderer_.upload(std::span<const SphereInstance>());
    return false;
  }
  Bounds b = solidBounds(mesh_);
  float scale = std::max(glm::length(glm::vec3(style.model[0])), 1e-30f);
  glm::vec3 center = glm::vec3(style.model * glm::vec4(0.5f * (b.min + b.max), 1.0f));
  float radius = 0.5f * scale * glm::length(b.max - b.min);
  // The pixel size at the nearest part of the mesh is the finest the sampling must resolve;
  // orbiting keeps this distance, so only zooming and panning re-sample.
  float depth = std::max(glm::length(center - camera.eye()) - radius, 0.02f * radius);
  float tol = style.pixelTolerance * camera.pixelSize(depth, viewport.height) / scale;
  float thin = thinRadius();
  bool need = dirty_ || thin != sampledThin_ || style.maxInstances != sampledBudget_ ||
              style.pixelTolerance != sampledPixelTolerance_ ||
              !sameColors(style.colors, lastColors_) || tol < requestedTolerance_ / 1.5f ||
              tol > requestedTolerance_ * 1.5f || style.blend < sampledLow_ ||
              style.blend > sampledHigh_;
  if (!need) return false;
  SamplingSettings s;
  s.tolerance = tol;
  s.thinRadius = thin;
  s.blendLow = std::max(0.0f, style.blend - kBlendSlack);
  s.blendHigh = std::min(1.0f, style.blend + kBlendSlack);
  s.maxInstances = style.maxInstances;
  s.colors = style.colors;
  std::vector<SphereInstance> instances = sampleSphereMesh(mesh_, s);
  renderer_.upload(instances);
  sampledTolerance_ = effectiveTolerance(mesh_, s);
  requestedTolerance_ = tol;
  sampledLow_ = s.blendLow;
  sampledHigh_ = s.blendHigh;
  sampledThin_ = thin;
  sampledBudget_ = style.maxInstances;
  sampledPixelTolerance_ = style.pixelTolerance;
  lastColors_ = style.colors;
  dirty_ = false;
  return true;
}

void SphereMeshView::draw(const Frame& frame) const {
  SphereStyle s;
  s.blend = style.blend;
  s.thinRadius = thinRadius();
  s.model = style.model;
  s.highlight = style.highlight;
  renderer_.draw(frame, s);
}

}  // namespace spheremesh::viewer
