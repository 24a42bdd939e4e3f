// PLY sphere-meshes (Turk's polygon file format, as read by MeshLab and most mesh tools): one
// vertex per sphere with a radius property, faces of 3 indices for triangles and of 2 for
// segments, optionally a separate edge element. ASCII, binary little and big endian on read.

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io_common.h"
#include "spheremesh/error.h"
#include "spheremesh/sphere_mesh_io.h"
#include "spheremesh/triangle_mesh_io.h"

namespace spheremesh {
namespace {

enum class Encoding { Ascii, LittleEndian, BigEndian };

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct ScalarInfo {
  const char* names[2];
  Scalar type;
  size_t size;
};

constexpr ScalarInfo kScalars[] = {
    {{"char", "int8"}, Scalar::Int8, 1},        {{"uchar", "uint8"}, Scalar::UInt8, 1},
    {{"short", "int16"}, Scalar::Int16, 2},     {{"ushort", "uint16"}, Scalar::UInt16, 2},
    {{"int", "int32"}, Scalar::Int32, 4},       {{"uint", "uint32"}, Scalar::UInt32, 4},
    {{"float", "float32"}, Scalar::Float32, 4}, {{"double", "float64"}, Scalar::Float64, 8},
};

bool isFloat(Scalar s) {
  return s == Scalar::Float32 || s == Scalar::Float64;
}

size_t sizeOf(Scalar s) {
  for (const ScalarInfo& info : kScalars)
    if (info.type == s) return info.size;
  return 0;
}

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;  // of the value, or of the list items
  bool isList = false;
  Scalar countType = Scalar::UInt8;  // of the list length
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  size_t headerLine = 0;
};

// Which property of an element plays which part (-1: none).
struct VertexLayout {
  int x = -1, y = -1, z = -1, radius = -1;
};

class PlyParser {
 public:
  /// @p polygons: read a triangle mesh instead (no radius needed, faces of 3 or more indices,
  /// fanned into triangles).
  PlyParser(std::string_view bytes, const std::string& name, bool polygons = false)
      : bytes_(bytes), name_(name), polygons_(polygons) {}

  /// Parses a triangle mesh (constructed with polygons = true).
  TriangleMesh parseTriangleMesh() {
    SphereMesh soup = parseElements();
    TriangleMesh mesh;
    mesh.positions.reserve(soup.spheres.size());
    for (const Sphere& s : soup.spheres) mesh.positions.push_back(s.center);
    mesh.triangles.reserve(soup.triangles.size());
    for (const Triangle& t : soup.triangles) mesh.triangles.push_back({t.a, t.b, t.c});
    validateOrThrow(mesh, name_);
    return mesh;
  }

  /// Parses a sphere-mesh and validates it.
  SphereMesh parse() {
    SphereMesh mesh = parseElements();
    validateOrThrow(mesh, name_);
    return mesh;
  }

 private:
  // Reads the vertex, face and edge elements into a SphereMesh (with radius 0 and fanned,
  // possibly degenerate triangles in polygon mode); validation is the caller's.
  SphereMesh parseElements() {
    parseHeader();
    const Element* vertex = find("vertex");
    if (!vertex) throw Error(name_ + ": PLY has no vertex element, so no spheres");
    VertexLayout layout;
    for (size_t i = 0; i < vertex->properties.size(); ++i) {
      const Property& p = vertex->properties[i];
      int* slot = p.name == "x"                         ? &layout.x
                  : p.name == "y"                       ? &layout.y
                  : p.name == "z"                       ? &layout.z
                  : p.name == "radius" || p.name == "r" ? &layout.radius
                                                        : nullptr;
      if (!slot) continue;
      if (p.isList)
        throw Error(name_ + ":" + std::to_string(vertex->headerLine) + ": vertex property " +
                    p.name + " is a list, expected a number");
      if (*slot < 0) *slot = static_cast<int>(i);
    }
    for (auto [slot, axis] : {std::pair{layout.x, "x"}, {layout.y, "y"}, {layout.z, "z"}})
      if (slot < 0)
        throw Error(name_ + ":" + std::to_string(vertex->headerLine) +
                    ": PLY vertex element has no " + axis + " property");
    if (layout.radius < 0 && !polygons_)
      throw Error(name_ +
                  ": not a sphere-mesh: the PLY vertex element has no \"radius\" (or \"r\")"
                  " property; a triangle mesh goes through the builder instead");
    numSpheres_ = vertex->count;
    if (numSpheres_ > UINT32_MAX)
      throw Error(name_ + ": " + std::to_string(numSpheres_) + " vertices, at most 2^32-1 allowed");

    SphereMesh mesh;
    std::vector<double> row;
    for (const Element& e : elements_) {
      rowStart_ = pos_;
      checkCountFits(e);
      const bool isVertex = &e == vertex;
      const bool isFace = e.name == "face";
      const bool isEdge = e.name == "edge";
      int faceList = -1, v1 = -1, v2 = -1;
      if (isFace) faceList = faceListProperty(e);
      if (isEdge) edgeProperties(e, v1, v2);
      // No more than the bytes left could hold (+1: the last ASCII line may lack its newline).
      if (isVertex) mesh.spheres.reserve(std::min<uint64_t>(e.count, maxRows(e)));
      // No properties: nothing to read, however many rows are claimed.
      if (e.properties.empty()) continue;
      for (uint64_t r = 0; r < e.count; ++r) {
        rowStart_ = pos_;
        readRow(e, r, row, faceList);
        if (isVertex) {
          mesh.spheres.push_back(makeSphere(row, layout, r));
        } else if (isFace) {
          addFace(mesh, r);
        } else if (isEdge) {
          uint32_t a = toIndex(row[v1], "edge", r), b = toIndex(row[v2], "edge", r);
          mesh.segments.push_back({a, b});
        }
      }
    }
    if (encoding_ == Encoding::Ascii) {
      std::string_view line;
      if (lines_.nextNonBlank(line))
        failAt("unexpected " + io::quote(io::trim(line)) + " after the last PLY element");
    }
    return mesh;
  }

  // ---- header ---------------------------------------------------------------------------

  void parseHeader() {
    if (bytes_.empty()) throw Error(name_ + ": empty file, expected a PLY header");
    io::LineReader header(bytes_);
    std::string_view line;
    header.next(line);
    if (io::trim(line) != "ply")
      throw Error(name_ + ":1: expected \"ply\", got " + io::quote(line) + " (not a PLY file)");
    bool haveFormat = false, ended = false;
    std::string_view t[6];
    while (header.next(line)) {
      const size_t lineNo = header.lineNumber();
      auto fail = [&](const std::string& what) {
        throw Error(name_ + ":" + std::to_string(lineNo) + ": " + what);
      };
      size_t n = io::splitTokens(line, t, 6);
      if (n == 0) continue;
      if (t[0] == "comment" || t[0] == "obj_info") continue;
      if (t[0] == "end_header") {
        ended = true;
        break;
      }
      if (t[0] == "format") {
        if (n != 3) fail("expected \"format <ascii|binary_little_endian|binary_big_endian> 1.0\"");
        if (t[1] == "ascii")
          encoding_ = Encoding::Ascii;
        else if (t[1] == "binary_little_endian")
          encoding_ = Encoding::LittleEndian;
        else if (t[1] == "binary_big_endian")
          encoding_ = Encoding::BigEndian;
        else
          fail("unknown PLY format " + io::quote(t[1]));
        if (t[2] != "1.0") fail("unsupported PLY version " + io::quote(t[2]) + ", expected 1.0");
        haveFormat = true;
      } else if (t[0] == "element") {
        uint64_t count = 0;
        if (n != 3 || !io::parseUnsigned(t[2], count))
          fail("expected \"element <name> <count>\", got " + io::quote(line));
        for (const Element& e : elements_)
          if (e.name == t[1]) fail("element " + std::string(t[1]) + " declared twice");
        elements_.push_back({std::string(t[1]), count, {}, lineNo});
      } else if (t[0] == "property") {
        if (elements_.empty()) fail("property before any element");
        Property p;
        if (n >= 2 && t[1] == "list") {
          if (n != 5) fail("expected \"property list <count type> <item type> <name>\"");
          if (!scalarType(t[2], p.countType) || !scalarType(t[3], p.type))
            fail("unknown PLY type in " + io::quote(line));
          if (isFloat(p.countType)) fail("a list count must be an integer type");
          p.isList = true;
          p.name = t[4];
        } else {
          if (n != 3) fail("expected \"property <type> <name>\", got " + io::quote(line));
          if (!scalarType(t[1], p.type)) fail("unknown PLY type " + io::quote(t[1]));
          p.name = t[2];
        }
        elements_.back().properties.push_back(std::move(p));
      } else {
        fail("unexpected PLY header line " + io::quote(line));
      }
    }
    if (!ended) throw Error(name_ + ": PLY header has no end_header line (truncated file?)");
    if (!haveFormat) throw Error(name_ + ": PLY header has no format line");
    pos_ = header.offset();
    lines_ = io::LineReader(bytes_, pos_);
    // Body lines are numbered on from the header's.
    lines_.restore({pos_, header.lineNumber()});
  }

  static bool scalarType(std::string_view word, Scalar& out) {
    for (const ScalarInfo& info : kScalars)
      if (word == info.names[0] || word == info.names[1]) {
        out = info.type;
        return true;
      }
    return false;
  }

  const Element* find(const char* name) const {
    for (const Element& e : elements_)
      if (e.name == name) return &e;
    return nullptr;
  }

  int faceListProperty(const Element& e) const {
    int only = -1, lists = 0;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (!p.isList) continue;
      if (p.name == "vertex_indices" || p.name == "vertex_index") return static_cast<int>(i);
      only = static_cast<int>(i);
      ++lists;
    }
    if (lists == 1) return only;
    throw Error(name_ + ":" + std::to_string(e.headerLine) +
                ": face element has no \"vertex_indices\" list property");
  }

  void edgeProperties(const Element& e, int& v1, int& v2) const {
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (p.isList) continue;
      if (p.name == "vertex1" && v1 < 0) v1 = static_cast<int>(i);
      if (p.name == "vertex2" && v2 < 0) v2 = static_cast<int>(i);
    }
    if (v1 < 0 || v2 < 0)
      throw Error(name_ + ":" + std::to_string(e.headerLine) +
                  ": edge element needs \"vertex1\" and \"vertex2\" properties");
  }

  // The fewest bytes a row of @p e can take.
  uint64_t minRowBytes(const Element& e) const {
    uint64_t minRow = 0;
    for (const Property& p : e.properties)
      // ASCII: a token of at least one character and a separator per value.
      minRow += encoding_ == Encoding::Ascii ? 2 : sizeOf(p.isList ? p.countType : p.type);
    return minRow;
  }

  uint64_t bytesLeft() const {
    return bytes_.size() - (encoding_ == Encoding::Ascii ? lines_.offset() : pos_);
  }

  uint64_t maxRows(const Element& e) const {
    const uint64_t minRow = minRowBytes(e);
    return minRow ? (bytesLeft() + 1) / minRow : 0;
  }

  // Refuses a row count that the bytes left cannot hold, before anything is reserved for it.
  void checkCountFits(const Element& e) const {
    if (e.properties.empty()) return;
    const uint64_t minRow = minRowBytes(e);
    const uint64_t left = bytesLeft();
    // A body cut short by a few rows is better told by the row that is missing (byte offset or
    // line); a count beyond twice what is left is a lie about the file, told here.
    if (e.count > (2 * left + 64) / minRow)
      throw Error(where() + "element " + e.name + " claims " + std::to_string(e.count) +
                  " rows of at least " + std::to_string(minRow) + " bytes, but only " +
                  std::to_string(left) + " bytes remain");
  }

  // ---- rows -----------------------------------------------------------------------------

  // Reads one row into @p row: every scalar property's value; a list's items go to face_ when
  // it is the face list (@p faceList), and are skipped otherwise.
  void readRow(const Element& e, uint64_t r, std::vector<double>& row, int faceList) {
    row.assign(e.properties.size(), 0.0);
    faceCount_ = 0;
    if (encoding_ == Encoding::Ascii) return readAsciiRow(e, r, row, faceList);
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (!p.isList) {
        row[i] = readBinary(p.type, e, r, p);
        continue;
      }
      const double count = readBinary(p.countType, e, r, p);
      if (count < 0) failAt(e.name + " " + std::to_string(r) + ": negative list length");
      const uint64_t items = static_cast<uint64_t>(count);
      if (static_cast<int>(i) == faceList) {
        checkFaceSize(r, items);
        if (items * sizeOf(p.type) > bytes_.size() - pos_) truncated(e, r, p);
        faceCount_ = items;
        face_.resize(items);
        for (uint64_t k = 0; k < items; ++k) face_[k] = readBinary(p.type, e, r, p);
      } else {
        const uint64_t bytes = items * sizeOf(p.type);
        if (bytes > bytes_.size() - pos_) truncated(e, r, p);
        pos_ += bytes;
      }
    }
  }

  void readAsciiRow(const Element& e, uint64_t r, std::vector<double>& row, int faceList) {
    std::string_view line;
    if (!lines_.nextNonBlank(line))
      throw Error(name_ + ":" + std::to_string(lines_.lineNumber() + 1) +
                  ": unexpected end of file, expected " + e.name + " " + std::to_string(r) +
                  " of " + std::to_string(e.count));
    // A line holds at most one token per two bytes, which bounds the token list.
    tokens_.resize(line.size() / 2 + 1);
    const size_t n = io::splitTokens(line, tokens_.data(), tokens_.size());
    const std::string_view* t = tokens_.data();
    size_t k = 0;
    auto next = [&](const Property& p, Scalar type) {
      if (k >= n)
        failAt(e.name + " " + std::to_string(r) + ": too few values, property " + p.name +
               " is missing");
      double v = 0;
      if (!io::parseDouble(t[k], v))
        failAt(e.name + " " + std::to_string(r) + ": bad number " + io::quote(t[k]) + " for " +
               p.name);
      if (!isFloat(type) && std::isfinite(v) && v != std::floor(v))
        failAt(e.name + " " + std::to_string(r) + ": " + p.name + " " + io::quote(t[k]) +
               " is not an integer");
      ++k;
      return v;
    };
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (!p.isList) {
        row[i] = next(p, p.type);
        continue;
      }
      const double count = next(p, p.countType);
      if (!(count >= 0) || count > double(n))
        failAt(e.name + " " + std::to_string(r) + ": bad list length " + io::quote(t[k - 1]));
      const size_t items = static_cast<size_t>(count);
      if (static_cast<int>(i) == faceList) {
        checkFaceSize(r, items);
        faceCount_ = items;
        face_.resize(items);
        for (size_t j = 0; j < items; ++j) face_[j] = next(p, p.type);
      } else {
        for (size_t j = 0; j < items; ++j) next(p, p.type);
      }
    }
    if (n != k)
      failAt(e.name + " " + std::to_string(r) + ": expected " + std::to_string(k) +
             " values, got " + std::to_string(n));
  }

  double readBinary(Scalar type, const Element& e, uint64_t r, const Property& p) {
    const size_t size = sizeOf(type);
    if (size > bytes_.size() - pos_) truncated(e, r, p);
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, size);
    pos_ += size;
    const bool swap =
        (encoding_ == Encoding::BigEndian) != (std::endian::native == std::endian::big);
    if (swap)
      for (size_t i = 0; i < size / 2; ++i) std::swap(b[i], b[size - 1 - i]);
    switch (type) {
      case Scalar::Int8:
        return static_cast<int8_t>(b[0]);
      case Scalar::UInt8:
        return b[0];
      case Scalar::Int16:
        return load<int16_t>(b);
      case Scalar::UInt16:
        return load<uint16_t>(b);
      case Scalar::Int32:
        return load<int32_t>(b);
      case Scalar::UInt32:
        return load<uint32_t>(b);
      case Scalar::Float32:
        return load<float>(b);
      case Scalar::Float64:
        return load<double>(b);
    }
    return 0;
  }

  template <class T>
  static T load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }

  [[noreturn]] void truncated(const Element& e, uint64_t r, const Property& p) const {
    throw Error(name_ + ": byte " + std::to_string(pos_) + ": unexpected end of file in " + e.name +
                " " + std::to_string(r) + " of " + std::to_string(e.count) + " (property " +
                p.name + ")");
  }

  // "name:LINE: " for ASCII, "name: byte OFFSET: " (of the row being read) for binary.
  std::string where() const {
    if (encoding_ == Encoding::Ascii)
      return name_ + ":" + std::to_string(lines_.lineNumber()) + ": ";
    return name_ + ": byte " + std::to_string(rowStart_) + ": ";
  }

  [[noreturn]] void failAt(const std::string& what) const { throw Error(where() + what); }

  Sphere makeSphere(const std::vector<double>& row, const VertexLayout& l, uint64_t r) const {
    static const char* const kNames[4] = {"x", "y", "z", "radius"};
    const int slots[4] = {l.x, l.y, l.z, l.radius};
    // A triangle mesh's vertices have no radius (slot -1): they read as points.
    const int used = l.radius < 0 ? 3 : 4;
    for (int k = 0; k < used; ++k)
      if (const char* problem = io::nonFiniteFloatProblem(row[slots[k]]); *problem)
        failAt("vertex " + std::to_string(r) + ": " + kNames[k] + " " + problem);
    const double radius = l.radius < 0 ? 0.0 : row[l.radius];
    if (radius < 0)
      failAt("vertex " + std::to_string(r) + ": negative radius " + std::to_string(radius));
    return Sphere{glm::vec3(float(row[l.x]), float(row[l.y]), float(row[l.z])), float(radius)};
  }

  uint32_t toIndex(double v, const char* what, uint64_t r) const {
    if (!(v >= 0) || v != std::floor(v))
      failAt(std::string(what) + " " + std::to_string(r) + ": bad index " + std::to_string(v));
    if (v >= double(numSpheres_)) {
      // Print through a double: an index read from a float or a huge ASCII number may not fit
      // uint64_t, and converting it would be undefined (a fuzzer finding).
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", v);
      failAt(std::string(what) + " " + std::to_string(r) + ": index " + text + " out of range (" +
             std::to_string(numSpheres_) + " spheres)");
    }
    return static_cast<uint32_t>(v);
  }

  // A sphere-mesh face has 2 (segment) or 3 (triangle) indices; a polygon mesh's at least 3.
  void checkFaceSize(uint64_t r, uint64_t items) const {
    if (polygons_ ? items < 3 : (items != 2 && items != 3))
      failAt("face " + std::to_string(r) +
             (polygons_ ? ": a polygon needs at least 3 indices, got "
                        : ": expected 2 (segment) or 3 (triangle) indices, got ") +
             std::to_string(items));
  }

  void addFace(SphereMesh& mesh, uint64_t r) const {
    if (polygons_) {
      // A fan keeps the polygon's orientation; preparation drops what it makes degenerate.
      const uint32_t first = toIndex(face_[0], "face", r);
      for (size_t k = 1; k + 1 < faceCount_; ++k)
        mesh.triangles.push_back(
            {first, toIndex(face_[k], "face", r), toIndex(face_[k + 1], "face", r)});
      return;
    }
    uint32_t v[3];
    for (size_t k = 0; k < faceCount_; ++k) v[k] = toIndex(face_[k], "face", r);
    if (faceCount_ == 3)
      mesh.triangles.push_back({v[0], v[1], v[2]});
    else
      mesh.segments.push_back({v[0], v[1]});
  }

  std::string_view bytes_;
  const std::string& name_;
  Encoding encoding_ = Encoding::Ascii;
  std::vector<Element> elements_;
  size_t pos_ = 0;       // binary cursor
  size_t rowStart_ = 0;  // binary offset of the row being read, for messages
  io::LineReader lines_{std::string_view()};
  uint64_t numSpheres_ = 0;
  std::vector<std::string_view> tokens_;  // ASCII tokens of the current line
  bool polygons_ = false;
  std::vector<double> face_ = std::vector<double>(3, 0.0);
  size_t faceCount_ = 0;
};

template <class T>
void appendBinary(std::string& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof b);
}

}  // namespace

SphereMesh parseSphereMeshPly(std::string_view bytes, const std::string& name) {
  return PlyParser(bytes, name).parse();
}

TriangleMesh parseTriangleMeshPly(std::string_view bytes, const std::string& name) {
  return PlyParser(bytes, name, /*polygons=*/true).parseTriangleMesh();
}

std::string formatSphereMeshPly(const SphereMesh& mesh, bool binary) {
  validateOrThrow(mesh);
  if (mesh.spheres.size() > size_t(INT32_MAX))
    throw Error("formatSphereMeshPly: too many spheres for PLY int indices");
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment sphere-mesh: vertex = sphere, face of 3 = triangle, face of 2 = segment\n";
  out += "element vertex " + std::to_string(mesh.spheres.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\nproperty float radius\n";
  out += "element face " + std::to_string(mesh.triangles.size() + mesh.segments.size()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  if (binary) {
    out.reserve(out.size() + mesh.spheres.size() * 16 + mesh.triangles.size() * 13 +
                mesh.segments.size() * 9);
    for (const Sphere& s : mesh.spheres) {
      appendBinary(out, s.center.x);
      appendBinary(out, s.center.y);
      appendBinary(out, s.center.z);
      appendBinary(out, s.radius);
    }
    for (const Triangle& t : mesh.triangles) {
      out += char(3);
      for (uint32_t v : {t.a, t.b, t.c}) appendBinary(out, static_cast<int32_t>(v));
    }
    for (const Segment& s : mesh.segments) {
      out += char(2);
      for (uint32_t v : {s.a, s.b}) appendBinary(out, static_cast<int32_t>(v));
    }
    return out;
  }
  for (const Sphere& s : mesh.spheres) {
    io::appendNumber(out, s.center.x);
    out += ' ';
    io::appendNumber(out, s.center.y);
    out += ' ';
    io::appendNumber(out, s.center.z);
    out += ' ';
    io::appendNumber(out, s.radius);
    out += '\n';
  }
  for (const Triangle& t : mesh.triangles)
    out +=
        "3 " + std::to_string(t.a) + ' ' + std::to_string(t.b) + ' ' + std::to_string(t.c) + '\n';
  for (const Segment& s : mesh.segments)
    out += "2 " + std::to_string(s.a) + ' ' + std::to_string(s.b) + '\n';
  return out;
}

}  // namespace spheremesh
