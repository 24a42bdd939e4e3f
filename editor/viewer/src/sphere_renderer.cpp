#include "spheremesh/viewer/sphere_renderer.h"

#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>

#include "gl_util.h"

namespace spheremesh::viewer {

SphereRenderer::SphereRenderer() {
  program_ = buildProgram("sphere_impostor.vert.glsl", "sphere_impostor.frag.glsl");
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  quad_ = makeQuadBuffer();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glGenBuffers(1, &instances_);
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  const GLsizei stride = sizeof(SphereInstance);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(SphereInstance, center));
  glVertexAttribDivisor(1, 1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(SphereInstance, color));
  glVertexAttribDivisor(2, 1);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride,
                        (void*)offsetof(SphereInstance, blendable));
  glVertexAttribDivisor(3, 1);
  glBindVertexArray(0);
}

SphereRenderer::~SphereRenderer() {
  glDeleteBuffers(1, &instances_);
  glDeleteBuffers(1, &quad_);
  glDeleteVertexArrays(1, &vao_);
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
  glBindVertexArray(vao_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count_));
  glBindVertexArray(0);
}

}  // namespace spheremesh::viewer
