#include "spheremesh/viewer/point_renderer.h"

#include <vector>

#include "gl_util.h"
#include "spheremesh/error.h"

namespace spheremesh::viewer {

PointRenderer::PointRenderer() {
  program_ = buildProgram("splat.vert.glsl", "splat.frag.glsl");
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  quad_ = makeQuadBuffer();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glGenBuffers(1, &points_);
  glBindBuffer(GL_ARRAY_BUFFER, points_);
  const GLsizei stride = 6 * sizeof(float);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glVertexAttribDivisor(1, 1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, (void*)(3 * sizeof(float)));
  glVertexAttribDivisor(2, 1);
  glBindVertexArray(0);
}

PointRenderer::~PointRenderer() {
  glDeleteBuffers(1, &points_);
  glDeleteBuffers(1, &quad_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void PointRenderer::upload(std::span<const glm::vec3> positions,
                           std::span<const glm::vec3> normals) {
  if (!normals.empty() && normals.size() != positions.size())
    throw Error("point cloud: " + std::to_string(normals.size()) + " normals for " +
                std::to_string(positions.size()) + " points");
  std::vector<float> data;
  data.reserve(positions.size() * 6);
  for (size_t i = 0; i < positions.size(); ++i) {
    glm::vec3 n = normals.empty() ? glm::vec3(0.0f) : normals[i];
    data.insert(data.end(), {positions[i].x, positions[i].y, positions[i].z, n.x, n.y, n.z});
  }
  glBindBuffer(GL_ARRAY_BUFFER, points_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
               GL_STATIC_DRAW);
  count_ = positions.size();
}

void PointRenderer::draw(const Frame& frame, const PointStyle& style) const {
  if (count_ == 0) return;
  glUseProgram(program_);
  setUniform(program_, "uModelView", frame.view * style.model);
  setUniform(program_, "uProj", frame.projection);
  setUniform(program_, "uRadius", style.radius);
  setUniform(program_, "uColor", style.color);
  setUniform(program_, "uOrtho", frame.orthographic ? 1 : 0);
  setUniform(program_, "uLightDir", frame.lightDirection);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glBindVertexArray(vao_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count_));
  glBindVertexArray(0);
}

}  // namespace spheremesh::viewer
