#version 330 core
// Flat wedge faces, lit exactly as the sphere impostors (sphere_impostor.frag.glsl's shade()),
// so a face and the interpolated spheres along its edges meet without a seam in the shading.

in vec3 vViewPos;
flat in vec3 vNormal;

uniform vec4 uColor;
uniform int uOrtho;
uniform vec3 uLightDir;  // view space, unit, towards the light

out vec4 fragColor;

vec3 shade(vec3 base, vec3 n, vec3 v) {
  vec3 l = uLightDir;
  float diffuse = max(dot(n, l), 0.0);
  float fill = max(dot(n, normalize(vec3(-0.6, -0.2, 0.5))), 0.0);
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 48.0);
  return base * (0.18 + 0.72 * diffuse + 0.18 * fill) + vec3(0.28 * spec);
}

void main() {
  vec3 v = uOrtho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-vViewPos);
  vec3 n = normalize(vNormal);
  if (dot(n, v) < 0.0) n = -n;  // both sides: a flat wedge's two faces coincide
  fragColor = vec4(shade(uColor.rgb, n, v), uColor.a);
}
