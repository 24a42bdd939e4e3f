#version 330 core
// Sphere impostor, fragment stage: intersects the fragment's own view ray with the sphere
// (exact under perspective and orthographic projection), discards misses, writes the hit's
// depth and lights the hit's normal.
#extension GL_ARB_conservative_depth : enable

in vec3 vViewPos;
flat in vec3 vCenter;
flat in float vRadius;
flat in vec4 vColor;

uniform mat4 uProj;
uniform int uOrtho;
uniform float uNear;
uniform vec3 uLightDir;  // view space, unit, towards the light

out vec4 fragColor;
#ifdef GL_ARB_conservative_depth
// The quad lies in front of the sphere, so the written depth only ever grows: early depth
// tests against the quad's depth stay valid.
layout(depth_greater) out float gl_FragDepth;
#endif

#include "lighting.glsl"

void main() {
  vec3 ro, rd;
  if (uOrtho != 0) {
    ro = vec3(vViewPos.xy, -uNear);
    rd = vec3(0.0, 0.0, -1.0);
  } else {
    ro = vec3(0.0);
    rd = normalize(vViewPos);
  }
  vec3 oc = ro - vCenter;
  float b = dot(oc, rd);
  float len = length(oc);
  float h = b * b - (len - vRadius) * (len + vRadius);
  if (h < 0.0) discard;
  h = sqrt(h);
  float side = 1.0;
  vec3 p = ro + (-b - h) * rd;
  if (-p.z < uNear) {
    // The near plane cuts the sphere: show its inside, as clipping real geometry would.
    p = ro + (-b + h) * rd;
    side = -1.0;
    if (-p.z < uNear) discard;
  }
  vec3 n = side * (p - vCenter) / vRadius;
  vec4 clip = uProj * vec4(p, 1.0);
  float ndcZ = clip.z / clip.w;
  gl_FragDepth = 0.5 * (gl_DepthRange.diff * ndcZ + gl_DepthRange.near + gl_DepthRange.far);
  fragColor = vec4(shade(vColor.rgb, n, -rd), vColor.a);
}
