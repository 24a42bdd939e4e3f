// Editing scripts (format in script.h): parsed whole first, so a typo on line 40 is reported
// before line 1 changes anything, then run line by line.
#include "spheremesh/editor/script.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "spheremesh/editor/figures.h"
#include "spheremesh/file_util.h"
#include "spheremesh/sphere_mesh_io.h"

namespace spheremesh::editor {
namespace {

std::optional<double> toNumber(const std::string& word) {
  double v = 0.0;
  const char* end = word.data() + word.size();
  auto [ptr, ec] = std::from_chars(word.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<uint32_t> toIndex(const std::string& word) {
  uint32_t v = 0;
  const char* end = word.data() + word.size();
  auto [ptr, ec] = std::from_chars(word.data(), end, v);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

[[noreturn]] void fail(const Script& script, const ScriptCommand& c, const std::string& what) {
  throw Error(script.name + ":" + std::to_string(c.line) + ": " + what);
}

const char* kVerbs =
    "select, select+, move, moveto, radius, collapse, duplicate, triangle, delete, connect, "
    "disconnect, auto, undo, redo, load, save, print, assess, expect";

// Checks the arguments of @p c; throws with the line on the first problem.
void check(const Script& s, const ScriptCommand& c) {
  const std::string& v = c.verb;
  const size_t n = c.args.size();
  auto numbers = [&](size_t from) {
    for (size_t k = from; k < n; ++k)
      if (!toNumber(c.args[k])) fail(s, c, v + ": '" + c.args[k] + "' is not a number");
  };
  auto count = [&](std::initializer_list<size_t> allowed, const char* form) {
    for (size_t a : allowed)
      if (a == n) return;
    fail(s, c,
         v + " expects " + form + ", got " + std::to_string(n) + " argument" + (n == 1 ? "" : "s"));
  };
  if (v == "select" || v == "select+") {
    if (n == 0) fail(s, c, v + " expects sphere indices (or none, all)");
    if (v == "select" && n == 1 && (c.args[0] == "none" || c.args[0] == "all")) return;
    for (const std::string& w : c.args)
      if (!toIndex(w)) fail(s, c, v + ": '" + w + "' is not a sphere index");
  } else if (v == "move" || v == "moveto") {
    count({3}, "3 numbers (X Y Z)");
    numbers(0);
  } else if (v == "radius") {
    count({1}, "one of R, *F, +D, -D");
    const std::string& w = c.args[0];
    const bool relative = !w.empty() && (w[0] == '*' || w[0] == '+' || w[0] == '-');
    if (!toNumber(relative ? w.substr(1) : w))
      fail(s, c, "radius: '" + w + "' is not R, *F, +D or -D");
  } else if (v == "duplicate" || v == "triangle") {
    count({0, 3}, "no offset or 3 numbers (DX DY DZ)");
    numbers(0);
  } else if (v == "collapse" || v == "delete" || v == "connect" || v == "disconnect" ||
             v == "print") {
    count({0}, "no arguments");
  } else if (v == "auto") {
    count({1}, "a count N");
    if (!toIndex(c.args[0])) fail(s, c, "auto: '" + c.args[0] + "' is not a count");
  } else if (v == "undo" || v == "redo") {
    count({0, 1}, "an optional count N");
    if (n == 1 && !toIndex(c.args[0])) fail(s, c, v + ": '" + c.args[0] + "' is not a count");
  } else if (v == "save" || v == "load") {
    count({1}, "a PATH");
  } else if (v == "assess") {
    count({0, 1}, "an optional sample count");
    if (n == 1 && !(toIndex(c.args[0]) && *toIndex(c.args[0]) > 0))
      fail(s, c, "assess: '" + c.args[0] + "' is not a sample count");
  } else if (v == "expect") {
    if (n == 0 || n % 2) fail(s, c, "expect takes KEY VALUE pairs");
    for (size_t k = 0; k < n; k += 2) {
      const std::string& key = c.args[k];
      if (key != "spheres" && key != "segments" && key != "triangles" && key != "selected" &&
          key != "a2b" && key != "b2a")
        fail(
            s, c,
            "expect: unknown key '" + key + "' (spheres, segments, triangles, selected, a2b, b2a)");
      if (!toNumber(c.args[k + 1])) fail(s, c, "expect: '" + c.args[k + 1] + "' is not a number");
    }
  } else {
    fail(s, c, "unknown operation '" + v + "' (one of: " + kVerbs + ")");
  }
}

glm::vec3 vec(const ScriptCommand& c, size_t from = 0) {
  if (c.args.size() < from + 3) return glm::vec3(0.0f);
  return glm::vec3(float(*toNumber(c.args[from])), float(*toNumber(c.args[from + 1])),
                   float(*toNumber(c.args[from + 2])));
}

std::string countsLine(const Document& doc) {
  const Counts k = countElements(doc.mesh());
  std::ostringstream o;
  o << k.spheres << " spheres, " << k.segments << " segments, " << k.triangles << " triangles";
  if (!doc.selection().empty()) {
    o << "; selected";
    for (uint32_t i : doc.selection()) o << ' ' << i;
  }
  return o.str();
}

}  // namespace

Script parseScript(std::string_view text, const std::string& name) {
  Script script;
  script.name = name;
  int line = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (const size_t hash = raw.find('#'); hash != std::string_view::npos)
      raw = raw.substr(0, hash);
    std::istringstream words{std::string(raw)};
    ScriptCommand c;
    c.line = line;
    if (!(words >> c.verb)) {
      if (end == text.size()) break;
      continue;
    }
    for (std::string w; words >> w;) c.args.push_back(w);
    check(script, c);
    script.commands.push_back(std::move(c));
    if (end == text.size()) break;
  }
  return script;
}

Script readScript(const std::string& path) {
  return parseScript(readFile(path), path);
}

void runScript(Document& doc, const Script& script, const ScriptSettings& settings) {
  std::optional<Figures> figures;  // of the current revision, when measured
  auto assessNow = [&](const ScriptCommand& c, size_t samples) -> const Figures& {
    if (!doc.target()) fail(script, c, c.verb + " needs a target mesh (--mesh)");
    if (!figures || figures->revision != doc.revision() || samples != settings.assessSamples)
      figures = measure(*doc.target(), doc.mesh(), samples, false, doc.revision());
    if (!figures->error.empty()) fail(script, c, c.verb + ": " + figures->error);
    return *figures;
  };
  for (const ScriptCommand& c : script.commands) {
    const std::string& v = c.verb;
    if (settings.echo && settings.out) {
      *settings.out << script.name << ':' << c.line << ": " << v;
      for (const std::string& a : c.args) *settings.out << ' ' << a;
      *settings.out << '\n';
    }
    try {
      if (v == "select" || v == "select+") {
        if (c.args[0] == "none" && v == "select") {
          doc.clearSelection();
        } else if (c.args[0] == "all" && v == "select") {
          doc.selectAll();
        } else {
          std::vector<uint32_t> ids;
          for (const std::string& w : c.args) ids.push_back(*toIndex(w));
          doc.select(ids, v == "select+");
        }
      } else if (v == "move") {
        doc.translate(vec(c));
      } else if (v == "moveto") {
        doc.moveTo(vec(c));
      } else if (v == "radius") {
        const std::string& w = c.args[0];
        if (w[0] == '*')
          doc.scaleRadius(float(*toNumber(w.substr(1))));
        else if (w[0] == '+')
          doc.addRadius(float(*toNumber(w.substr(1))));
        else if (w[0] == '-')
          doc.addRadius(-float(*toNumber(w.substr(1))));
        else
          doc.setRadius(float(*toNumber(w)));
      } else if (v == "collapse") {
        doc.collapse();
      } else if (v == "duplicate") {
        doc.duplicate(vec(c));
      } else if (v == "triangle") {
        doc.addTriangle(vec(c));
      } else if (v == "delete") {
        doc.deleteSelected();
      } else if (v == "connect") {
        doc.connect();
      } else if (v == "disconnect") {
        doc.disconnect();
      } else if (v == "auto") {
        doc.autoCollapse(*toIndex(c.args[0]));
      } else if (v == "undo" || v == "redo") {
        const uint32_t times = c.args.empty() ? 1 : *toIndex(c.args[0]);
        for (uint32_t k = 0; k < times; ++k)
          if (!(v == "undo" ? doc.undo() : doc.redo()))
            fail(script, c, "nothing to " + v + (k ? " after " + std::to_string(k) : ""));
      } else if (v == "load") {
        // One undo step, as the window's File > Open; the selection is cleared.
        doc.replaceMesh(readSphereMesh(c.args[0]), "load " + c.args[0]);
        if (settings.out) *settings.out << "loaded " << c.args[0] << '\n';
      } else if (v == "save") {
        doc.save(c.args[0]);
        if (settings.out) *settings.out << "saved " << c.args[0] << '\n';
      } else if (v == "print") {
        if (settings.out) *settings.out << countsLine(doc) << '\n';
      } else if (v == "assess") {
        const size_t samples = c.args.empty() ? settings.assessSamples : *toIndex(c.args[0]);
        const Figures& f = assessNow(c, samples);
        if (settings.out) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "A->B %.3f%%  B->A %.3f%%  (%zu samples, %.0f ms)",
                        double(f.a2b), double(f.b2a), samples, f.milliseconds);
          *settings.out << countsLine(doc) << "; " << buf << '\n';
        }
      } else if (v == "expect") {
        const Counts k = countElements(doc.mesh());
        for (size_t a = 0; a < c.args.size(); a += 2) {
          const std::string& key = c.args[a];
          const double want = *toNumber(c.args[a + 1]);
          if (key == "a2b" || key == "b2a") {
            const Figures& f = assessNow(c, settings.assessSamples);
            const double got = key == "a2b" ? f.a2b : f.b2a;
            if (!(got <= want))
              fail(script, c,
                   "expected " + key + " <= " + c.args[a + 1] + "%, got " + std::to_string(got) +
                       "%");
            continue;
          }
          const size_t got = key == "spheres"     ? k.spheres
                             : key == "segments"  ? k.segments
                             : key == "triangles" ? k.triangles
                                                  : doc.selection().size();
          if (double(got) != want)
            fail(script, c,
                 "expected " + key + " " + c.args[a + 1] + ", got " + std::to_string(got));
        }
      }
    } catch (const EditError& e) {
      fail(script, c, e.what());
    } catch (const Error& e) {
      const std::string what = e.what();
      // Errors already carrying this script's position pass through unchanged.
      if (what.rfind(script.name + ":", 0) == 0) throw;
      fail(script, c, what);
    }
  }
}

}  // namespace spheremesh::editor
