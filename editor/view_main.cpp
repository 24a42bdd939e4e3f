// spheremesh-view: shows a sphere-mesh (boundary, structure or a blend), optionally with its
// target mesh and a point cloud, in a window with an ImGui panel, or renders one frame
// offscreen to a PNG (--headless --screenshot). Run directly or as `spheremesh view ...`.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "spheremesh/error.h"
#include "spheremesh/viewer/camera_controller.h"
#include "spheremesh/viewer/files.h"
#include "spheremesh/viewer/headless_frame.h"
#include "spheremesh/viewer/imgui_layer.h"
#include "spheremesh/viewer/mesh_distance.h"
#include "spheremesh/viewer/mesh_renderer.h"
#include "spheremesh/viewer/picking.h"
#include "spheremesh/viewer/point_renderer.h"
#include "spheremesh/viewer/sampling.h"
#include "spheremesh/viewer/sphere_mesh_view.h"
#include "spheremesh/viewer/view_options.h"
#include "spheremesh/viewer/window.h"

namespace sm = spheremesh;
namespace vw = spheremesh::viewer;

namespace {

const char* kUsage =
    "usage: spheremesh-view MODEL [--mesh INPUT] [--ortho] [--structure B] [--points CLOUD.ply]\n"
    "                       [--opacity A] [--color-distance] [--yaw DEG] [--pitch DEG]\n"
    "                       [--zoom F] [--thin R] [--splat R] [--no-model]\n"
    "                       [--headless --screenshot OUT.png [--width W] [--height H]\n"
    "                        [--supersample N] [--pick X,Y]]\n"
    "  MODEL             sphere-mesh (.sphere-mesh, .ply, .gltf, .glb)\n"
    "  --mesh INPUT      target triangle mesh drawn semi-transparent (OBJ, OFF, ...)\n"
    "  --ortho           orthographic projection (default perspective)\n"
    "  --structure B     blend from boundary (0, default) to structure (1)\n"
    "  --points FILE     PLY point cloud (with normals) drawn as splats\n"
    "  --opacity A       target mesh opacity in [0, 1] (default 0.35)\n"
    "  --color-distance  colour the mesh by its exact distance to the sphere-mesh\n"
    "  --thin R          structure radius, model units (default 0.4% of the diagonal)\n"
    "  --splat R         splat radius, model units (default from the point density)\n"
    "  --no-model        start with the sphere-mesh hidden (e.g. to see --points alone)\n"
    "  --pick X,Y        with --headless: print the sphere under pixel (X, Y)\n";
// After the shared options' lines (view_options.h).
const char* kUsageWindow =
    "window: left drag orbit, right/middle or shift+left drag pan, wheel zoom, F fit,\n"
    "        O ortho/perspective, click to pick a sphere, Esc quit\n";

struct Options {
  std::string model, mesh, points;
  bool ortho = false, colorDistance = false, hideModel = false;
  float blend = 0.0f, opacity = 0.35f;
  float thin = 0.0f, splat = 0.0f;
  vw::ViewOptions
      view;  // --yaw --pitch --zoom --width --height --supersample --headless --screenshot
  std::optional<glm::vec2> pick;
};

void printUsage(FILE* to) {
  std::fputs(kUsage, to);
  std::fputs(vw::kViewOptionsUsage, to);
  std::fputs(kUsageWindow, to);
}

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "spheremesh-view: %s\n", message.c_str());
  printUsage(stderr);
  std::exit(2);
}

template <typename T>
T number(const std::string& flag, const std::string& text, T lo, T hi) {
  try {
    return vw::parseNumber(flag, text, lo, hi);
  } catch (const vw::OptionError& e) {
    usageError(e.what());
  }
}

Options parse(int argc, char** argv) try {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      printUsage(stdout);
      std::exit(0);
    } else if (vw::parseViewOption(o.view, argc, argv, i)) {
      continue;
    } else if (a == "--mesh") {
      o.mesh = value();
    } else if (a == "--points") {
      o.points = value();
    } else if (a == "--ortho") {
      o.ortho = true;
    } else if (a == "--no-model") {
      o.hideModel = true;
    } else if (a == "--color-distance") {
      o.colorDistance = true;
    } else if (a == "--structure") {
      o.blend = number(a, value(), 0.0f, 1.0f);
    } else if (a == "--opacity") {
      o.opacity = number(a, value(), 0.0f, 1.0f);
    } else if (a == "--thin") {
      o.thin = number(a, value(), 0.0f, 1e30f);
    } else if (a == "--splat") {
      o.splat = number(a, value(), 0.0f, 1e30f);
    } else if (a == "--pick") {
      std::string v = value();
      size_t comma = v.find(',');
      if (comma == std::string::npos) usageError("--pick expects X,Y");
      o.pick = glm::vec2(number(a, v.substr(0, comma), 0.0f, 1e5f),
                         number(a, v.substr(comma + 1), 0.0f, 1e5f));
    } else if (!a.empty() && a[0] == '-') {
      usageError("unknown option '" + a + "'");
    } else if (o.model.empty()) {
      o.model = a;
    } else {
      usageError("more than one MODEL ('" + o.model + "' and '" + a + "')");
    }
  }
  if (o.model.empty()) usageError("no MODEL given");
  vw::checkViewOptions(o.view);
  if (o.view.headless && o.view.screenshot.empty())
    usageError("--headless needs --screenshot OUT.png");
  if (o.pick && !o.view.headless) usageError("--pick needs --headless");
  return o;
} catch (const vw::OptionError& e) {
  usageError(e.what());
}

struct Scene {
  sm::SphereMesh model;
  std::optional<sm::TriangleMesh> mesh;
  std::vector<float> meshScalars;
  std::optional<vw::PointCloud> points;
  sm::Bounds bounds;
};

sm::Bounds unite(sm::Bounds a, glm::vec3 p) {
  return {glm::min(a.min, p), glm::max(a.max, p)};
}

Scene load(const Options& o) {
  Scene s;
  s.model = vw::readSphereMeshFile(o.model);
  if (s.model.empty()) throw sm::Error(o.model + ": the sphere-mesh has no spheres");
  s.bounds = sm::solidBounds(s.model);
  if (!o.mesh.empty()) {
    s.mesh = vw::readTriangleMeshFile(o.mesh);
    for (const glm::vec3& p : s.mesh->positions) s.bounds = unite(s.bounds, p);
    if (o.colorDistance) s.meshScalars = vw::vertexDistances(*s.mesh, s.model);
  }
  if (!o.points.empty()) {
    s.points = vw::readPointCloudPly(o.points);
    for (const glm::vec3& p : s.points->positions) s.bounds = unite(s.bounds, p);
  }
  return s;
}

// Everything drawn, with its settings (the panel edits these).
struct Viewer {
  vw::SphereMeshView spheres;
  std::unique_ptr<vw::MeshRenderer> mesh;
  std::unique_ptr<vw::PointRenderer> points;
  vw::MeshStyle meshStyle;
  vw::PointStyle pointStyle;
  bool showSpheres = true, showMesh = true, showPoints = true;
  vw::Camera camera;

  void draw(const vw::Viewport& viewport) {
    vw::clearViewport(viewport, glm::vec4(0.15f, 0.16f, 0.19f, 1.0f));
    spheres.update(camera, viewport);
    vw::Frame frame = vw::makeFrame(camera, viewport);
    // Opaque first (impostors, splats), then the transparent mesh tested against them.
    if (showSpheres) spheres.draw(frame);
    if (points && showPoints) points->draw(frame, pointStyle);
    if (mesh && showMesh) mesh->draw(frame, meshStyle);
  }
};

void setup(Viewer& v, const Scene& scene, const Options& o, const vw::Viewport& viewport) {
  v.spheres.setMesh(scene.model);
  v.showSpheres = !o.hideModel;
  v.spheres.style.blend = o.blend;
  v.spheres.style.thinRadius = o.thin;
  float diagonal = glm::length(scene.bounds.max - scene.bounds.min);
  if (scene.mesh) {
    v.mesh = std::make_unique<vw::MeshRenderer>();
    v.mesh->upload(*scene.mesh, scene.meshScalars);
    v.meshStyle.opacity = o.opacity;
    v.meshStyle.colorByScalar = !scene.meshScalars.empty();
  }
  if (scene.points) {
    v.points = std::make_unique<vw::PointRenderer>();
    v.points->upload(scene.points->positions, scene.points->normals);
    v.pointStyle.radius =
        o.splat > 0 ? o.splat : vw::defaultSplatRadius(diagonal, scene.points->positions.size());
  }
  v.camera.orthographic = o.ortho;
  o.view.frame(v.camera, scene.bounds, viewport.aspect());
}

int runHeadless(const Options& o, const Scene& scene) {
  vw::HeadlessFrame frame(o.view, "spheremesh-view (headless)");
  Viewer v;
  setup(v, scene, o, frame.size());
  v.spheres.style.pixelTolerance = frame.pixelTolerance();
  frame.bind();
  v.draw(frame.size());
  if (o.pick) {
    vw::Ray ray = v.camera.rayThroughPixel(*o.pick, {o.view.width, o.view.height});
    std::optional<vw::PickHit> hit = vw::pickSphere(scene.model.spheres, ray);
    if (hit)
      std::printf("picked sphere %u at distance %g\n", hit->index, double(hit->distance));
    else
      std::printf("picked nothing\n");
  }
  frame.writeScreenshot();
  std::printf("%s: %dx%d, %zu spheres drawn (%zu of S, %zu segments, %zu triangles) on %s\n",
              o.view.screenshot.c_str(), o.view.width, o.view.height, v.spheres.instanceCount(),
              scene.model.spheres.size(), scene.model.segments.size(), scene.model.triangles.size(),
              frame.window().renderer().c_str());
  return 0;
}

void panel(Viewer& v, const Scene& scene, const std::optional<vw::PickHit>& picked,
           const vw::Viewport& viewport) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(300, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("spheremesh-view");
  ImGui::Text("%zu spheres, %zu segments, %zu triangles", scene.model.spheres.size(),
              scene.model.segments.size(), scene.model.triangles.size());
  ImGui::Text("%zu impostors drawn", v.spheres.instanceCount());
  ImGui::Checkbox("sphere-mesh", &v.showSpheres);
  ImGui::SliderFloat("blend", &v.spheres.style.blend, 0.0f, 1.0f, "%.2f");
  ImGui::SameLine();
  ImGui::TextDisabled("(0 boundary, 1 structure)");
  if (v.mesh) {
    ImGui::Checkbox("mesh", &v.showMesh);
    ImGui::SliderFloat("opacity", &v.meshStyle.opacity, 0.0f, 1.0f, "%.2f");
    ImGui::Checkbox("nearest layer only", &v.meshStyle.nearestLayerOnly);
    if (v.mesh->scalarBounds().y > v.mesh->scalarBounds().x)
      ImGui::Checkbox("colour by distance", &v.meshStyle.colorByScalar);
  }
  if (v.points) {
    ImGui::Checkbox("points", &v.showPoints);
    float diagonal = glm::length(scene.bounds.max - scene.bounds.min);
    ImGui::SliderFloat("splat", &v.pointStyle.radius, 1e-4f * diagonal, 0.02f * diagonal, "%.4f",
                       ImGuiSliderFlags_Logarithmic);
  }
  ImGui::Checkbox("orthographic", &v.camera.orthographic);
  ImGui::SameLine();
  if (ImGui::Button("fit")) v.camera.fit(scene.bounds, viewport.aspect());
  if (picked)
    ImGui::Text(
        "picked sphere %u: (%.4g, %.4g, %.4g) r %.4g", picked->index,
        scene.model.spheres[picked->index].center.x, scene.model.spheres[picked->index].center.y,
        scene.model.spheres[picked->index].center.z, scene.model.spheres[picked->index].radius);
  ImGui::Text("%.1f ms/frame", 1000.0f / std::max(ImGui::GetIO().Framerate, 1e-3f));
  ImGui::End();
}

int runWindow(const Options& o, const Scene& scene) {
  vw::WindowSettings ws;
  ws.width = o.view.width;
  ws.height = o.view.height;
  ws.title = "spheremesh-view: " + o.model;
  vw::GlWindow window(ws);
  vw::CameraController controller;
  Viewer v;
  setup(v, scene, o, window.framebufferSize());
  std::optional<vw::PickHit> picked;
  glm::vec2 cursor(0.0f);
  bool shift = false;
  window.events.mouseButton = [&](int button, int action, int mods) {
    if (vw::ImGuiLayer::wantsMouse() && action == GLFW_PRESS) return;
    shift = (mods & GLFW_MOD_SHIFT) != 0;
    controller.mouseButton(button, action == GLFW_PRESS, shift, cursor);
  };
  window.events.cursor = [&](double x, double y) {
    cursor = glm::vec2(float(x), float(y));
    controller.cursorMoved(cursor, v.camera, window.windowSize());
  };
  window.events.scroll = [&](double, double dy) {
    if (!vw::ImGuiLayer::wantsMouse()) controller.scrolled(float(dy), v.camera);
  };
  window.events.key = [&](int key, int action, int) {
    if (action != GLFW_PRESS || vw::ImGuiLayer::wantsKeyboard()) return;
    if (key == GLFW_KEY_F) v.camera.fit(scene.bounds, window.framebufferSize().aspect());
    if (key == GLFW_KEY_O) v.camera.orthographic = !v.camera.orthographic;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window.handle(), GLFW_TRUE);
  };
  vw::ImGuiLayer gui(window);
  while (!window.shouldClose()) {
    window.pollEvents();
    if (std::optional<glm::vec2> click = controller.takeClick()) {
      vw::Ray ray = v.camera.rayThroughPixel(*click, window.windowSize());
      picked = vw::pickSphere(scene.model.spheres, ray);
      v.spheres.style.highlight = picked ? int(picked->index) : -1;
    }
    vw::Viewport viewport = window.framebufferSize();
    v.draw(viewport);
    gui.beginFrame();
    panel(v, scene, picked, viewport);
    gui.endFrame();
    window.swapBuffers();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o = parse(argc, argv);
  try {
    Scene scene = load(o);
    return o.view.headless ? runHeadless(o, scene) : runWindow(o, scene);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spheremesh-view: %s\n", e.what());
    return 1;
  }
}
