#include "spheremesh/viewer/frame.h"

#include <cmath>

#include "spheremesh/viewer/point_renderer.h"

namespace spheremesh::viewer {

Frame makeFrame(const Camera& camera, const Viewport& viewport) {
  Frame f;
  f.view = camera.view();
  f.projection = camera.projection(viewport.aspect());
  f.orthographic = camera.orthographic;
  f.nearPlane = camera.nearPlane();
  f.viewport = viewport;
  return f;
}

float defaultSplatRadius(float diagonal, size_t count) {
  return 0.75f * diagonal / std::sqrt(float(count > 0 ? count : 1));
}

}  // namespace spheremesh::viewer
