#pragma once
// Shader program building and uniform setting for the renderers.

#include <cstddef>
#include <initializer_list>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "gl.h"

namespace spheremesh::viewer {

// Links the embedded shaders @p vertexName and @p fragmentName; throws spheremesh::Error with
// the shader's name and the driver's log when either fails.
GLuint buildProgram(const char* vertexName, const char* fragmentName);

// Uniform setters by name (a name the linker optimised away is silently skipped).
void setUniform(GLuint program, const char* name, const glm::mat4& m);
void setUniform(GLuint program, const char* name, glm::vec4 v);
void setUniform(GLuint program, const char* name, glm::vec3 v);
void setUniform(GLuint program, const char* name, glm::vec2 v);
void setUniform(GLuint program, const char* name, float v);
void setUniform(GLuint program, const char* name, int v);

// A VBO with the unit quad's four corners as a triangle strip, (-1,-1) .. (1,1).
GLuint makeQuadBuffer();

// One float attribute read per instance: shader location, component count, byte offset.
struct InstanceAttribute {
  GLuint location;
  GLint components;
  size_t offset;
};

// The GL objects of a quad drawn once per instance (impostors, splats).
struct InstancedQuad {
  GLuint vao = 0, quad = 0, instances = 0;
};

// Creates the VAO both instanced renderers need: the unit quad at location 0 (per vertex) and
// a fresh instance buffer whose @p stride-byte records feed @p attributes (per instance). One
// helper, so the two renderers cannot drift apart in how the quad is fed.
InstancedQuad makeInstancedQuad(GLsizei stride,
                                std::initializer_list<InstanceAttribute> attributes);
// Frees the objects of makeInstancedQuad() (the context must be current).
void deleteInstancedQuad(InstancedQuad& q);
// Draws the quad @p count times as a triangle strip.
void drawInstancedQuad(const InstancedQuad& q, size_t count);

}  // namespace spheremesh::viewer
