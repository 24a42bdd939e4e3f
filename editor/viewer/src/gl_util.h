#pragma once
// Shader program building and uniform setting for the renderers.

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

}  // namespace spheremesh::viewer
