#include "spheremesh/viewer/mesh_renderer.h"

#include <algorithm>
#include <vector>

#include <glm/geometric.hpp>

#include "gl_util.h"
#include "spheremesh/error.h"

namespace spheremesh::viewer {

MeshRenderer::MeshRenderer() {
  program_ = buildProgram("mesh.vert.glsl", "mesh.frag.glsl");
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vertices_);
  glGenBuffers(1, &indices_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);
  const GLsizei stride = 7 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, (void*)(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, (void*)(6 * sizeof(float)));
  glBindVertexArray(0);
}

MeshRenderer::~MeshRenderer() {
  glDeleteBuffers(1, &vertices_);
  glDeleteBuffers(1, &indices_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void MeshRenderer::upload(const TriangleMesh& mesh, std::span<const float> scalars) {
  if (!scalars.empty() && scalars.size() != mesh.positions.size())
    throw Error("mesh colouring: " + std::to_string(scalars.size()) + " scalars for " +
                std::to_string(mesh.positions.size()) + " vertices");
  // Area-weighted vertex normals: the unnormalised face cross product carries twice the area.
  std::vector<glm::vec3> normals(mesh.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                             mesh.positions[t.z] - mesh.positions[t.x]);
    normals[t.x] += n;
    normals[t.y] += n;
    normals[t.z] += n;
  }
  std::vector<float> data;
  data.reserve(mesh.positions.size() * 7);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    float len = glm::length(normals[i]);
    glm::vec3 n = len > 0.0f ? normals[i] / len : glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec3& p = mesh.positions[i];
    data.insert(data.end(), {p.x, p.y, p.z, n.x, n.y, n.z, scalars.empty() ? 0.0f : scalars[i]});
  }
  hasScalars_ = !scalars.empty();
  scalarBounds_ = glm::vec2(0.0f);
  if (hasScalars_) {
    auto [lo, hi] = std::minmax_element(scalars.begin(), scalars.end());
    scalarBounds_ = glm::vec2(*lo, *hi);
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.triangles.size() * sizeof(glm::uvec3)),
               mesh.triangles.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  indexCount_ = mesh.triangles.size() * 3;
}

void MeshRenderer::draw(const Frame& frame, const MeshStyle& style) const {
  if (indexCount_ == 0 || style.opacity <= 0.0f) return;
  glUseProgram(program_);
  setUniform(program_, "uModelView", frame.view * style.model);
  setUniform(program_, "uProj", frame.projection);
  setUniform(program_, "uColor", style.color);
  setUniform(program_, "uOpacity", style.opacity);
  bool useScalar = style.colorByScalar && hasScalars_;
  setUniform(program_, "uUseScalar", useScalar ? 1 : 0);
  glm::vec2 range = style.scalarRange.x == style.scalarRange.y ? scalarBounds_ : style.scalarRange;
  setUniform(program_, "uScalarRange", range);
  setUniform(program_, "uOrtho", frame.orthographic ? 1 : 0);
  setUniform(program_, "uLightDir", frame.lightDirection);
  glBindVertexArray(vao_);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  if (style.nearestLayerOnly) {
    // Depth of the nearest mesh layer first (still tested against the impostors), then its
    // colour where the depth matches: one blended layer, no order-dependent speckle.
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_TRUE);
    glDrawElements(GL_TRIANGLES, GLsizei(indexCount_), GL_UNSIGNED_INT, nullptr);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_LEQUAL);
  }
  glDepthMask(GL_FALSE);
  glDrawElements(GL_TRIANGLES, GLsizei(indexCount_), GL_UNSIGNED_INT, nullptr);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glBindVertexArray(0);
}

}  // namespace spheremesh::viewer
