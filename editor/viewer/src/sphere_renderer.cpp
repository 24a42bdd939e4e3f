#include "spheremesh/viewer/sphere_renderer.h"

#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>

#include "gl_util.h"

namespace spheremesh::viewer {

SphereRenderer::SphereRenderer() {
  program_ = buildProgram("sphere_impostor.vert.glsl", "sphere_impostor.frag.glsl");
  const InstancedQuad q = makeInstancedQuad(
      sizeof(SphereInstance), {{1, 4, offsetof(SphereInstance, center)},  // centre + radius
                               {2, 4, offsetof(SphereInstance, color)},
                               {3, 1, offsetof(SphereInstance, blendable)}});
  vao_ = q.vao;
  quad_ = q.quad;
  instances_ = q.instances;
}

SphereRenderer::~SphereRenderer() {
  InstancedQuad q{vao_, quad_, instances_};
  deleteInstancedQuad(q);
  glDeleteProgram(program_);
}

void SphereRenderer::upload(std::span<const SphereInstance> instances) {
  static_assert(sizeof(SphereInstance) == 36 && offsetof(SphereInstance, radius) == 12,
                "the shader reads centre and radius as one vec4");
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  // Orphan first: the driver hands out fresh storage instead of waiting for the GPU to finish
  // reading the old one, so re-uploading during an editing drag does not stall.
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(instances.size_bytes()), nullptr, GL_DYNAMIC_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(instances.size_bytes()), instances.data());
  count_ = instances.size();
}

void SphereRenderer::upload(std::span<const Sphere> spheres, glm::vec4 color) {
  std::vector<SphereInstance> v;
  v.reserve(spheres.size());
  for (const Sphere& s : spheres) v.push_back({s.center, s.radius, color, 0.0f});
  upload(v);
}

void SphereRenderer::draw(const Frame& frame, const SphereStyle& style) const {
  if (count_ == 0) return;
  glUseProgram(program_);
  setUniform(program_, "uModelView", frame.view * style.model);
  setUniform(program_, "uProj", frame.projection);
  setUniform(program_, "uModelScale", glm::length(glm::vec3(style.model[0])));
  setUniform(program_, "uOrtho", frame.orthographic ? 1 : 0);
  setUniform(program_, "uNear", frame.nearPlane);
  setUniform(program_, "uBlend", style.blend);
  setUniform(program_, "uThin", style.thinRadius);
  setUniform(program_, "uHighlight", style.highlight);
  setUniform(program_, "uHighlightColor", style.highlightColor);
  setUniform(program_, "uLightDir", frame.lightDirection);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  drawInstancedQuad({vao_, quad_, instances_}, count_);
}

}  // namespace spheremesh::viewer
