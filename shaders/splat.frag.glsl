#version 330 core
// Point-cloud splats: round discs, lit by the point's normal (turned towards the viewer).

in vec2 vCorner;
in vec3 vViewPos;
flat in vec3 vNormal;

uniform vec3 uColor;
uniform int uOrtho;
uniform vec3 uLightDir;

out vec4 fragColor;

void main() {
  if (dot(vCorner, vCorner) > 1.0) discard;
  vec3 v = uOrtho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-vViewPos);
  vec3 n = dot(vNormal, v) < 0.0 ? -vNormal : vNormal;
  float diffuse = max(dot(n, uLightDir), 0.0);
  float spec = pow(max(dot(n, normalize(uLightDir + v)), 0.0), 32.0);
  fragColor = vec4(uColor * (0.25 + 0.75 * diffuse) + vec3(0.2 * spec), 1.0);
}
