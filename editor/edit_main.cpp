// spheremesh-edit: interactive sphere-mesh tweaking (the seed paper's section 4, engineered):
// select, move, resize, collapse with the SQEM fit, duplicate, new triangle, delete,
// connect/disconnect, N more automatic collapses, unbounded undo/redo, autosave/recovery, live
// Hausdorff figures against the target mesh. A thin window layer over the GL-free model in
// editor/editor/ (SphereMesh::editor_core); --script replays an editing session headless.
// Run directly or as `spheremesh edit ...`.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/ext/quaternion_trigonometric.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "spheremesh/editor/autosave.h"
#include "spheremesh/editor/document.h"
#include "spheremesh/editor/figures.h"
#include "spheremesh/editor/script.h"
#include "spheremesh/error.h"
#include "spheremesh/mesh_input.h"
#include "spheremesh/sphere_mesh_io.h"
#include "spheremesh/viewer/camera_controller.h"
#include "spheremesh/viewer/headless_frame.h"
#include "spheremesh/viewer/imgui_layer.h"
#include "spheremesh/viewer/mesh_renderer.h"
#include "spheremesh/viewer/picking.h"
#include "spheremesh/viewer/sphere_mesh_view.h"
#include "spheremesh/viewer/sphere_renderer.h"
#include "spheremesh/viewer/view_options.h"
#include "spheremesh/viewer/window.h"

namespace sm = spheremesh;
namespace ed = spheremesh::editor;
namespace vw = spheremesh::viewer;

namespace {

const char* kUsage =
    "usage: spheremesh-edit MODEL [--mesh TARGET] [--script FILE] [--output OUT] [--assess]\n"
    "                       [--samples N] [--recover | --discard-autosave] [--no-autosave]\n"
    "                       [--ortho] [--structure B] [--opacity A] [--no-target-mesh]\n"
    "                       [--color-distance] [--yaw DEG] [--pitch DEG] [--zoom F]\n"
    "                       [--select I,J,...] [--no-panel] [--help-overlay]\n"
    "                       [--headless [--screenshot OUT.png [--width W] [--height H]]]\n"
    "  MODEL               sphere-mesh to edit (.sphere-mesh, .ply, .gltf, .glb)\n"
    "  --mesh TARGET       target triangle mesh (OBJ, OFF, PLY, STL, glTF): the quadrics of\n"
    "                      collapse and auto, and the live Hausdorff figures\n"
    "  --script FILE       run an editing script first (one operation per line; see\n"
    "                      editor/editor/include/spheremesh/editor/script.h)\n"
    "  --output OUT        save the result to OUT after the script (format by extension)\n"
    "  --assess            print both Hausdorff distances after the script\n"
    "  --samples N         samples per side of the live figures (default 20000)\n"
    "  --recover           start from MODEL.autosave (unsaved edits of a crashed session)\n"
    "  --discard-autosave  delete MODEL.autosave and start from MODEL\n"
    "  --no-autosave       do not write MODEL.autosave after edits (window mode)\n"
    "  --headless          no window: run the script, save, and with --screenshot render one\n"
    "                      frame (with the panel) offscreen to a PNG\n"
    "window: click select (shift+click add/remove), drag a selected sphere: move in the screen\n"
    "        plane, ctrl+drag: move toward/away, alt+drag: radius; drag elsewhere orbit,\n"
    "        right/middle drag pan, wheel zoom; C collapse, D duplicate, T triangle, Del\n"
    "        delete, J connect, shift+J disconnect, A auto, Ctrl+Z undo, Ctrl+Y redo,\n"
    "        Ctrl+S save, Ctrl+A select all, F fit, O ortho, H help, Esc cancel/deselect\n";

struct Options {
  std::string model, mesh, script, output;
  bool assess = false, recover = false, discard = false, autosave = true;
  bool ortho = false, colorDistance = false, hideTarget = false, panel = true, help = false;
  float blend = 0.0f, opacity = 0.35f;
  // --yaw --pitch --zoom --width --height --headless --screenshot; no --supersample, which
  // would shrink the panel drawn at window scale.
  vw::ViewOptions view = [] {
    vw::ViewOptions v;
    v.maxSupersample = 1;
    return v;
  }();
  size_t samples = 20000;
  std::vector<uint32_t> select;
};

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "spheremesh-edit: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

template <typename T>
T number(const std::string& flag, const std::string& s, T lo, T hi) {
  T v{};
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !(v >= lo && v <= hi))
    usageError(flag + " expects a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got '" + s + "'");
  return v;
}

Options parse(int argc, char** argv) try {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (vw::parseViewOption(o.view, argc, argv, i)) {
      continue;
    } else if (a == "--mesh") {
      o.mesh = value();
    } else if (a == "--script") {
      o.script = value();
    } else if (a == "--output" || a == "-o") {
      o.output = value();
    } else if (a == "--assess") {
      o.assess = true;
    } else if (a == "--recover") {
      o.recover = true;
    } else if (a == "--discard-autosave") {
      o.discard = true;
    } else if (a == "--no-autosave") {
      o.autosave = false;
    } else if (a == "--ortho") {
      o.ortho = true;
    } else if (a == "--color-distance") {
      o.colorDistance = true;
    } else if (a == "--no-target-mesh") {
      o.hideTarget = true;
    } else if (a == "--no-panel") {
      o.panel = false;
    } else if (a == "--help-overlay") {
      o.help = true;
    } else if (a == "--structure") {
      o.blend = number(a, value(), 0.0f, 1.0f);
    } else if (a == "--opacity") {
      o.opacity = number(a, value(), 0.0f, 1.0f);
    } else if (a == "--samples") {
      o.samples = number<size_t>(a, value(), 100, 10'000'000);
    } else if (a == "--select") {
      std::string v = value();
      for (size_t start = 0; start <= v.size();) {
        size_t comma = std::min(v.find(',', start), v.size());
        o.select.push_back(number<uint32_t>(a, v.substr(start, comma - start), 0, 1u << 30));
        start = comma + 1;
      }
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
  if (o.recover && o.discard) usageError("--recover and --discard-autosave exclude each other");
  return o;
} catch (const vw::OptionError& e) {
  usageError(e.what());
}

// ----------------------------------------------------------------------------------------------
// The editor's view state and interaction (everything not in the document).

struct Editor {
  ed::Document doc;
  std::string modelPath;
  std::shared_ptr<const ed::FitTarget> target;
  std::unique_ptr<ed::LiveFigures> live;
  std::optional<ed::Figures> figures;  // shown
  std::unique_ptr<ed::Autosave> autosave;
  std::optional<ed::Recovery> recovery;  // offered in the window at start
  size_t samples = 20000;

  // View.
  vw::Camera camera;
  vw::CameraController controller;
  std::unique_ptr<vw::SphereMeshView> view;
  std::unique_ptr<vw::SphereRenderer> selectionRenderer;
  std::unique_ptr<vw::MeshRenderer> meshRenderer;
  vw::MeshStyle meshStyle;
  bool showTarget = true, colorDistance = false, showPanel = true, showHelp = false;
  uint64_t viewRevision = UINT64_MAX, selectionRevision = UINT64_MAX;
  uint64_t requestedRevision = UINT64_MAX, coloredRevision = UINT64_MAX;
  bool requestedPerVertex = false;
  sm::Bounds sceneBounds;

  // Interaction.
  enum class Drag { None, Move, Depth, Radius, Grab };
  Drag drag = Drag::None;
  bool pressedOnSphere = false, dragStarted = false;
  glm::vec2 cursor{0.0f}, pressAt{0.0f}, lastCursor{0.0f};
  float dragDepth = 1.0f;  // view depth of the grabbed sphere (sets world units per pixel)
  int hovered = -1;
  int autoCount = 5;
  std::string status, message;  // status: what a click does; message: result of the last op
  char saveAs[512] = "";

  void say(const std::string& m) { message = m; }

  // Runs @p op, reporting an EditError in the message line instead of failing.
  template <typename Op>
  bool run(const char* what, Op&& op) {
    try {
      op();
      say(what);
      return true;
    } catch (const std::exception& e) {
      say(e.what());
      return false;
    }
  }
};

sm::Bounds unite(sm::Bounds a, const sm::Bounds& b) {
  return {glm::min(a.min, b.min), glm::max(a.max, b.max)};
}

sm::Bounds sceneBoundsOf(const Editor& e) {
  sm::Bounds b = e.doc.mesh().empty() ? sm::Bounds{} : sm::solidBounds(e.doc.mesh());
  if (e.target)
    for (const glm::vec3& p : e.target->mesh().positions) b = unite(b, {p, p});
  return b;
}

void fit(Editor& e, const vw::Viewport& viewport) {
  e.sceneBounds = sceneBoundsOf(e);
  e.camera.fit(e.sceneBounds, viewport.aspect());
}

float diagonalOf(const sm::Bounds& b) {
  return glm::length(b.max - b.min);
}

// Brings the GPU side and the figures up to date with the document (once per frame).
void sync(Editor& e) {
  const sm::SphereMesh& mesh = e.doc.mesh();
  if (e.viewRevision != e.doc.revision()) {
    e.view->setMesh(mesh);
    e.viewRevision = e.doc.revision();
    e.selectionRevision = UINT64_MAX;
  }
  if (e.selectionRevision != e.doc.selectionRevision()) {
    // Selected spheres are drawn again, slightly larger, in the highlight colour: the view's own
    // highlight holds one sphere only (the hovered one).
    std::vector<sm::Sphere> selected;
    const float pad = 0.002f * std::max(diagonalOf(e.sceneBounds), 1e-6f);
    for (uint32_t i : e.doc.selection())
      if (i < mesh.spheres.size())
        selected.push_back({mesh.spheres[i].center, mesh.spheres[i].radius + pad});
    e.selectionRenderer->upload(selected, glm::vec4(1.0f, 0.82f, 0.15f, 1.0f));
    e.selectionRevision = e.doc.selectionRevision();
  }
  if (e.live) {
    const bool perVertex = e.colorDistance;
    if (e.requestedRevision != e.doc.revision() || (perVertex && !e.requestedPerVertex)) {
      e.live->request(mesh, e.doc.revision(), perVertex);
      e.requestedRevision = e.doc.revision();
      e.requestedPerVertex = perVertex;
    }
    if (std::optional<ed::Figures> f = e.live->latest()) e.figures = std::move(f);
  }
  if (e.meshRenderer && e.colorDistance && e.figures && !e.figures->vertexDistances.empty() &&
      e.coloredRevision != e.figures->revision) {
    e.meshRenderer->upload(e.target->mesh(), e.figures->vertexDistances);
    e.coloredRevision = e.figures->revision;
  }
  e.meshStyle.colorByScalar = e.colorDistance && e.coloredRevision != UINT64_MAX;
  if (e.autosave) e.autosave->update(e.doc);
}

void draw(Editor& e, const vw::Viewport& viewport) {
  vw::clearViewport(viewport, glm::vec4(0.15f, 0.16f, 0.19f, 1.0f));
  e.view->style.highlight = e.hovered;
  e.view->update(e.camera, viewport);
  vw::Frame frame = vw::makeFrame(e.camera, viewport);
  e.view->draw(frame);
  vw::SphereStyle selectionStyle;
  e.selectionRenderer->draw(frame, selectionStyle);
  if (e.meshRenderer && e.showTarget) e.meshRenderer->draw(frame, e.meshStyle);
}

// World-space axes of the screen for the current camera.
glm::vec3 screenRight(const vw::Camera& c) {
  return c.orientation * glm::vec3(1, 0, 0);
}
glm::vec3 screenUp(const vw::Camera& c) {
  return c.orientation * glm::vec3(0, 1, 0);
}
glm::vec3 towardViewer(const vw::Camera& c) {
  return c.orientation * glm::vec3(0, 0, 1);
}

float viewDepth(const vw::Camera& c, glm::vec3 p) {
  return std::max(glm::dot(c.eye() - p, towardViewer(c)), 1e-6f);
}

// Starts moving the freshly created (selected) spheres with the mouse, as the seed paper's
// duplicate and new-triangle operations do; a click confirms, Esc or a right click cancels
// (and removes them).
void startGrab(Editor& e) {
  if (e.doc.selection().empty()) return;
  e.drag = Editor::Drag::Grab;
  e.dragDepth = viewDepth(e.camera, e.doc.mesh().spheres[e.doc.selection()[0]].center);
  e.lastCursor = e.cursor;
  e.doc.beginGesture("place new sphere");
}

void dragTo(Editor& e, glm::vec2 cursor, const vw::Viewport& window) {
  const glm::vec2 d = cursor - e.lastCursor;
  e.lastCursor = cursor;
  if (d == glm::vec2(0.0f)) return;
  const float px = e.camera.pixelSize(e.dragDepth, window.height);
  try {
    switch (e.drag) {
      case Editor::Drag::Move:
      case Editor::Drag::Grab:
        e.doc.translate(px * (d.x * screenRight(e.camera) - d.y * screenUp(e.camera)));
        break;
      case Editor::Drag::Depth:
        // Mouse up pushes away from the viewer.
        e.doc.translate(px * d.y * towardViewer(e.camera));
        break;
      case Editor::Drag::Radius:
        e.doc.scaleRadius(std::exp(0.005f * d.x));
        break;
      case Editor::Drag::None:
        break;
    }
  } catch (const std::exception& ex) {
    e.say(ex.what());
  }
}

std::optional<vw::PickHit> pickAt(const Editor& e, glm::vec2 pixel, const vw::Viewport& window) {
  return vw::pickSphere(e.doc.mesh().spheres, e.camera.rayThroughPixel(pixel, window));
}

void doUndo(Editor& e) {
  const std::string label = e.doc.undoLabel();
  e.say(e.doc.undo() ? "undid " + label : "nothing to undo");
}
void doRedo(Editor& e) {
  const std::string label = e.doc.redoLabel();
  e.say(e.doc.redo() ? "redid " + label : "nothing to redo");
}
void doSave(Editor& e, const std::string& path) {
  if (e.run("saved", [&] { e.doc.save(path); })) e.say("saved " + path);
}
void doAuto(Editor& e) {
  try {
    const size_t done = e.doc.autoCollapse(size_t(std::max(e.autoCount, 1)));
    e.say("auto: " + std::to_string(done) + " collapses");
  } catch (const std::exception& ex) {
    e.say(ex.what());
  }
}

// The status line: what a click or drag does now, given the modifiers and what is under the
// cursor.
std::string statusLine(const Editor& e, bool shift, bool ctrl, bool alt) {
  if (e.drag == Editor::Drag::Grab) return "placing: move the mouse, click to drop, Esc cancels";
  if (e.drag == Editor::Drag::Move) return "moving in the screen plane (release to finish)";
  if (e.drag == Editor::Drag::Depth) return "moving toward/away (mouse up = away)";
  if (e.drag == Editor::Drag::Radius) return "changing the radius (drag right = larger)";
  if (e.hovered >= 0) {
    const std::string s = "sphere " + std::to_string(e.hovered);
    const bool selected = std::find(e.doc.selection().begin(), e.doc.selection().end(),
                                    uint32_t(e.hovered)) != e.doc.selection().end();
    if (shift) return "click: " + std::string(selected ? "unselect " : "add ") + s;
    if (ctrl) return "drag: move the selection toward/away from you";
    if (alt) return "drag: change the selected radii";
    return "click: select " + s + "; drag: move" + (selected ? " the selection" : " it") +
           " (ctrl: depth, alt: radius, shift+click: add)";
  }
  return "click: select nothing; drag: orbit; right drag: pan; wheel: zoom; H: help";
}

void helpOverlay(Editor& e) {
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x * 0.5f, 40), ImGuiCond_Always,
                          ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.85f);
  if (!ImGui::Begin("help (H)", &e.showHelp,
                    ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  const char* rows[][2] = {
      {"click", "select a sphere (nothing: clear)"},
      {"shift+click", "add / remove a sphere"},
      {"drag a sphere", "move the selection in the screen plane"},
      {"ctrl+drag", "move the selection toward / away from you"},
      {"alt+drag", "change the selected radii (right = larger)"},
      {"drag elsewhere", "orbit; right/middle drag pan; wheel zoom"},
      {"C", "collapse the selected spheres into one (SQEM fit)"},
      {"D", "duplicate (joined by a segment), then place it"},
      {"T", "new sphere + triangle on the 2 selected, then place it"},
      {"Del / X", "delete the selected spheres and their elements"},
      {"J / shift+J", "connect / disconnect (2: segment, 3: triangle)"},
      {"A", "N more automatic collapses"},
      {"Ctrl+Z / Ctrl+Y", "undo / redo (unbounded)"},
      {"Ctrl+S", "save (MODEL's format); autosave: MODEL.autosave"},
      {"Ctrl+A / Esc", "select all / cancel, clear the selection"},
      {"F / O / B", "fit / ortho-perspective / boundary-structure"},
      {"M / V", "target mesh on-off / colour by distance"},
  };
  if (ImGui::BeginTable("keys", 2)) {
    for (auto& r : rows) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextColored(ImVec4(1.0f, 0.82f, 0.3f, 1.0f), "%s", r[0]);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(r[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

// A button with its shortcut in the tooltip; disabled (greyed) when @p enabled is false.
bool opButton(const char* label, const char* tip, bool enabled, bool sameLine = true) {
  if (sameLine) ImGui::SameLine();
  // Dimmed by hand: ImGui 1.86's BeginDisabled does not dim reliably with this style.
  if (!enabled) ImGui::PushStyleVar(ImGuiStyleVar_Alpha, 0.35f);
  const bool pressed = ImGui::Button(label);
  if (!enabled) ImGui::PopStyleVar();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
  return pressed && enabled;
}

void panel(Editor& e, const vw::Viewport& viewport) {
  const sm::SphereMesh& m = e.doc.mesh();
  const sm::Counts k = sm::countElements(m);
  const size_t nsel = e.doc.selection().size();
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("spheremesh-edit");
  ImGui::Text("%s%s", e.modelPath.c_str(), e.doc.modified() ? " *" : "");
  ImGui::Text("%zu spheres, %zu segments, %zu triangles", k.spheres, k.segments, k.triangles);
  if (nsel == 0) {
    ImGui::TextDisabled("nothing selected");
  } else {
    std::string s = "selected:";
    for (size_t i = 0; i < std::min<size_t>(nsel, 12); ++i)
      s += " " + std::to_string(e.doc.selection()[i]);
    if (nsel > 12) s += " ...";
    ImGui::TextUnformatted(s.c_str());
    if (nsel == 1) {
      const sm::Sphere& sp = m.spheres[e.doc.selection()[0]];
      ImGui::Text("  c (%.4g, %.4g, %.4g)  r %.4g", sp.center.x, sp.center.y, sp.center.z,
                  sp.radius);
    }
  }

  if (e.target) {
    ImGui::Separator();
    if (e.figures && e.figures->error.empty()) {
      ImGui::Text("A->B %.3f%%   B->A %.3f%%", e.figures->a2b, e.figures->b2a);
      ImGui::SameLine();
      ImGui::TextDisabled("(?)");
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Hausdorff distances in %% of the target's diagonal (exact per sample, %zu "
            "samples per side)\nA->B: target mesh to sphere-mesh, B->A: sphere-mesh to target\n"
            "means: %.3f%%, %.3f%%; %.0f ms",
            e.samples, e.figures->a2bMean, e.figures->b2aMean, e.figures->milliseconds);
    } else if (e.figures) {
      ImGui::TextDisabled("figures: %s", e.figures->error.c_str());
    } else {
      ImGui::TextDisabled("A->B ...   B->A ...");
    }
    const bool updating = e.live && e.live->updating();
    if (updating) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "updating\xE2\x80\xA6");
    }
  }

  ImGui::Separator();
  ImGui::TextDisabled("operations");
  if (opButton("collapse",
               "C: merge the selected spheres (2 or more) into one; centre and "
               "radius minimise their summed quadrics",
               nsel >= 2, false))
    e.run("collapsed", [&] { e.doc.collapse(); });
  if (opButton("duplicate",
               "D: a copy of each selected sphere joined to it by a segment, then "
               "placed with the mouse",
               nsel >= 1)) {
    if (e.run("duplicated", [&] { e.doc.duplicate(); })) startGrab(e);
  }
  if (opButton("triangle",
               "T: a new sphere between the 2 selected, joined to them by a "
               "triangle, then placed with the mouse",
               nsel == 2)) {
    if (e.run("triangle added", [&] { e.doc.addTriangle(); })) startGrab(e);
  }
  if (opButton("delete", "Del or X: delete the selected spheres and their elements", nsel >= 1))
    e.run("deleted", [&] { e.doc.deleteSelected(); });
  if (opButton("connect", "J: join the 2 selected by a segment, the 3 by a triangle",
               nsel == 2 || nsel == 3, false))
    e.run("connected", [&] { e.doc.connect(); });
  if (opButton("disconnect",
               "shift+J: remove the segment of the 2 selected or the triangle "
               "of the 3",
               nsel == 2 || nsel == 3))
    e.run("disconnected", [&] { e.doc.disconnect(); });
  if (opButton("auto", "A: continue the automatic SQEM collapse for N more collapses",
               e.target != nullptr && m.spheres.size() > 1, false))
    doAuto(e);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("N", &e.autoCount);
  e.autoCount = std::clamp(e.autoCount, 1, 100000);
  ImGui::TextDisabled("radius");
  ImGui::SameLine();
  if (opButton("-10%", "shrink the selected radii (or alt+drag left)", nsel >= 1, false))
    e.run("radius", [&] { e.doc.scaleRadius(1.0f / 1.1f); });
  if (opButton("+10%", "grow the selected radii (or alt+drag right)", nsel >= 1))
    e.run("radius", [&] { e.doc.scaleRadius(1.1f); });

  const std::string undoTip = "Ctrl+Z: undo " + e.doc.undoLabel();
  const std::string redoTip = "Ctrl+Y: redo " + e.doc.redoLabel();
  if (opButton("undo", undoTip.c_str(), e.doc.canUndo(), false)) doUndo(e);
  if (opButton("redo", redoTip.c_str(), e.doc.canRedo())) doRedo(e);
  ImGui::SameLine();
  ImGui::TextDisabled("%zu / %zu steps", e.doc.undoDepth(), e.doc.redoDepth());
  if (opButton("save", "Ctrl+S: save to MODEL in its format (atomically)", true, false))
    doSave(e, e.modelPath);
  ImGui::SameLine();
  if (opButton("save as", "save to the path typed on the right (.sphere-mesh .ply .gltf .glb)",
               e.saveAs[0] != 0, false))
    doSave(e, e.saveAs);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##saveas", e.saveAs, sizeof e.saveAs);

  ImGui::Separator();
  ImGui::TextDisabled("view");
  ImGui::SliderFloat("blend", &e.view->style.blend, 0.0f, 1.0f, "%.2f");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("B: 0 boundary (true radii), 1 structure");
  if (e.meshRenderer) {
    ImGui::Checkbox("target mesh (M)", &e.showTarget);
    ImGui::SameLine();
    ImGui::Checkbox("colour by distance (V)", &e.colorDistance);
    ImGui::SliderFloat("opacity", &e.meshStyle.opacity, 0.0f, 1.0f, "%.2f");
  }
  ImGui::Checkbox("orthographic (O)", &e.camera.orthographic);
  ImGui::SameLine();
  if (ImGui::Button("fit (F)")) fit(e, viewport);
  ImGui::SameLine();
  ImGui::Checkbox("help (H)", &e.showHelp);

  ImGui::Separator();
  ImGui::TextWrapped("%s", e.status.c_str());
  if (!e.message.empty())
    ImGui::TextColored(ImVec4(0.6f, 0.85f, 1.0f, 1.0f), "%s", e.message.c_str());
  ImGui::End();
}

void recoveryPopup(Editor& e) {
  if (!e.recovery) return;
  ImGui::OpenPopup("Recover unsaved edits?");
  if (ImGui::BeginPopupModal("Recover unsaved edits?", nullptr,
                             ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s holds edits of an earlier session that were never saved",
                e.recovery->path.c_str());
    ImGui::Text("(%zu spheres; the model has %zu).", e.recovery->mesh.spheres.size(),
                e.doc.mesh().spheres.size());
    if (ImGui::Button("recover")) {
      e.run("recovered the autosave (undo returns to the file)",
            [&] { e.doc.replaceMesh(e.recovery->mesh, "recover"); });
      e.recovery.reset();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("discard")) {
      if (e.autosave) e.autosave->remove();
      std::remove(e.recovery->path.c_str());
      e.recovery.reset();
      e.say("autosave discarded");
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void setupView(Editor& e, const Options& o, const vw::Viewport& viewport) {
  e.view = std::make_unique<vw::SphereMeshView>();
  e.selectionRenderer = std::make_unique<vw::SphereRenderer>();
  e.view->style.blend = o.blend;
  if (e.target) {
    e.meshRenderer = std::make_unique<vw::MeshRenderer>();
    e.meshRenderer->upload(e.target->mesh());
    e.meshStyle.opacity = o.opacity;
  }
  e.showTarget = !o.hideTarget;
  e.colorDistance = o.colorDistance && e.target;
  e.showPanel = o.panel;
  e.showHelp = o.help;
  e.camera.orientation = o.view.orientation();
  e.camera.orthographic = o.ortho;
  fit(e, viewport);
  e.camera.distance *= o.view.zoom;
}

void printFigures(const Editor& e) {
  const sm::Counts k = sm::countElements(e.doc.mesh());
  std::printf("%zu spheres, %zu segments, %zu triangles", k.spheres, k.segments, k.triangles);
  if (e.figures && e.figures->error.empty())
    std::printf("; A->B %.3f%%  B->A %.3f%%  (%zu samples per side)", double(e.figures->a2b),
                double(e.figures->b2a), e.samples);
  std::printf("\n");
}

int runHeadless(Editor& e, const Options& o) {
  if (o.view.screenshot.empty()) {
    if (o.assess) printFigures(e);
    return 0;
  }
  vw::HeadlessFrame frame(o.view, "spheremesh-edit (headless)");
  setupView(e, o, frame.size());
  e.status = statusLine(e, false, false, false);
  vw::ImGuiLayer gui(frame.window());
  // ImGui lays auto-sized windows out over a couple of frames: draw a few, keep the last.
  for (int i = 0; i < 3; ++i) {
    sync(e);
    frame.bind();
    draw(e, frame.size());
    gui.beginFrame();
    if (e.showPanel) panel(e, frame.size());
    if (e.showHelp) helpOverlay(e);
    gui.endFrame();
  }
  frame.writeScreenshot();
  std::printf("%s: %dx%d on %s\n", o.view.screenshot.c_str(), o.view.width, o.view.height,
              frame.window().renderer().c_str());
  if (o.assess) printFigures(e);
  return 0;
}

int runWindow(Editor& e, const Options& o) {
  vw::WindowSettings ws;
  ws.width = o.view.width;
  ws.height = o.view.height;
  ws.title = "spheremesh-edit: " + o.model;
  vw::GlWindow window(ws);
  setupView(e, o, window.framebufferSize());
  GLFWwindow* w = window.handle();
  auto held = [&](int a, int b) {
    return glfwGetKey(w, a) == GLFW_PRESS || glfwGetKey(w, b) == GLFW_PRESS;
  };
  auto shift = [&] { return held(GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT); };
  auto ctrl = [&] { return held(GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL); };
  auto alt = [&] { return held(GLFW_KEY_LEFT_ALT, GLFW_KEY_RIGHT_ALT); };

  auto cancelGrab = [&] {
    e.doc.cancelGesture();
    e.doc.undo();  // the duplicate / triangle itself
    e.drag = Editor::Drag::None;
    e.say("cancelled");
  };

  window.events.mouseButton = [&](int button, int action, int mods) {
    if (vw::ImGuiLayer::wantsMouse() && action == GLFW_PRESS) return;
    const bool down = action == GLFW_PRESS;
    if (e.drag == Editor::Drag::Grab) {
      if (!down) return;
      if (button == GLFW_MOUSE_BUTTON_LEFT) {
        e.doc.endGesture();
        e.drag = Editor::Drag::None;
        e.say("placed");
      } else {
        cancelGrab();
      }
      return;
    }
    if (button == GLFW_MOUSE_BUTTON_LEFT && down) {
      std::optional<vw::PickHit> hit = pickAt(e, e.cursor, window.windowSize());
      e.pressAt = e.lastCursor = e.cursor;
      e.dragStarted = false;
      e.pressedOnSphere = hit.has_value();
      if (hit) {
        const auto& s = e.doc.selection();
        const bool selected = std::find(s.begin(), s.end(), hit->index) != s.end();
        if (mods & GLFW_MOD_SHIFT) {
          e.doc.toggle(hit->index);
        } else if (!selected) {
          const uint32_t one = hit->index;
          e.doc.select(std::span<const uint32_t>(&one, 1));
        }
        e.dragDepth = viewDepth(e.camera, e.doc.mesh().spheres[hit->index].center);
        e.drag = (mods & GLFW_MOD_CONTROL) ? Editor::Drag::Depth
                 : (mods & GLFW_MOD_ALT)   ? Editor::Drag::Radius
                                           : Editor::Drag::Move;
        return;  // the camera does not see this press
      }
    }
    if (button == GLFW_MOUSE_BUTTON_LEFT && !down && e.pressedOnSphere) {
      if (e.dragStarted) e.doc.endGesture();
      e.drag = Editor::Drag::None;
      e.pressedOnSphere = false;
      return;
    }
    e.controller.mouseButton(button, down, (mods & GLFW_MOD_SHIFT) != 0, e.cursor);
  };
  window.events.cursor = [&](double x, double y) {
    e.cursor = glm::vec2(float(x), float(y));
    if (e.drag == Editor::Drag::Grab) {
      dragTo(e, e.cursor, window.windowSize());
      return;
    }
    if (e.pressedOnSphere && e.drag != Editor::Drag::None && !e.doc.selection().empty()) {
      if (!e.dragStarted && glm::length(e.cursor - e.pressAt) > 3.0f) {
        e.dragStarted = true;
        e.lastCursor = e.pressAt;
        e.doc.beginGesture(e.drag == Editor::Drag::Radius  ? "radius drag"
                           : e.drag == Editor::Drag::Depth ? "depth drag"
                                                           : "move drag");
      }
      if (e.dragStarted) dragTo(e, e.cursor, window.windowSize());
      return;
    }
    e.controller.cursorMoved(e.cursor, e.camera, window.windowSize());
  };
  window.events.scroll = [&](double, double dy) {
    if (!vw::ImGuiLayer::wantsMouse()) e.controller.scrolled(float(dy), e.camera);
  };
  window.events.key = [&](int key, int action, int mods) {
    if (action != GLFW_PRESS || vw::ImGuiLayer::wantsKeyboard()) return;
    const bool c = mods & GLFW_MOD_CONTROL, s = mods & GLFW_MOD_SHIFT;
    if (e.drag == Editor::Drag::Grab) {
      if (key == GLFW_KEY_ESCAPE) cancelGrab();
      return;
    }
    if (e.drag != Editor::Drag::None) return;  // no operations in the middle of a drag
    if (c && key == GLFW_KEY_Z) {
      s ? doRedo(e) : doUndo(e);
    } else if (c && key == GLFW_KEY_Y) {
      doRedo(e);
    } else if (c && key == GLFW_KEY_S) {
      doSave(e, e.modelPath);
    } else if (c && key == GLFW_KEY_A) {
      e.doc.selectAll();
    } else if (c) {
      return;
    } else if (key == GLFW_KEY_C) {
      e.run("collapsed", [&] { e.doc.collapse(); });
    } else if (key == GLFW_KEY_D) {
      if (e.run("duplicated", [&] { e.doc.duplicate(); })) startGrab(e);
    } else if (key == GLFW_KEY_T) {
      if (e.run("triangle added", [&] { e.doc.addTriangle(); })) startGrab(e);
    } else if (key == GLFW_KEY_DELETE || key == GLFW_KEY_X) {
      e.run("deleted", [&] { e.doc.deleteSelected(); });
    } else if (key == GLFW_KEY_J) {
      if (s)
        e.run("disconnected", [&] { e.doc.disconnect(); });
      else
        e.run("connected", [&] { e.doc.connect(); });
    } else if (key == GLFW_KEY_A) {
      doAuto(e);
    } else if (key == GLFW_KEY_F) {
      fit(e, window.framebufferSize());
    } else if (key == GLFW_KEY_O) {
      e.camera.orthographic = !e.camera.orthographic;
    } else if (key == GLFW_KEY_B) {
      e.view->style.blend = e.view->style.blend < 0.5f ? 1.0f : 0.0f;
    } else if (key == GLFW_KEY_M) {
      e.showTarget = !e.showTarget;
    } else if (key == GLFW_KEY_V) {
      e.colorDistance = !e.colorDistance && e.target;
    } else if (key == GLFW_KEY_H || key == GLFW_KEY_F1) {
      e.showHelp = !e.showHelp;
    } else if (key == GLFW_KEY_ESCAPE) {
      e.doc.clearSelection();
    }
  };
  vw::ImGuiLayer gui(window);
  while (!window.shouldClose()) {
    window.pollEvents();
    if (std::optional<glm::vec2> click = e.controller.takeClick()) {
      // A click on empty space (the camera saw it): clear the selection, unless adding.
      if (!shift()) e.doc.clearSelection();
      (void)click;
    }
    std::optional<vw::PickHit> hover =
        vw::ImGuiLayer::wantsMouse() ? std::nullopt : pickAt(e, e.cursor, window.windowSize());
    e.hovered = hover ? int(hover->index) : -1;
    e.status = statusLine(e, shift(), ctrl(), alt());
    sync(e);
    vw::Viewport viewport = window.framebufferSize();
    draw(e, viewport);
    gui.beginFrame();
    if (e.showPanel) panel(e, viewport);
    if (e.showHelp) helpOverlay(e);
    recoveryPopup(e);
    gui.endFrame();
    window.swapBuffers();
  }
  if (e.doc.inGesture()) e.doc.endGesture();
  if (e.autosave) {
    if (e.doc.modified()) {
      e.autosave->flush(e.doc);
      std::fprintf(stderr,
                   "spheremesh-edit: unsaved edits kept in %s (run with --recover to load them)\n",
                   e.autosave->path().c_str());
    } else {
      e.autosave->remove();
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o = parse(argc, argv);
  try {
    Editor e;
    e.modelPath = o.model;
    e.samples = o.samples;
    e.doc = ed::Document(sm::readSphereMesh(o.model));
    const std::string autosavePath = ed::Autosave::pathFor(o.model);
    if (o.discard) std::remove(autosavePath.c_str());
    std::optional<ed::Recovery> recovery = ed::findRecovery(o.model, e.doc.mesh());
    if (o.recover) {
      if (!recovery) throw sm::Error(autosavePath + ": no unsaved edits to recover");
      e.doc.replaceMesh(recovery->mesh, "recover");
      std::fprintf(stderr, "spheremesh-edit: recovered %s\n", recovery->path.c_str());
    } else if (recovery) {
      if (o.view.headless || !o.script.empty())
        std::fprintf(stderr,
                     "spheremesh-edit: note: %s holds unsaved edits of an earlier session "
                     "(--recover loads them, --discard-autosave deletes them)\n",
                     recovery->path.c_str());
      else
        e.recovery = std::move(recovery);
    }
    if (!o.mesh.empty()) {
      e.target = std::make_shared<const ed::FitTarget>(sm::readTriangleMesh(o.mesh));
      e.doc.setTarget(e.target);
    }
    if (!o.script.empty()) {
      ed::ScriptSettings ss;
      ss.out = &std::cout;
      ss.assessSamples = o.samples;
      ed::runScript(e.doc, ed::readScript(o.script), ss);
    }
    if (!o.select.empty()) e.doc.select(o.select);
    if (!o.output.empty()) {
      e.doc.save(o.output);
      std::printf("wrote %s\n", o.output.c_str());
    }
    if (o.view.headless) {
      if (e.target && (o.assess || !o.view.screenshot.empty()))
        e.figures =
            ed::measure(*e.target, e.doc.mesh(), o.samples, o.colorDistance, e.doc.revision());
      return runHeadless(e, o);
    }
    if (e.target) e.live = std::make_unique<ed::LiveFigures>(e.target, o.samples);
    if (o.autosave) e.autosave = std::make_unique<ed::Autosave>(autosavePath);
    return runWindow(e, o);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "spheremesh-edit: %s\n", ex.what());
    return 1;
  }
}
