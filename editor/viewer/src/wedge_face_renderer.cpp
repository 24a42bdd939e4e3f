#include "spheremesh/viewer/wedge_face_renderer.h"

#include "gl_util.h"

namespace spheremesh::viewer {

WedgeFaceRenderer::WedgeFaceRenderer() {
  program_ = buildProgram("wedge_face.vert.glsl", "wedge_face.frag.glsl");
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vertices_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  const GLsizei stride = 6 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, (void*)(3 * sizeof(float)));
  glBindVertexArray(0);
}

WedgeFaceRenderer::~WedgeFaceRenderer() {
  glDeleteBuffers(1, &vertices_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void WedgeFaceRenderer::upload(const std::vector<glm::vec3>& positions,
                               const std::vector<glm::vec3>& normals) {
  std::vector<float> data;
  data.reserve(positions.size() * 6);
  for (size_t i = 0; i < positions.size(); ++i) {
    const glm::vec3 &p = positions[i], &n = normals[i];
    data.insert(data.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
  }
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
               GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  vertexCount_ = positions.size() - positions.size() % 3;
}

void WedgeFaceRenderer::draw(const Frame& frame, const glm::mat4& model,
                             const glm::vec4& color) const {
  if (vertexCount_ == 0) return;
  glUseProgram(program_);
  setUniform(program_, "uModelView", frame.view * model);
  setUniform(program_, "uProj", frame.projection);
  setUniform(program_, "uColor", color);
  setUniform(program_, "uOrtho", frame.orthographic ? 1 : 0);
  setUniform(program_, "uLightDir", frame.lightDirection);
  glBindVertexArray(vao_);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertexCount_));
  glBindVertexArray(0);
}

}  // namespace spheremesh::viewer
