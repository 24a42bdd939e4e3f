// Lighting shared by the opaque surfaces (sphere impostors, wedge faces), so pieces of one
// sphere-mesh meet without a seam in the shading. Not a shader of its own: inlined where a shader
// includes it by name (editor/viewer/embed_shaders.cmake). Needs uLightDir (view
// space, unit, towards the light).
vec3 shade(vec3 base, vec3 n, vec3 v) {
  vec3 l = uLightDir;
  float diffuse = max(dot(n, l), 0.0);
  float fill = max(dot(n, normalize(vec3(-0.6, -0.2, 0.5))), 0.0);
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 48.0);
  return base * (0.18 + 0.72 * diffuse + 0.18 * fill) + vec3(0.28 * spec);
}
