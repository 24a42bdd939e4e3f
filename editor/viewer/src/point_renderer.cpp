#include "spheremesh/viewer/point_renderer.h"

#include <vector>

#include "gl_util.h"
#include "spheremesh/error.h"

namespace spheremesh::viewer {

PointRenderer::PointRenderer() {
  program_ = buildProgram("splat.vert.glsl", "splat.frag.glsl");
  // Records of position then normal, 6 floats.
  const InstancedQuad q =
      makeInstancedQuad(6 * sizeof(float), {{1, 3, 0}, {2, 3, 3 * sizeof(float)}});
  vao_ = q.vao;
  quad_ = q.quad;
  points_ = q.instances;
}

PointRenderer::~PointRenderer() {
  InstancedQuad q{vao_, quad_, points_};
  deleteInstancedQuad(q);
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
  drawInstancedQuad({vao_, quad_, points_}, count_);
}

}  // namespace spheremesh::viewer
