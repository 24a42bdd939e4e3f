#version 330 core
// Flat wedge faces, lit as the sphere impostors (lighting.glsl), so a face and the
// interpolated spheres along its edges meet without a seam in the shading.

in vec3 vViewPos;
flat in vec3 vNormal;

uniform vec4 uColor;
uniform int uOrtho;
uniform vec3 uLightDir;  // view space, unit, towards the light

out vec4 fragColor;

#include "lighting.glsl"

void main() {
  vec3 v = uOrtho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-vViewPos);
  vec3 n = normalize(vNormal);
  if (dot(n, v) < 0.0) n = -n;  // both sides: a flat wedge's two faces coincide
  fragColor = vec4(shade(uColor.rgb, n, v), uColor.a);
}
