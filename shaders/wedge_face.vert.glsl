#version 330 core
// Flat faces of the sphere-mesh's wedges (their two tangent triangles), drawn as geometry so a
// triangle's interior needs no interpolated spheres: positions and the face normal.

layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;

uniform mat4 uModelView;
uniform mat4 uProj;

out vec3 vViewPos;
flat out vec3 vNormal;

void main() {
  vec4 p = uModelView * vec4(aPos, 1.0);
  vViewPos = p.xyz;
  // Rigid or uniformly scaled models only, so the model-view matrix itself turns normals.
  vNormal = mat3(uModelView) * aNormal;
  gl_Position = uProj * p;
}
