// spheremesh-viewer-glcheck: renders known scenes offscreen and checks pixels and depth against
// the CPU ray cast (needs a display, e.g. xvfb-run; exits 77, "skip", without one):
//   - two overlapping balls: every pixel's depth is the nearer exact hit, so they meet on the
//     right curve, under perspective and orthographic projection;
//   - a ball behind the semi-transparent mesh is tinted by it, a ball in front is not;
//   - structure blend 1 draws segments as tubes of the thin radius (blend 0 as the full cone).
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "spheremesh/error.h"
#include "spheremesh/viewer/camera.h"
#include "spheremesh/viewer/impostor.h"
#include "spheremesh/viewer/mesh_renderer.h"
#include "spheremesh/viewer/sphere_mesh_view.h"
#include "spheremesh/viewer/sphere_renderer.h"
#include "spheremesh/viewer/window.h"

namespace sm = spheremesh;
namespace vw = spheremesh::viewer;

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

// Window depth of a view-space point, as the shader writes it.
float windowDepth(const glm::mat4& proj, glm::vec3 p) {
  glm::vec4 c = proj * glm::vec4(p, 1.0f);
  return 0.5f * (c.z / c.w) + 0.5f;
}

void overlappingBalls(bool ortho) {
  const int w = 320, h = 200;
  vw::OffscreenTarget target(w, h);
  std::vector<sm::Sphere> balls = {{{-0.4f, 0, 0}, 0.7f}, {{0.45f, 0.1f, 0.2f}, 0.55f}};
  vw::Camera cam;
  cam.orthographic = ortho;
  cam.orientation = glm::angleAxis(0.5f, glm::vec3(0, 1, 0));
  cam.fit(glm::vec3(0), 1.2f, float(w) / h);
  vw::SphereRenderer r;
  r.upload(balls, glm::vec4(0.8f, 0.3f, 0.3f, 1.0f));
  target.bind();
  vw::clearViewport(target.size(), glm::vec4(0, 0, 0, 1));
  vw::Frame f = vw::makeFrame(cam, target.size());
  r.draw(f, {});
  std::vector<float> depth = target.readDepth();
  int covered = 0, coverageMismatch = 0, depthMismatch = 0;
  float worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      vw::Ray ray = cam.rayThroughPixel(glm::vec2(x + 0.5f, y + 0.5f), target.size());
      std::optional<float> best;
      for (const sm::Sphere& b : balls) {
        std::optional<float> t = vw::raySphere(ray.origin, ray.direction, b.center, b.radius);
        if (t && (!best || *t < *best)) best = t;
      }
      float got = depth[size_t(y) * w + x];
      bool drawn = got < 1.0f;
      if (best) ++covered;
      if (bool(best) != drawn) {
        ++coverageMismatch;
        continue;
      }
      if (!best) continue;
      glm::vec3 hit = glm::vec3(f.view * glm::vec4(ray.origin + *best * ray.direction, 1.0f));
      float err = std::abs(windowDepth(f.projection, hit) - got);
      worst = std::max(worst, err);
      if (err > 2e-5f) ++depthMismatch;
    }
  std::printf("      %s: %d covered, %d coverage mismatches, %d depth mismatches, worst %.2g\n",
              ortho ? "ortho" : "perspective", covered, coverageMismatch, depthMismatch, worst);
  // Rasterisation and the CPU ray may disagree on pixels exactly at the silhouette.
  check(covered > 1000 && coverageMismatch < covered / 100,
        ortho ? "ortho: balls cover exactly their ray-cast pixels"
              : "perspective: balls cover exactly their ray-cast pixels");
  // Grazing rays at the silhouette are ill-conditioned (depth changes fast across a pixel):
  // allow a few there, none far off.
  check(depthMismatch <= covered / 200 && worst < 1e-3f,
        ortho ? "ortho: per-pixel depth is the nearer exact hit"
              : "perspective: per-pixel depth is the nearer exact hit");
}

void ballsAndMesh() {
  const int w = 200, h = 200;
  vw::OffscreenTarget target(w, h);
  vw::Camera cam;
  cam.fit(glm::vec3(0), 2.0f, 1.0f);
  // A square at z = 0 facing the camera; one ball in front of it (left), one behind (right).
  sm::TriangleMesh quad;
  quad.positions = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  std::vector<sm::Sphere> balls = {{{-0.8f, 0, 0.6f}, 0.4f}, {{0.8f, 0, -0.6f}, 0.4f}};
  vw::SphereRenderer spheres;
  spheres.upload(balls, glm::vec4(0.9f, 0.2f, 0.2f, 1.0f));
  vw::MeshRenderer mesh;
  mesh.upload(quad);
  vw::Frame f = vw::makeFrame(cam, target.size());
  auto render = [&](bool withMesh) {
    target.bind();
    vw::clearViewport(target.size(), glm::vec4(0, 0, 0, 1));
    spheres.draw(f, {});
    if (withMesh) mesh.draw(f, {});
    return target.readColor();
  };
  std::vector<uint8_t> without = render(false), with = render(true);
  auto pixelAt = [&](glm::vec3 world) {
    glm::vec4 c = f.projection * f.view * glm::vec4(world, 1.0f);
    int x = int((c.x / c.w + 1) * 0.5f * w), y = int((1 - c.y / c.w) * 0.5f * h);
    return (size_t(y) * w + x) * 4;
  };
  size_t front = pixelAt(balls[0].center), back = pixelAt(balls[1].center);
  bool frontSame = std::abs(int(with[front]) - int(without[front])) <= 1 &&
                   std::abs(int(with[front + 2]) - int(without[front + 2])) <= 1;
  bool backTinted = std::abs(int(with[back + 2]) - int(without[back + 2])) > 20;
  check(frontSame, "a ball in front of the mesh is not tinted by it");
  check(backTinted, "a ball behind the mesh shows through it, tinted");
}

void structureBlend() {
  const int w = 300, h = 120;
  vw::OffscreenTarget target(w, h);
  sm::SphereMesh m;
  m.spheres = {{{-2, 0, 0}, 0.3f}, {{2, 0, 0}, 0.3f}};
  m.segments = {{0, 1}};
  vw::Camera cam;
  cam.orthographic = true;
  cam.fit(glm::vec3(0), 2.3f, float(w) / h);
  vw::SphereMeshView view;
  view.setMesh(m);
  view.style.thinRadius = 0.05f;
  auto columnHeight = [&](float blend) {
    view.style.blend = blend;
    view.update(cam, target.size());
    target.bind();
    vw::clearViewport(target.size(), glm::vec4(0, 0, 0, 1));
    view.draw(vw::makeFrame(cam, target.size()));
    std::vector<float> d = target.readDepth();
    int covered = 0;
    for (int y = 0; y < h; ++y) covered += d[size_t(y) * w + w / 2] < 1.0f;
    return covered;
  };
  float pixel = cam.pixelSize(cam.distance, h);
  int boundary = columnHeight(0.0f), structure = columnHeight(1.0f), half = columnHeight(0.5f);
  std::printf(
      "      mid-segment height: %d px (blend 0), %d px (0.5), %d px (1); expected %.1f, "
      "%.1f, %.1f\n",
      boundary, half, structure, 0.6f / pixel, 0.35f / pixel, 0.1f / pixel);
  check(std::abs(boundary - 0.6f / pixel) <= 2.0f, "blend 0 draws the segment at its radius");
  check(std::abs(structure - 0.1f / pixel) <= 2.0f, "blend 1 draws it at the thin radius");
  check(std::abs(half - 0.35f / pixel) <= 2.0f, "blend 0.5 draws it halfway");
}

}  // namespace

int main() {
  try {
    vw::WindowSettings ws;
    ws.visible = false;
    ws.width = ws.height = 64;
    ws.samples = 0;
    std::optional<vw::GlWindow> window;
    try {
      window.emplace(ws);
    } catch (const sm::Error& e) {
      std::printf("skip: %s\n", e.what());
      return 77;
    }
    std::printf("renderer: %s\n", window->renderer().c_str());
    overlappingBalls(false);
    overlappingBalls(true);
    ballsAndMesh();
    structureBlend();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spheremesh-viewer-glcheck: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n", failures ? "FAILED" : "all checks passed");
  return failures ? 1 : 0;
}
