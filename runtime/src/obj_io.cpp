// Wavefront OBJ triangle meshes (the Advanced Visualizer manual, appendix B1 "Object Files"):
// "v x y z [w]" vertices, "f" faces of vertex references "v", "v/vt", "v//vn" or "v/vt/vn",
// 1-based, negative ones counted back from the last vertex read; polygons fanned. Texture
// coordinates, normals, groups, materials, lines and free-form geometry are read past: the
// builder needs positions and faces only.

#include <algorithm>
#include <charconv>
#include <string>
#include <vector>

#include "io_common.h"
#include "spheremesh/error.h"
#include "spheremesh/triangle_mesh_io.h"
#include "triangle_mesh_io_common.h"

namespace spheremesh {
namespace {

// Statements of the OBJ specification (and common extensions) that carry nothing a triangle
// mesh needs. Anything else made of identifier characters is read past too (vendor extensions),
// but a first word with other bytes means the file is not OBJ text at all.
bool isIdentifier(std::string_view word) {
  return std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// A reference "v[/vt[/vn]]": the vertex part must be an integer (0 is the caller's to refuse,
// with its own message); the texture and normal parts, when present, non-zero integers (they are
// not used, so their range is not checked).
bool parseReference(std::string_view token, int64_t& vertex) {
  auto integer = [](std::string_view s, int64_t& out) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  const size_t slash = token.find('/');
  if (!integer(token.substr(0, slash), vertex)) return false;
  if (slash == std::string_view::npos) return true;
  std::string_view rest = token.substr(slash + 1);
  const size_t slash2 = rest.find('/');
  int64_t unused = 0;
  auto nonZero = [&](std::string_view s) { return integer(s, unused) && unused != 0; };
  const std::string_view texture = rest.substr(0, slash2);
  if (slash2 == std::string_view::npos) return nonZero(texture);  // v/vt
  // v//vn or v/vt/vn
  if (!texture.empty() && !nonZero(texture)) return false;
  return nonZero(rest.substr(slash2 + 1));
}

class ObjParser {
 public:
  ObjParser(std::string_view bytes, const std::string& name) : lines_(bytes), name_(name) {}

  TriangleMesh parse() {
    std::string_view line;
    std::vector<std::string_view> tokens;
    while (nextStatement(line)) {
      // A line holds at most one token per two bytes, which bounds the token list.
      tokens.resize(line.size() / 2 + 1);
      const size_t n = io::splitTokens(line, tokens.data(), tokens.size());
      if (n == 0) continue;
      const std::string_view keyword = tokens[0];
      if (keyword == "v")
        vertex(tokens.data(), n);
      else if (keyword == "f" || keyword == "fo")  // "fo": the old name of "f"
        face(tokens.data(), n);
      else if (!isIdentifier(keyword))
        fail("unexpected " + io::quote(keyword) +
             ", expected an OBJ statement such as \"v\" or "
             "\"f\" (not an OBJ file?)");
    }
    if (mesh_.triangles.empty())
      throw Error(name_ + ": mesh has no faces (" + std::to_string(mesh_.positions.size()) +
                  " vertices, no \"f\" lines)");
    // Positive references may point forward (the specification numbers vertices in file order,
    // not at the time of use), so they are checked once every vertex is known.
    if (maxForward_ > mesh_.positions.size())
      io::failAtLine(name_, maxForwardLine_,
                     "face: vertex index " + std::to_string(maxForward_) + " out of range (" +
                         std::to_string(mesh_.positions.size()) + " vertices in the file)");
    validateOrThrow(mesh_, name_);
    return mesh_;
  }

 private:
  // The next statement: a line without its comment, joined with the following lines while it
  // ends in a backslash (the specification's line continuation). Numbered by its first line.
  bool nextStatement(std::string_view& out) {
    std::string_view line;
    if (!lines_.next(line)) return false;
    statementLine_ = lines_.lineNumber();
    line = stripComment(line);
    if (!continues(line)) {
      out = line;
      return true;
    }
    // Only each new piece is looked at, so a long run of continued lines stays linear.
    joined_.assign(line);
    while (lines_.next(line)) {
      line = stripComment(line);
      const bool more = continues(line);
      joined_ += ' ';
      joined_ += line;
      if (!more) break;
    }
    out = joined_;
    return true;
  }

  // True when @p line ends in a backslash (blanks after it allowed), which is then removed.
  static bool continues(std::string_view& line) {
    size_t end = line.size();
    while (end > 0 && io::isBlank(line[end - 1])) --end;
    if (end == 0 || line[end - 1] != '\\') return false;
    line = line.substr(0, end - 1);
    return true;
  }

  static std::string_view stripComment(std::string_view line) {
    return line.substr(0, line.find('#'));
  }

  [[noreturn]] void fail(const std::string& what) const {
    io::failAtLine(name_, statementLine_, what);
  }

  void vertex(const std::string_view* t, size_t n) {
    // x y z, optionally w (rational curves) or the r g b [a] colours some writers append.
    if (n < 4 || n > 8) fail("expected \"v x y z [w]\", got " + std::to_string(n - 1) + " numbers");
    const size_t index = mesh_.positions.size();
    if (index >= size_t(UINT32_MAX)) fail("too many vertices (at most 2^32-1)");
    glm::vec3 p;
    static const char* const kAxes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
      if (std::string problem = io::parseCoordinate(t[1 + a], kAxes[a], p[a]); !problem.empty())
        fail("vertex " + std::to_string(index + 1) + ": " + problem);
    double unused = 0;
    for (size_t k = 4; k < n; ++k)
      if (!io::parseDouble(t[k], unused))
        fail("vertex " + std::to_string(index + 1) + ": bad number " + io::quote(t[k]));
    mesh_.positions.push_back(p);
  }

  void face(const std::string_view* t, size_t n) {
    if (n < 4) fail("a face needs at least 3 vertices, got " + std::to_string(n - 1));
    corners_.resize(n - 1);
    const int64_t defined = static_cast<int64_t>(mesh_.positions.size());
    for (size_t k = 1; k < n; ++k) {
      int64_t ref = 0;
      if (!parseReference(t[k], ref))
        fail("bad face vertex " + io::quote(t[k]) +
             ", expected an index as in \"7\", \"7/1\", \"7//3\" or \"7/1/3\"");
      if (ref == 0) fail("face: vertex index 0 (OBJ indices start at 1; negative ones count back)");
      if (ref < 0) {
        // Relative: -1 is the last vertex read so far.
        if (ref < -defined)
          fail("face: relative vertex index " + std::to_string(ref) + " out of range (" +
               std::to_string(defined) + " vertices so far)");
        corners_[k - 1] = static_cast<uint32_t>(defined + ref);
      } else {
        if (ref > int64_t(UINT32_MAX))
          fail("face: vertex index " + std::to_string(ref) + " out of range");
        if (uint64_t(ref) > maxForward_) {
          maxForward_ = uint64_t(ref);
          maxForwardLine_ = statementLine_;
        }
        corners_[k - 1] = static_cast<uint32_t>(ref - 1);
      }
    }
    // A fan keeps the polygon's orientation; preparation drops what it makes degenerate.
    for (size_t k = 1; k + 1 < corners_.size(); ++k)
      mesh_.triangles.push_back({corners_[0], corners_[k], corners_[k + 1]});
  }

  io::LineReader lines_;
  const std::string& name_;
  TriangleMesh mesh_;
  std::string joined_;
  size_t statementLine_ = 0;
  std::vector<uint32_t> corners_;
  uint64_t maxForward_ = 0;
  size_t maxForwardLine_ = 0;
};

}  // namespace

TriangleMesh parseTriangleMeshObj(std::string_view bytes, const std::string& name) {
  if (bytes.find_first_not_of(" \t\r\n\v\f") == std::string_view::npos)
    throw Error(name + ": empty file, expected OBJ \"v\" and \"f\" lines");
  return ObjParser(bytes, name).parse();
}

}  // namespace spheremesh
