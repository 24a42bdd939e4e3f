#version 330 core
// Point-cloud splats: one disc per point, in the point's tangent plane (a surfel), or facing
// the viewer when the point has no normal.

layout(location = 0) in vec2 aCorner;
layout(location = 1) in vec3 aPos;
layout(location = 2) in vec3 aNormal;

uniform mat4 uModelView;
uniform mat4 uProj;
uniform float uRadius;

out vec2 vCorner;
out vec3 vViewPos;
flat out vec3 vNormal;

void main() {
  vec3 c = (uModelView * vec4(aPos, 1.0)).xyz;
  vec3 n = mat3(uModelView) * aNormal;
  vec3 p;
  if (dot(n, n) < 1e-12) {
    n = vec3(0.0, 0.0, 1.0);
    p = c + vec3(aCorner * uRadius, 0.0);
  } else {
    n = normalize(n);
    vec3 t1 = normalize(cross(n, abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0)));
    vec3 t2 = cross(n, t1);
    p = c + (t1 * aCorner.x + t2 * aCorner.y) * uRadius;
  }
  vCorner = aCorner;
  vViewPos = p;
  vNormal = n;
  gl_Position = uProj * vec4(p, 1.0);
}
