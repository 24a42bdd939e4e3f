#version 330 core
// Target mesh, semi-transparent: a flat colour or viridis of the scalar, two-sided lighting.

in vec3 vViewPos;
in vec3 vNormal;
in float vScalar;

uniform vec3 uColor;
uniform float uOpacity;
uniform int uUseScalar;
uniform vec2 uScalarRange;  // scalar mapped to 0 and to 1
uniform int uOrtho;
uniform vec3 uLightDir;

out vec4 fragColor;

// Matt Zucker's polynomial fit of viridis; the same as viridis() in colormap.cpp.
vec3 viridis(float t) {
  t = clamp(t, 0.0, 1.0);
  const vec3 c0 = vec3(0.2777273272234177, 0.005407344544966578, 0.3340998053353061);
  const vec3 c1 = vec3(0.1050930431085774, 1.404613529898575, 1.384590162594685);
  const vec3 c2 = vec3(-0.3308618287255563, 0.214847559468213, 0.09509516302823659);
  const vec3 c3 = vec3(-4.634230498983486, -5.799100973351585, -19.33244095627987);
  const vec3 c4 = vec3(6.228269936347081, 14.17993336680509, 56.69055260068105);
  const vec3 c5 = vec3(4.776384997670288, -13.74514537774601, -65.35303263337234);
  const vec3 c6 = vec3(-5.435455855934631, 4.645852612178535, 26.3124352495832);
  return clamp(c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6))))), 0.0, 1.0);
}

void main() {
  vec3 v = uOrtho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-vViewPos);
  vec3 n = normalize(vNormal);
  if (dot(n, v) < 0.0) n = -n;
  vec3 base = uColor;
  if (uUseScalar != 0) {
    float span = uScalarRange.y - uScalarRange.x;
    base = viridis(span > 0.0 ? (vScalar - uScalarRange.x) / span : 0.0);
  }
  float diffuse = max(dot(n, uLightDir), 0.0);
  float spec = pow(max(dot(n, normalize(uLightDir + v)), 0.0), 32.0);
  fragColor = vec4(base * (0.3 + 0.7 * diffuse) + vec3(0.2 * spec), uOpacity);
}
