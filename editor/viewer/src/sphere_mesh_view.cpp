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

namespace {

// The flat faces of triangle @p t's wedge as drawn at @p blend (interpolated radii move toward
// @p thin), appended to the arrays; false when that wedge has none.
bool blendedWedgeFaces(const SphereMesh& m, const Triangle& t, float thin, float blend,
                       std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  auto at = [&](uint32_t i) {
    const Sphere& s = m.spheres[i];
    return Sphere{s.center, s.radius + (thin - s.radius) * blend};
  };
  return wedgeFaces(at(t.a), at(t.b), at(t.c), positions, normals);
}

}  // namespace

std::vector<uint8_t> SphereMeshView::trianglesWithFaces(float low, float high, float blend) const {
  const float thin = thinRadius();
  std::vector<uint8_t> flags(mesh_.triangles.size(), 0);
  std::vector<glm::vec3> p, n;
  for (size_t i = 0; i < mesh_.triangles.size(); ++i) {
    bool all = true;
    for (float x : {low, high, blend}) {
      p.clear(), n.clear();
      all = all && blendedWedgeFaces(mesh_, mesh_.triangles[i], thin, x, p, n);
    }
    flags[i] = all ? 1 : 0;
  }
  return flags;
}

bool SphereMeshView::rebuildFaces() {
  const float thin = thinRadius();
  std::vector<glm::vec3> positions, normals;
  for (size_t i = 0; i < facesDrawn_.size(); ++i)
    if (facesDrawn_[i] &&
        !blendedWedgeFaces(mesh_, mesh_.triangles[i], thin, style.blend, positions, normals))
      return false;
  faces_.upload(positions, normals);
  facesBlend_ = style.blend;
  return true;
}

bool SphereMeshView::update(const Camera& camera, const Viewport& viewport) {
  if (mesh_.empty()) {
    if (renderer_.instanceCount() != 0) renderer_.upload(std::span<const SphereInstance>());
    if (faces_.triangleCount() != 0) faces_.upload({}, {});
    facesDrawn_.clear();
    return false;
  }
  // The faces follow the blend on every change (a few triangles each); should a face vanish
  // inside the sampled range, re-sample so the sampling covers that interior.
  if (!dirty_ && style.blend != facesBlend_ && !rebuildFaces()) dirty_ = true;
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
  facesDrawn_ = trianglesWithFaces(s.blendLow, s.blendHigh, style.blend);
  s.facesDrawn = facesDrawn_;
  std::vector<SphereInstance> instances = sampleSphereMesh(mesh_, s);
  renderer_.upload(instances);
  rebuildFaces();  // cannot fail: every flagged wedge has faces at this blend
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
  faces_.draw(frame, style.model, style.colors.triangle);
}

}  // namespace spheremesh::viewer
