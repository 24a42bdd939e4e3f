#include "gl_util.h"

#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "embedded_shaders.h"
#include "spheremesh/error.h"

namespace spheremesh::viewer {

namespace {

GLuint compile(GLenum kind, const char* name) {
  const char* source = embeddedShader(name);
  if (!source) throw Error(std::string("shader ") + name + " is not embedded");
  GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    std::string line(log);
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
    throw Error(std::string("shader ") + name + " does not compile: " + line);
  }
  return shader;
}

}  // namespace

GLuint buildProgram(const char* vertexName, const char* fragmentName) {
  GLuint vs = compile(GL_VERTEX_SHADER, vertexName);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragmentName);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw Error(std::string("shaders ") + vertexName + " + " + fragmentName +
                " do not link: " + log);
  }
  return program;
}

void setUniform(GLuint p, const char* name, const glm::mat4& m) {
  glUniformMatrix4fv(glGetUniformLocation(p, name), 1, GL_FALSE, glm::value_ptr(m));
}
void setUniform(GLuint p, const char* name, glm::vec4 v) {
  glUniform4f(glGetUniformLocation(p, name), v.x, v.y, v.z, v.w);
}
void setUniform(GLuint p, const char* name, glm::vec3 v) {
  glUniform3f(glGetUniformLocation(p, name), v.x, v.y, v.z);
}
void setUniform(GLuint p, const char* name, glm::vec2 v) {
  glUniform2f(glGetUniformLocation(p, name), v.x, v.y);
}
void setUniform(GLuint p, const char* name, float v) {
  glUniform1f(glGetUniformLocation(p, name), v);
}
void setUniform(GLuint p, const char* name, int v) {
  glUniform1i(glGetUniformLocation(p, name), v);
}

GLuint makeQuadBuffer() {
  const float corners[8] = {-1, -1, 1, -1, -1, 1, 1, 1};
  GLuint buffer = 0;
  glGenBuffers(1, &buffer);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  return buffer;
}

InstancedQuad makeInstancedQuad(GLsizei stride,
                                std::initializer_list<InstanceAttribute> attributes) {
  InstancedQuad q;
  glGenVertexArrays(1, &q.vao);
  glBindVertexArray(q.vao);
  q.quad = makeQuadBuffer();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glGenBuffers(1, &q.instances);
  glBindBuffer(GL_ARRAY_BUFFER, q.instances);
  for (const InstanceAttribute& a : attributes) {
    glEnableVertexAttribArray(a.location);
    glVertexAttribPointer(a.location, a.components, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(a.offset));
    glVertexAttribDivisor(a.location, 1);
  }
  glBindVertexArray(0);
  return q;
}

void deleteInstancedQuad(InstancedQuad& q) {
  glDeleteBuffers(1, &q.instances);
  glDeleteBuffers(1, &q.quad);
  glDeleteVertexArrays(1, &q.vao);
  q = {};
}

void drawInstancedQuad(const InstancedQuad& q, size_t count) {
  glBindVertexArray(q.vao);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count));
  glBindVertexArray(0);
}

}  // namespace spheremesh::viewer
