// libFuzzer target: the editor's script format (editor/editor/include/spheremesh/editor/script.h).
// Any text must parse or throw spheremesh::Error; a script that parses is run on a small document
// (a built-like sphere-mesh with a target mesh), where each line must apply or throw
// spheremesh::Error, leave a valid canonical sphere-mesh, and leave undo able to restore the
// starting state bit for bit. Lines that would touch files (save, load) or cost unbounded time
// (assess with a huge count, auto N with a huge N) are dropped before running, not rejected: the
// parser still sees them.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "spheremesh/editor/document.h"
#include "spheremesh/editor/fit.h"
#include "spheremesh/editor/script.h"
#include "spheremesh/error.h"
#include "spheremesh/sphere_mesh.h"
#include "spheremesh/sphere_mesh_io.h"
#include "spheremesh/triangle_mesh.h"

namespace {

using namespace spheremesh;

// A box of 12 triangles as the target, and a sphere-mesh of six spheres over it.
std::shared_ptr<const editor::FitTarget> target() {
  static const std::shared_ptr<const editor::FitTarget> t = [] {
    TriangleMesh box;
    for (int i = 0; i < 8; ++i)
      box.positions.push_back({i & 1 ? 1.0f : -1.0f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.3f : -0.3f});
    box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return std::make_shared<const editor::FitTarget>(box);
  }();
  return t;
}

SphereMesh start() {
  SphereMesh m;
  m.spheres = {{{-0.7f, -0.2f, 0}, 0.3f}, {{0, -0.2f, 0}, 0.3f}, {{0.7f, -0.2f, 0}, 0.3f},
               {{-0.7f, 0.2f, 0}, 0.3f},  {{0, 0.2f, 0}, 0.3f},  {{0.7f, 0.2f, 0}, 0.25f}};
  m.triangles = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}};
  m.segments = {{2, 5}};
  return m;
}

// Bit-for-bit equality: the text format round-trips every float exactly (test_io_text.cpp).
bool sameBits(const SphereMesh& a, const SphereMesh& b) {
  return formatSphereMeshText(a) == formatSphereMeshText(b);
}

// False for a line to drop before running (see the file comment).
bool runnable(const editor::ScriptCommand& c) {
  if (c.verb == "save" || c.verb == "load") return false;
  if (c.verb == "assess" || c.verb == "expect") return false;  // sampling: seconds a line
  if (c.verb == "auto" && !c.args.empty() && std::atof(c.args[0].c_str()) > 8) return false;
  if ((c.verb == "undo" || c.verb == "redo") && !c.args.empty() &&
      std::atof(c.args[0].c_str()) > 64)
    return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;  // a script is a few dozen lines; long inputs only cost time
  editor::Script script;
  try {
    script =
        editor::parseScript(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const Error&) {
    return 0;
  }
  editor::Script run{script.name, {}};
  for (const editor::ScriptCommand& c : script.commands)
    if (runnable(c) && run.commands.size() < 48) run.commands.push_back(c);

  const SphereMesh initial = canonicalize(start());
  editor::Document doc(initial);
  doc.setTarget(target());
  for (const editor::ScriptCommand& c : run.commands) {
    editor::Script one{run.name, {c}};
    try {
      editor::runScript(doc, one);
    } catch (const Error&) {
    }
    if (auto issue = validate(doc.mesh())) {
      std::fprintf(stderr, "line %d (%s) left an invalid mesh: %s\n", c.line, c.verb.c_str(),
                   issue->message.c_str());
      std::abort();
    }
    if (!sameBits(doc.mesh(), canonicalize(doc.mesh()))) {
      std::fprintf(stderr, "line %d (%s) left a mesh that is not canonical\n", c.line,
                   c.verb.c_str());
      std::abort();
    }
  }
  while (doc.undo()) {
  }
  if (!sameBits(doc.mesh(), initial)) {
    std::fprintf(stderr, "undoing every step did not restore the starting mesh\n");
    std::abort();
  }
  return 0;
}
