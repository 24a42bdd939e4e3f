#version 330 core
// Sphere impostor, vertex stage: places one quad per sphere instance in view space so that it
// bounds the sphere's projected silhouette. Mirrors impostorQuad() in
// editor/viewer/src/core/impostor.cpp (tested there); keep the two in step.

layout(location = 0) in vec2 aCorner;     // (-1,-1) .. (1,1)
layout(location = 1) in vec4 aSphere;     // centre (world), boundary radius
layout(location = 2) in vec4 aColor;      // RGBA
layout(location = 3) in float aBlendable; // 1: radius follows the structure blend

uniform mat4 uModelView;
uniform mat4 uProj;
uniform float uModelScale;  // uniform scale of the model matrix, applied to radii
uniform int uOrtho;
uniform float uNear;
uniform float uBlend;       // 0: boundary, 1: structure
uniform float uThin;        // structure-mode radius (world units)
uniform int uHighlight;     // instance drawn highlighted, -1 for none
uniform vec4 uHighlightColor;

out vec3 vViewPos;
flat out vec3 vCenter;
flat out float vRadius;
flat out vec4 vColor;

void main() {
  vec3 c = (uModelView * vec4(aSphere.xyz, 1.0)).xyz;
  float r = aSphere.w * uModelScale;
  if (aBlendable > 0.5) r = mix(r, uThin, uBlend);
  vCenter = c;
  vRadius = r;
  vColor = gl_InstanceID == uHighlight ? uHighlightColor : aColor;
  vec3 p;
  if (uOrtho != 0) {
    p = vec3(c.xy + aCorner * r, min(c.z + r, -uNear));
  } else {
    float d2 = dot(c, c);
    float d = sqrt(d2);
    if (d <= r * 1.0001 || r <= 0.0) {
      // The eye is inside (nothing sensible to draw) or the sphere is a point: a degenerate
      // quad outside the clip volume produces no fragments.
      gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
      vViewPos = vec3(0.0);
      return;
    }
    vec3 w = c / d;
    vec3 up = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(up, w));
    vec3 v = cross(w, u);
    // Tangent cone from the eye, cut at the sphere's nearest distance d - r (pushed past the
    // near plane when closer): the cut is a circle of radius dq * r / sqrt(d^2 - r^2).
    float dq = d - r;
    if (-w.z > 1e-3) dq = max(dq, min(d, 1.001 * uNear / -w.z));
    float h = dq * r / sqrt(d2 - r * r);
    p = w * dq + (u * aCorner.x + v * aCorner.y) * h;
  }
  vViewPos = p;
  gl_Position = uProj * vec4(p, 1.0);
}
