#version 330 core
// Target mesh: positions, smooth normals and an optional per-vertex scalar for the colour map.

layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in float aScalar;

uniform mat4 uModelView;
uniform mat4 uProj;

out vec3 vViewPos;
out vec3 vNormal;
out float vScalar;

void main() {
  vec4 p = uModelView * vec4(aPos, 1.0);
  vViewPos = p.xyz;
  // Rigid or uniformly scaled models only, so the model-view matrix itself turns normals.
  vNormal = mat3(uModelView) * aNormal;
  vScalar = aScalar;
  gl_Position = uProj * p;
}
