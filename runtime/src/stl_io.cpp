// STL triangle meshes (3D Systems' StereoLithography Interface Specification, 1989): binary, an
// 80-byte header, a little-endian uint32 triangle count and 50 bytes a triangle (normal, three
// corners as float32, a uint16 attribute), or ASCII, "solid name", then facets "facet normal
// nx ny nz / outer loop / vertex x y z (x3) / endloop / endfacet", then "endsolid name".
//
// Binary files may begin with "solid" too (many exporters write it into the header), so a file
// whose size is exactly what its count says is binary whatever its first bytes; otherwise one
// starting with "solid" is ASCII. STL repeats each corner; exactly equal corners are welded
// into shared vertices, since the builder needs connectivity.

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "io_common.h"
#include "spheremesh/error.h"
#include "spheremesh/triangle_mesh_io.h"
#include "triangle_mesh_io_common.h"

namespace spheremesh {
namespace {

constexpr uint64_t kHeaderBytes = 80, kCountBytes = 4, kTriangleBytes = 50;

uint32_t loadLittle32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}

float loadFloat(const char* p) {
  const uint32_t bits = loadLittle32(p);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// The size a binary STL with the count its header gives must have, or 0 when too short to
// hold a count.
uint64_t binarySizeFromCount(std::string_view bytes) {
  if (bytes.size() < kHeaderBytes + kCountBytes) return 0;
  return kHeaderBytes + kCountBytes + kTriangleBytes * loadLittle32(bytes.data() + kHeaderBytes);
}

TriangleMesh parseBinary(std::string_view bytes, const std::string& name) {
  if (bytes.size() < kHeaderBytes + kCountBytes)
    throw Error(name + ": binary STL of " + std::to_string(bytes.size()) +
                " bytes is shorter than its 84-byte header and count (truncated?)");
  const uint32_t count = loadLittle32(bytes.data() + kHeaderBytes);
  const uint64_t expected = kHeaderBytes + kCountBytes + kTriangleBytes * uint64_t(count);
  if (expected != bytes.size())
    throw Error(name + ": binary STL header says " + std::to_string(count) +
                " triangles, which take " + std::to_string(expected) + " bytes, but the file has " +
                std::to_string(bytes.size()) +
                (expected > bytes.size() ? " (truncated?)" : " (trailing bytes?)"));
  if (count == 0) throw Error(name + ": mesh has no faces (binary STL with 0 triangles)");
  std::vector<glm::vec3> corners;
  corners.reserve(size_t(count) * 3);
  static const char* const kAxes[3] = {"x", "y", "z"};
  for (uint32_t t = 0; t < count; ++t) {
    const uint64_t at = kHeaderBytes + kCountBytes + kTriangleBytes * uint64_t(t);
    // The stored normal (12 bytes) is not needed: the winding gives the orientation.
    const char* p = bytes.data() + at + 12;
    for (int k = 0; k < 3; ++k) {
      glm::vec3 c;
      for (int a = 0; a < 3; ++a) {
        c[a] = loadFloat(p + 12 * k + 4 * a);
        if (const char* problem = io::nonFiniteFloatProblem(c[a]); *problem)
          io::failAtByte(name, at,
                         "triangle " + std::to_string(t) + ": corner " + std::to_string(k) + ": " +
                             kAxes[a] + " " + problem);
      }
      corners.push_back(c);
    }
  }
  TriangleMesh mesh = io::weldExactCorners(std::move(corners));
  validateOrThrow(mesh, name);
  return mesh;
}

// Tokens of ASCII STL, which is free-form: keywords and numbers may be spread over lines as a
// writer likes, so tokens are read one by one and carry their line for messages.
class AsciiParser {
 public:
  AsciiParser(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  TriangleMesh parse() {
    std::vector<glm::vec3> corners;
    expectWord("solid");
    skipRestOfLine();  // the solid's name, if any
    static const char* const kAxes[3] = {"x", "y", "z"};
    uint64_t facet = 0;
    while (true) {
      std::string_view word = next();
      if (word.empty()) endOfFile("\"facet\" or \"endsolid\"");
      if (word == "endsolid") {
        skipRestOfLine();  // its name
        // Some files hold several solids one after the other; they make one mesh here.
        word = next();
        if (word.empty()) break;
        if (word != "solid")
          fail("expected \"solid\" or the end of the file after \"endsolid\", got " +
               io::quote(word));
        skipRestOfLine();
        continue;
      }
      if (word != "facet") fail("expected \"facet\" or \"endsolid\", got " + io::quote(word));
      expectWord("normal");
      // The normal is not used (the winding gives the orientation), and writers put NaN there
      // for degenerate facets, so it need only be three numbers.
      for (int a = 0; a < 3; ++a) {
        std::string_view token = nextOrEnd("a normal component");
        double unused = 0;
        if (!io::parseDouble(token, unused))
          fail("facet " + std::to_string(facet) + ": bad normal component " + io::quote(token));
      }
      expectWord("outer");
      expectWord("loop");
      for (int k = 0; k < 3; ++k) {
        expectWord("vertex");
        glm::vec3 c;
        for (int a = 0; a < 3; ++a) {
          std::string_view token = nextOrEnd("a vertex coordinate");
          if (std::string problem = io::parseCoordinate(token, kAxes[a], c[a]); !problem.empty())
            fail("facet " + std::to_string(facet) + ": vertex " + std::to_string(k) + ": " +
                 problem);
        }
        corners.push_back(c);
      }
      expectWord("endloop");
      expectWord("endfacet");
      ++facet;
    }
    if (corners.empty()) throw Error(name_ + ": mesh has no faces (ASCII STL with no facets)");
    if (corners.size() / 3 > size_t(UINT32_MAX) / 3)
      throw Error(name_ + ": too many facets (at most 2^32/3)");
    TriangleMesh mesh = io::weldExactCorners(std::move(corners));
    validateOrThrow(mesh, name_);
    return mesh;
  }

 private:
  // The next token, or "" at the end.
  std::string_view next() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (!io::isBlank(c)) {
        break;
      }
      ++pos_;
    }
    tokenLine_ = line_;
    const size_t start = pos_;
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && !io::isBlank(bytes_[pos_])) ++pos_;
    return bytes_.substr(start, pos_ - start);
  }

  std::string_view nextOrEnd(const char* expected) {
    std::string_view token = next();
    if (token.empty()) endOfFile(expected);
    return token;
  }

  void expectWord(std::string_view word) {
    std::string_view token = next();
    if (token.empty()) endOfFile(("\"" + std::string(word) + "\"").c_str());
    if (token != word) fail("expected \"" + std::string(word) + "\", got " + io::quote(token));
  }

  void skipRestOfLine() {
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
  }

  [[noreturn]] void fail(const std::string& what) const { io::failAtLine(name_, tokenLine_, what); }

  [[noreturn]] void endOfFile(const char* expected) const {
    io::failAtLine(
        name_, line_,
        std::string("unexpected end of file, expected ") + expected + " (truncated ASCII STL?)");
  }

  std::string_view bytes_;
  const std::string& name_;
  size_t pos_ = 0;
  size_t line_ = 1;       // of the cursor
  size_t tokenLine_ = 1;  // of the last token read
};

bool startsWithSolid(std::string_view bytes) {
  const size_t start = bytes.find_first_not_of(" \t\r\n\v\f");
  return start != std::string_view::npos && bytes.substr(start, 5) == "solid" &&
         (start + 5 == bytes.size() || io::isBlank(bytes[start + 5]) || bytes[start + 5] == '\n');
}

}  // namespace

TriangleMesh parseTriangleMeshStl(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw Error(name + ": empty file, expected an ASCII or binary STL");
  if (!startsWithSolid(bytes) || binarySizeFromCount(bytes) == bytes.size())
    return parseBinary(bytes, name);
  try {
    return AsciiParser(bytes, name).parse();
  } catch (const Error& e) {
    // A binary file whose header begins with "solid" and whose size is off reads as broken
    // ASCII; when it holds bytes no text has, say what the binary reading would need too.
    const bool binaryBytes =
        std::any_of(bytes.begin(), bytes.end(), [](char c) { return c == '\0'; });
    if (!binaryBytes || bytes.size() < kHeaderBytes + kCountBytes) throw;
    throw Error(std::string(e.what()) + "; as binary STL its header says " +
                std::to_string(loadLittle32(bytes.data() + kHeaderBytes)) +
                " triangles, which take " + std::to_string(binarySizeFromCount(bytes)) +
                " bytes, but the file has " + std::to_string(bytes.size()));
  }
}

}  // namespace spheremesh
