// The demo programs' shared body: options, headless loop with timing and hash, window loop.

#include "demo_app.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "scenes.h"
#include "spheremesh/error.h"
#include "spheremesh/triangle_mesh.h"
#include "spheremesh/viewer/camera_controller.h"
#include "spheremesh/viewer/headless_frame.h"
#include "spheremesh/viewer/imgui_layer.h"
#include "spheremesh/viewer/mesh_renderer.h"
#include "spheremesh/viewer/sphere_mesh_view.h"
#include "spheremesh/viewer/view_options.h"
#include "spheremesh/viewer/window.h"

namespace spheremesh::demo {

namespace vw = spheremesh::viewer;

namespace {

struct Options {
  Scene scene = Scene::Cloth;
  SceneSettings sizes;
  bool quiet = false;
  int frames = -1;
  std::string out;
  // --yaw --pitch --zoom --width --height --supersample --headless --screenshot; the demos
  // look from a little higher and closer than the viewer.
  vw::ViewOptions view = [] {
    vw::ViewOptions v;
    v.pitch = -25.0f;
    v.zoom = 0.8f;
    return v;
  }();
};

const char* usage(Program p) {
  return p == Program::Cloth
             ? "usage: spheremesh-cloth [--scene static|animated] [--resolution N] [--substeps N]\n"
               "                        [--headless --frames N [--screenshot OUT.png] [--out "
               "STATE.txt] [--quiet]]\n"
               "                        [--width W] [--height H] [--supersample S] [--yaw DEG] "
               "[--pitch DEG] [--zoom F]\n"
             : "usage: spheremesh-rigid [--bodies N] [--substeps N]\n"
               "                        [--headless --frames N [--screenshot OUT.png] [--out "
               "STATE.txt] [--quiet]]\n"
               "                        [--width W] [--height H] [--supersample S] [--yaw DEG] "
               "[--pitch DEG] [--zoom F]\n";
}

[[noreturn]] void usageError(Program p, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n%s", p == Program::Cloth ? "spheremesh-cloth" : "spheremesh-rigid",
               message.c_str(), usage(p));
  std::exit(2);
}

template <typename T>
T number(Program p, const std::string& flag, const char* text, T lo, T hi) {
  T v{};
  std::string s(text);
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !(v >= lo && v <= hi))
    usageError(p, flag + " expects a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got '" + s + "'");
  return v;
}

Options parse(Program p, int argc, char** argv) try {
  Options o;
  o.scene = p == Program::Cloth ? Scene::Cloth : Scene::Rigid;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usageError(p, a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(usage(p), stdout);
      std::exit(0);
    } else if (vw::parseViewOption(o.view, argc, argv, i)) {
      continue;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--frames") {
      o.frames = number(p, a, value(), 0, 10'000'000);
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--substeps") {
      o.sizes.substeps = number(p, a, value(), 1, 1000);
    } else if (p == Program::Cloth && a == "--scene") {
      std::string v = value();
      if (v == "static")
        o.scene = Scene::Cloth;
      else if (v == "animated")
        o.scene = Scene::AnimatedCloth;
      else
        usageError(p, "--scene expects static or animated, got '" + v + "'");
    } else if (p == Program::Cloth && a == "--resolution") {
      o.sizes.clothResolution = number(p, a, value(), 2u, 1024u);
    } else if (p == Program::Rigid && a == "--bodies") {
      o.sizes.bodyCount = number(p, a, value(), 0u, 100'000u);
    } else {
      usageError(p, "unknown option '" + a + "'");
    }
  }
  vw::checkViewOptions(o.view);
  if (o.view.headless && o.frames < 0) usageError(p, "--headless needs --frames N");
  if (!o.out.empty() && !o.view.headless) usageError(p, "--out needs --headless");
  return o;
} catch (const vw::OptionError& e) {
  usageError(p, e.what());
}

// Everything the viewer draws: the bodies' and colliders' spheres in world space, the cloth as
// a mesh, and the ground as a quad.
struct Drawing {
  vw::SphereMeshView scenery, bodies;
  vw::MeshRenderer cloth, ground;
  vw::MeshStyle clothStyle, groundStyle;
  vw::Camera camera;
  bool hasCloth = false;

  Drawing() {
    clothStyle.opacity = 1.0f;
    clothStyle.color = {0.32f, 0.55f, 0.85f};
    groundStyle.opacity = 1.0f;
    groundStyle.color = {0.42f, 0.43f, 0.45f};
    bodies.style.colors.sphere = {0.85f, 0.45f, 0.25f, 1.0f};
    bodies.style.colors.segment = bodies.style.colors.triangle = {0.95f, 0.7f, 0.35f, 1.0f};
    scenery.style.colors.sphere = {0.55f, 0.6f, 0.62f, 1.0f};
    scenery.style.colors.segment = scenery.style.colors.triangle = {0.75f, 0.78f, 0.8f, 1.0f};
    TriangleMesh quad;
    const float g = 3.0f;
    quad.positions = {{-g, 0, -g}, {g, 0, -g}, {g, 0, g}, {-g, 0, g}};
    quad.triangles = {{0, 2, 1}, {0, 3, 2}};
    ground.upload(quad);
  }

  static void append(SphereMesh& out, const SphereMesh& m, const std::vector<Sphere>& spheres) {
    uint32_t base = uint32_t(out.spheres.size());
    out.spheres.insert(out.spheres.end(), spheres.begin(), spheres.end());
    for (Segment s : m.segments) out.segments.push_back({s.a + base, s.b + base});
    for (Triangle t : m.triangles) out.triangles.push_back({t.a + base, t.b + base, t.c + base});
  }

  void sync(const PhysicsWorld& world) {
    SphereMesh still, moving;
    for (size_t i = 0; i < world.bodyCount(); ++i) {
      const RigidBody& b = world.body({uint32_t(i)});
      const SphereMesh& m = b.shape->mesh();
      std::vector<Sphere> spheres(m.spheres);
      for (Sphere& s : spheres) s.center = b.shapeToWorld(s.center);
      append(b.type == RigidBodyType::Dynamic ? moving : still, m, spheres);
    }
    for (size_t i = 0; i < world.colliderCount(); ++i) {
      const DeformingCollider& c = world.collider({uint32_t(i)});
      append(still, c.shape->mesh(), c.spheres);
    }
    scenery.setMesh(still);
    bodies.setMesh(moving);
    hasCloth = world.clothCount() > 0;
    if (hasCloth) {
      const Cloth& c = world.cloth({0});
      TriangleMesh mesh;
      mesh.positions = c.particles.position;
      for (const auto& t : c.triangles) mesh.triangles.push_back({t[0], t[1], t[2]});
      cloth.upload(mesh);
    }
  }

  void draw(const vw::Viewport& viewport) {
    vw::clearViewport(viewport, glm::vec4(0.15f, 0.16f, 0.19f, 1.0f));
    vw::Frame frame = vw::makeFrame(camera, viewport);
    scenery.update(camera, viewport);
    bodies.update(camera, viewport);
    if (!scenery.mesh().empty()) scenery.draw(frame);
    if (!bodies.mesh().empty()) bodies.draw(frame);
    ground.draw(frame, groundStyle);
    if (hasCloth) cloth.draw(frame, clothStyle);
  }

  void frameCamera(const Options& o, float aspect) {
    o.view.frame(camera, Bounds{{-1.4f, 0.0f, -1.4f}, {1.4f, 1.5f, 1.4f}}, aspect);
  }
};

void writeState(const std::string& path, const PhysicsWorld& world) {
  std::ofstream f(path);
  if (!f) throw Error("cannot write " + path);
  f.precision(9);
  f << "# spheremesh simulation state after " << world.stepCount() << " steps, hash " << std::hex
    << world.stateHash() << std::dec << "\n";
  for (size_t i = 0; i < world.bodyCount(); ++i) {
    const RigidBody& b = world.body({uint32_t(i)});
    f << "body " << i << " " << b.position.x << " " << b.position.y << " " << b.position.z << " "
      << b.orientation.w << " " << b.orientation.x << " " << b.orientation.y << " "
      << b.orientation.z << "\n";
  }
  for (size_t c = 0; c < world.clothCount(); ++c) {
    const Cloth& cloth = world.cloth({uint32_t(c)});
    for (size_t i = 0; i < cloth.particles.size(); ++i) {
      glm::vec3 p = cloth.particles.position[i];
      f << "particle " << c << " " << i << " " << p.x << " " << p.y << " " << p.z << "\n";
    }
  }
  if (!f) throw Error("cannot write " + path);
}

int runHeadless(const Options& o, PhysicsWorld& world) {
  using Clock = std::chrono::steady_clock;
  double total = 0.0, worst = 0.0;
  for (int f = 0; f < o.frames; ++f) {
    auto t0 = Clock::now();
    world.step();
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    total += ms;
    worst = std::max(worst, ms);
    if (!o.quiet)
      std::printf("frame %d: %.3f ms (%u body contacts, %u particle contacts, %u awake)\n", f + 1,
                  ms, world.stats().rigidContacts, world.stats().particleContacts,
                  world.stats().awakeBodies);
  }
  std::printf("%d frames, %d substeps: mean %.3f ms, max %.3f ms per 1/60 s frame\n", o.frames,
              world.settings().substeps, o.frames > 0 ? total / o.frames : 0.0, worst);
  std::printf("final state hash: %016llx\n", (unsigned long long)world.stateHash());
  if (!o.out.empty()) {
    writeState(o.out, world);
    std::printf("state written to %s\n", o.out.c_str());
  }
  if (!o.view.screenshot.empty()) {
    vw::HeadlessFrame frame(o.view, "spheremesh demo (headless)");
    Drawing d;
    d.frameCamera(o, frame.size().aspect());
    d.scenery.style.pixelTolerance = d.bodies.style.pixelTolerance = frame.pixelTolerance();
    d.sync(world);
    frame.bind();
    d.draw(frame.size());
    frame.writeScreenshot();
    std::printf("%s: %dx%d on %s\n", o.view.screenshot.c_str(), o.view.width, o.view.height,
                frame.window().renderer().c_str());
  }
  return 0;
}

int runWindow(const Options& o, Program p, PhysicsWorld& world) {
  vw::WindowSettings ws;
  ws.width = o.view.width;
  ws.height = o.view.height;
  ws.title = p == Program::Cloth ? "spheremesh-cloth" : "spheremesh-rigid";
  vw::GlWindow window(ws);
  vw::CameraController controller;
  Drawing d;
  d.frameCamera(o, window.framebufferSize().aspect());
  glm::vec2 cursor(0.0f);
  bool paused = false;
  window.events.mouseButton = [&](int button, int action, int mods) {
    if (vw::ImGuiLayer::wantsMouse() && action == GLFW_PRESS) return;
    controller.mouseButton(button, action == GLFW_PRESS, (mods & GLFW_MOD_SHIFT) != 0, cursor);
  };
  window.events.cursor = [&](double x, double y) {
    cursor = glm::vec2(float(x), float(y));
    controller.cursorMoved(cursor, d.camera, window.windowSize());
  };
  window.events.scroll = [&](double, double dy) {
    if (!vw::ImGuiLayer::wantsMouse()) controller.scrolled(float(dy), d.camera);
  };
  window.events.key = [&](int key, int action, int) {
    if (action != GLFW_PRESS || vw::ImGuiLayer::wantsKeyboard()) return;
    if (key == GLFW_KEY_SPACE) paused = !paused;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window.handle(), GLFW_TRUE);
  };
  vw::ImGuiLayer gui(window);
  auto last = std::chrono::steady_clock::now();
  double stepMs = 0.0;
  while (!window.shouldClose()) {
    window.pollEvents();
    auto now = std::chrono::steady_clock::now();
    float elapsed = std::chrono::duration<float>(now - last).count();
    last = now;
    if (!paused) {
      auto t0 = std::chrono::steady_clock::now();
      int n = world.update(elapsed);
      if (n > 0)
        stepMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count() /
                 n;
    }
    d.sync(world);
    vw::Viewport viewport = window.framebufferSize();
    d.draw(viewport);
    gui.beginFrame();
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::Begin(ws.title.c_str());
    ImGui::Text("t = %.2f s, %.3f ms per step (%d substeps)", world.time(), stepMs,
                world.settings().substeps);
    ImGui::Text("%u body contacts, %u particle contacts, %u awake", world.stats().rigidContacts,
                world.stats().particleContacts, world.stats().awakeBodies);
    ImGui::Text("hash %016llx", (unsigned long long)world.stateHash());
    ImGui::Checkbox("paused (space)", &paused);
    ImGui::End();
    gui.endFrame();
    window.swapBuffers();
  }
  return 0;
}

}  // namespace

int runDemo(Program p, int argc, char** argv) {
  Options o = parse(p, argc, argv);
  try {
    PhysicsWorld world(worldSettings(o.sizes));
    buildScene(world, o.scene, o.sizes);
    return o.view.headless ? runHeadless(o, world) : runWindow(o, p, world);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", p == Program::Cloth ? "spheremesh-cloth" : "spheremesh-rigid",
                 e.what());
    return 1;
  }
}

}  // namespace spheremesh::demo
