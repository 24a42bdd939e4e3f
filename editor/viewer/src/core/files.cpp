#include "spheremesh/viewer/files.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <sstream>

#include <glm/geometric.hpp>

#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#if SPHEREMESH_VIEWER_HAS_SPHERE_MESH_IO
#include "spheremesh/sphere_mesh_io.h"
#endif
#if SPHEREMESH_VIEWER_HAS_MESH_INPUT
#include "spheremesh/mesh_input.h"
#endif

namespace spheremesh::viewer {

namespace {

// Splits @p text into lines (LF or CRLF), numbered from 1 for messages.
std::vector<std::string_view> splitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

template <typename T>
bool parseNumber(std::string_view w, T& out) {
  if (!w.empty() && w.front() == '+') w.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), out);
  return ec == std::errc() && ptr == w.data() + w.size();
}

[[noreturn]] void fail(const std::string& path, size_t line, const std::string& what) {
  throw Error(path + (line ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

#if !SPHEREMESH_VIEWER_HAS_SPHERE_MESH_IO
// Stand-in for runtime's reader until sphere_mesh_io.cpp lands: the text format only.
SphereMesh parseText(const std::string& path, std::string_view text) {
  std::vector<std::string_view> lines = splitLines(text);
  size_t li = 0;
  auto next = [&]() -> std::vector<std::string_view> {
    while (li < lines.size()) {
      std::vector<std::string_view> w = words(lines[li++]);
      if (!w.empty()) return w;
    }
    fail(path, li, "unexpected end of file");
  };
  std::vector<std::string_view> w = next();
  if (w.size() < 2 || w[0] != "Sphere" || w[1] != "Mesh") fail(path, li, "not a sphere-mesh file");
  w = next();
  if (w[0] == "Duration:") w = next();
  size_t ns = 0, nt = 0, ne = 0;
  if (w.size() != 3 || !parseNumber(w[0], ns) || !parseNumber(w[1], nt) || !parseNumber(w[2], ne))
    fail(path, li, "expected the counts \"Ns Nt Ne\"");
  if (ns + nt + ne > lines.size()) fail(path, li, "counts exceed the lines in the file");
  SphereMesh m;
  for (size_t i = 0; i < ns; ++i) {
    w = next();
    if (!w.empty() && w[0].find_first_not_of('=') == std::string_view::npos) w = next();
    Sphere s;
    if (w.size() != 4 || !parseNumber(w[0], s.center.x) || !parseNumber(w[1], s.center.y) ||
        !parseNumber(w[2], s.center.z) || !parseNumber(w[3], s.radius))
      fail(path, li, "expected 4 numbers \"x y z r\"");
    m.spheres.push_back(s);
  }
  for (size_t i = 0; i < nt; ++i) {
    w = next();
    Triangle t;
    if (w.size() != 3 || !parseNumber(w[0], t.a) || !parseNumber(w[1], t.b) ||
        !parseNumber(w[2], t.c))
      fail(path, li, "expected 3 indices \"i j k\"");
    m.triangles.push_back(t);
  }
  for (size_t i = 0; i < ne; ++i) {
    w = next();
    Segment s;
    if (w.size() != 2 || !parseNumber(w[0], s.a) || !parseNumber(w[1], s.b))
      fail(path, li, "expected 2 indices \"i j\"");
    m.segments.push_back(s);
  }
  validateOrThrow(m, path);
  return m;
}
#endif

#if !SPHEREMESH_VIEWER_HAS_MESH_INPUT
// Pushes the fan of polygon @p idx (already 0-based and range-checked).
void addPolygon(TriangleMesh& mesh, const std::vector<uint32_t>& idx) {
  for (size_t i = 2; i < idx.size(); ++i) mesh.triangles.push_back({idx[0], idx[i - 1], idx[i]});
}

TriangleMesh parseObj(const std::string& path, std::string_view text) {
  TriangleMesh mesh;
  std::vector<std::string_view> lines = splitLines(text);
  for (size_t li = 0; li < lines.size(); ++li) {
    std::vector<std::string_view> w = words(lines[li]);
    if (w.empty()) continue;
    if (w[0] == "v") {
      glm::vec3 p;
      if (w.size() < 4 || !parseNumber(w[1], p.x) || !parseNumber(w[2], p.y) ||
          !parseNumber(w[3], p.z))
        fail(path, li + 1, "expected \"v x y z\"");
      mesh.positions.push_back(p);
    } else if (w[0] == "f") {
      std::vector<uint32_t> idx;
      for (size_t k = 1; k < w.size(); ++k) {
        std::string_view v = w[k].substr(0, w[k].find('/'));
        long long i = 0;
        if (!parseNumber(v, i) || i == 0) fail(path, li + 1, "bad face index");
        long long n = (long long)mesh.positions.size();
        long long zero = i > 0 ? i - 1 : n + i;
        if (zero < 0 || zero >= n) fail(path, li + 1, "face index out of range");
        idx.push_back(uint32_t(zero));
      }
      if (idx.size() < 3) fail(path, li + 1, "face with fewer than 3 vertices");
      addPolygon(mesh, idx);
    }
  }
  return mesh;
}

TriangleMesh parseOff(const std::string& path, std::string_view text) {
  // OFF allows comments and free line breaks: read it as a stream of numbers after the magic.
  std::vector<std::string_view> lines = splitLines(text);
  std::vector<std::pair<std::string_view, size_t>> tokens;
  for (size_t li = 0; li < lines.size(); ++li) {
    std::string_view line = lines[li].substr(0, lines[li].find('#'));
    for (std::string_view w : words(line)) tokens.push_back({w, li + 1});
  }
  size_t at = 0;
  if (tokens.empty() || tokens[0].first.find("OFF") == std::string_view::npos)
    fail(path, 1, "not an OFF file");
  if (tokens[0].first != "OFF")
    fail(path, 1, "only plain OFF is read (not " + std::string(tokens[0].first) + ")");
  ++at;
  auto number = [&](auto& out) {
    if (at >= tokens.size()) fail(path, lines.size(), "unexpected end of file");
    if (!parseNumber(tokens[at].first, out)) fail(path, tokens[at].second, "expected a number");
    return tokens[at++].second;
  };
  size_t nv = 0, nf = 0, ne = 0;
  number(nv);
  number(nf);
  number(ne);
  if (nv > tokens.size() || nf > tokens.size()) fail(path, 2, "counts exceed the file");
  TriangleMesh mesh;
  mesh.positions.resize(nv);
  for (glm::vec3& p : mesh.positions) {
    number(p.x);
    number(p.y);
    number(p.z);
  }
  for (size_t f = 0; f < nf; ++f) {
    size_t k = 0;
    size_t line = number(k);
    std::vector<uint32_t> idx(k);
    for (uint32_t& i : idx) {
      number(i);
      if (i >= nv) fail(path, line, "face index out of range");
    }
    if (k < 3) fail(path, line, "face with fewer than 3 vertices");
    addPolygon(mesh, idx);
    // Optional per-face colour: skip the rest of the face's line.
    while (at < tokens.size() && tokens[at].second == line) ++at;
  }
  return mesh;
}
#endif

// PLY scalar types, by name, with their sizes.
int plyTypeSize(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double readBinary(const char* p, std::string_view type, bool bigEndian) {
  unsigned char b[8];
  int n = plyTypeSize(type);
  std::memcpy(b, p, n);
  if (bigEndian != (std::endian::native == std::endian::big))
    for (int i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
  auto as = [&b]<typename T>(T) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return double(v);
  };
  if (type == "float" || type == "float32") return as(float());
  if (type == "double" || type == "float64") return as(double());
  if (type == "char" || type == "int8") return as(int8_t());
  if (type == "uchar" || type == "uint8") return as(uint8_t());
  if (type == "short" || type == "int16") return as(int16_t());
  if (type == "ushort" || type == "uint16") return as(uint16_t());
  if (type == "int" || type == "int32") return as(int32_t());
  return as(uint32_t());
}

}  // namespace

SphereMesh readSphereMeshFile(const std::string& path) {
#if SPHEREMESH_VIEWER_HAS_SPHERE_MESH_IO
  return readSphereMesh(path);
#else
  return parseText(path, readFile(path));
#endif
}

bool usesBuilderMeshReader() {
#if SPHEREMESH_VIEWER_HAS_MESH_INPUT
  return true;
#else
  return false;
#endif
}

TriangleMesh readTriangleMeshFile(const std::string& path) {
#if SPHEREMESH_VIEWER_HAS_MESH_INPUT
  return readTriangleMesh(path);
#else
  std::string text = readFile(path);
  std::string ext = fileExtension(path);
  TriangleMesh mesh;
  if (ext == "obj")
    mesh = parseObj(path, text);
  else if (ext == "off")
    mesh = parseOff(path, text);
  else
    throw Error(path +
                ": the viewer reads only .obj and .off meshes (the builder's reader, "
                "for .ply and .stl, is not built in)");
  validateOrThrow(mesh, path);
  return mesh;
#endif
}

PointCloud readPointCloudPly(const std::string& path) {
  std::string bytes = readFile(path);
  size_t headerEnd = bytes.find("end_header");
  if (bytes.rfind("ply", 0) != 0 || headerEnd == std::string::npos)
    fail(path, 1, "not a PLY file (no \"ply\" magic or no end_header)");
  size_t dataStart = bytes.find('\n', headerEnd);
  dataStart = dataStart == std::string::npos ? bytes.size() : dataStart + 1;
  struct Property {
    std::string name, type;
    bool list = false;
  };
  struct Element {
    std::string name;
    size_t count = 0;
    std::vector<Property> props;
  };
  std::vector<Element> elements;
  std::string format;
  std::vector<std::string_view> lines = splitLines(std::string_view(bytes).substr(0, headerEnd));
  for (size_t li = 1; li < lines.size(); ++li) {
    std::vector<std::string_view> w = words(lines[li]);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format" && w.size() >= 2) {
      format = w[1];
    } else if (w[0] == "element" && w.size() == 3) {
      Element e{std::string(w[1]), 0, {}};
      if (!parseNumber(w[2], e.count)) fail(path, li + 1, "bad element count");
      elements.push_back(e);
    } else if (w[0] == "property" && !elements.empty()) {
      if (w.size() == 3 && plyTypeSize(w[1]))
        elements.back().props.push_back({std::string(w[2]), std::string(w[1]), false});
      else if (w.size() == 5 && w[1] == "list")
        elements.back().props.push_back({std::string(w[4]), std::string(w[3]), true});
      else
        fail(path, li + 1, "unreadable property line");
    }
  }
  bool ascii = format == "ascii";
  bool big = format == "binary_big_endian";
  if (!ascii && !big && format != "binary_little_endian")
    fail(path, 2, "unknown PLY format \"" + format + "\"");
  PointCloud cloud;
  size_t at = dataStart;
  std::vector<std::string_view> dataLines;
  size_t dataLine = 0;
  if (ascii) dataLines = splitLines(std::string_view(bytes).substr(dataStart));
  for (const Element& e : elements) {
    bool isVertex = e.name == "vertex";
    int ix[6] = {-1, -1, -1, -1, -1, -1};
    const char* names[6] = {"x", "y", "z", "nx", "ny", "nz"};
    size_t stride = 0;
    for (size_t p = 0; p < e.props.size(); ++p) {
      for (int k = 0; k < 6; ++k)
        if (e.props[p].name == names[k]) ix[k] = int(p);
      if (e.props[p].list && !ascii)
        fail(path, 0,
             "element " + e.name +
                 " has a list property: only the vertex element "
                 "may precede it in a binary point cloud");
      stride += plyTypeSize(e.props[p].type);
    }
    if (isVertex && (ix[0] < 0 || ix[1] < 0 || ix[2] < 0))
      fail(path, 0, "vertex element without x, y, z");
    bool hasNormals = isVertex && ix[3] >= 0 && ix[4] >= 0 && ix[5] >= 0;
    if (!ascii && e.count > (bytes.size() - at) / std::max<size_t>(stride, 1))
      fail(path, 0, "file ends inside element " + e.name);
    if (ascii && e.count > dataLines.size() - dataLine)
      fail(path, 0, "file ends inside element " + e.name);
    for (size_t i = 0; i < e.count; ++i) {
      double v[6] = {0, 0, 0, 0, 0, 0};
      if (ascii) {
        std::vector<std::string_view> w = words(dataLines[dataLine++]);
        if (!isVertex) continue;
        if (w.size() < e.props.size()) fail(path, 0, "short vertex line in the data");
        for (int k = 0; k < 6; ++k)
          if (ix[k] >= 0 && !parseNumber(w[ix[k]], v[k])) fail(path, 0, "bad vertex number");
      } else {
        size_t off = at;
        for (size_t p = 0; p < e.props.size(); ++p) {
          for (int k = 0; k < 6; ++k)
            if (int(p) == ix[k]) v[k] = readBinary(bytes.data() + off, e.props[p].type, big);
          off += plyTypeSize(e.props[p].type);
        }
        at += stride;
        if (!isVertex) continue;
      }
      cloud.positions.push_back(glm::vec3(v[0], v[1], v[2]));
      if (hasNormals) {
        glm::vec3 n(v[3], v[4], v[5]);
        float len = glm::length(n);
        cloud.normals.push_back(len > 0 ? n / len : glm::vec3(0.0f));
      }
    }
    if (isVertex) break;
  }
  if (cloud.positions.empty()) fail(path, 0, "no vertices");
  return cloud;
}

}  // namespace spheremesh::viewer
