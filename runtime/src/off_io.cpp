// OFF triangle meshes, as the Princeton Shape Benchmark and Geomview's OFF(5) page describe them:
// an optional header keyword [ST][C][N][n]OFF (texture coordinates, colours, normals, a
// dimension line), the counts "nv nf ne" (ne unused), nv vertex lines "x y z" plus the columns
// the prefixes add (ignored here), then nf face lines "n i0 .. i(n-1)" with an optional colour
// of up to 4 values; '#' starts a comment. "OFF BINARY" is Geomview's binary variant (the same
// records as big-endian int32 and float32). Polygons are fanned into triangles.
//
// Ours because OpenMesh's OFF reader hangs on some malformed input (a fuzzer found it looping
// on a 16-byte file); this one reads a line or a record at a time and checks every count against
// the bytes left before allocating for it.

#include <algorithm>
#include <bit>
#include <cctype>
#include <string>
#include <vector>

#include "io_common.h"
#include "spheremesh/error.h"
#include "spheremesh/triangle_mesh_io.h"
#include "triangle_mesh_io_common.h"

namespace spheremesh {
namespace {

// The prefixes of the header keyword that change what a vertex record holds.
struct Header {
  bool texture = false, colour = false, normal = false, dimension = false;
};

// Parses [ST][C][N][4][n]OFF; false when @p word is not such a keyword. 4D vertices are
// refused by the caller (they are homogeneous coordinates, which no writer we know uses).
bool parseHeaderKeyword(std::string_view word, Header& h, bool& fourD) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  word.remove_suffix(3);
  auto take = [&](std::string_view prefix) {
    if (word.substr(0, prefix.size()) != prefix) return false;
    word.remove_prefix(prefix.size());
    return true;
  };
  h.texture = take("ST");
  h.colour = take("C");
  h.normal = take("N");
  fourD = take("4");
  h.dimension = take("n");
  return word.empty();
}

bool looksNumeric(std::string_view token) {
  return !token.empty() && (std::isdigit(static_cast<unsigned char>(token[0])) || token[0] == '+' ||
                            token[0] == '-' || token[0] == '.');
}

// The fewest bytes a vertex line ("0 0 0\n") and a face line ("3 0 1 2\n") take.
constexpr uint64_t kMinVertexLine = 6, kMinFaceLine = 8;
// Geomview's colour spec after a face's indices: none, a colour-map index, RGB or RGBA.
constexpr size_t kMaxFaceColour = 4;

class OffParser {
 public:
  OffParser(std::string_view bytes, const std::string& name)
      : bytes_(bytes), lines_(bytes), name_(name) {}

  TriangleMesh parse() {
    if (bytes_.find_first_not_of(" \t\r\n\v\f") == std::string_view::npos)
      throw Error(name_ + ": empty file, expected an OFF header or the counts \"nv nf ne\"");
    std::string_view t[8];
    size_t n = nextContent(t, 8);
    if (n == 0) throw Error(name_ + ": no OFF header nor counts, only comments");
    Header header;
    size_t first = 0;  // where the counts (or the dimension) start on this line
    bool fourD = false;
    if (parseHeaderKeyword(t[0], header, fourD)) {
      if (fourD) fail("4D OFF vertices (" + io::quote(t[0]) + ") are not supported");
      if (n >= 2 && t[1] == "BINARY") {
        if (n > 2) fail("expected \"" + std::string(t[0]) + " BINARY\" alone on its line");
        return parseBinary(header, lines_.offset());
      }
      first = 1;
    } else if (!looksNumeric(t[0])) {
      fail(
          "expected an OFF header (\"OFF\", \"COFF\", \"NOFF\", \"STOFF\", ...) or the counts "
          "\"nv nf ne\", got " +
          io::quote(t[0]) + " (not an OFF file?)");
    }

    // The dimension (nOFF) and the counts may share the header's line or follow on their own.
    if (header.dimension) {
      if (first >= n) n = nextContentOrEnd(t, 8, "the dimension of nOFF"), first = 0;
      uint64_t dim = 0;
      if (!io::parseUnsigned(t[first], dim)) fail("bad dimension " + io::quote(t[first]));
      if (dim != 3) fail("only 3D vertices are supported, the file has " + std::to_string(dim));
      ++first;
    }
    if (first >= n) n = nextContentOrEnd(t, 8, "the counts \"nv nf ne\""), first = 0;
    const size_t given = n - first;
    if (given < 2 || given > 3)
      fail("expected the counts \"nv nf ne\", got " + std::to_string(given) + " values");
    uint64_t counts[3] = {0, 0, 0};
    static const char* const kWhat[3] = {"vertex", "face", "edge"};
    for (size_t k = 0; k < given; ++k)
      if (!io::parseUnsigned(t[first + k], counts[k]) || counts[k] > UINT32_MAX)
        fail("bad " + std::string(kWhat[k]) + " count " + io::quote(t[first + k]) +
             ", expected a whole number below 2^32");
    const uint64_t nv = counts[0], nf = counts[1];
    const uint64_t needed = nv * kMinVertexLine + nf * kMinFaceLine;
    // A file cut short by a few lines is better told by the line that is missing; a count
    // beyond twice what is left is a lie about the file, told here, before any allocation.
    if (needed > 2 * lines_.remaining() + 64)
      fail("counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
           " faces need at least " + std::to_string(needed) + " bytes, but only " +
           std::to_string(lines_.remaining()) + " remain");

    mesh_.positions.reserve(std::min<uint64_t>(nv, lines_.remaining() / kMinVertexLine + 1));
    static const char* const kAxes[3] = {"x", "y", "z"};
    for (uint64_t i = 0; i < nv; ++i) {
      // x y z, then normals, colours or texture coordinates: only the position is kept.
      n = nextContentOrEnd(t, 3, "vertex", i, nv);
      if (n < 3)
        fail("vertex " + std::to_string(i) + ": expected \"x y z\", got " + std::to_string(n) +
             " values");
      glm::vec3 p;
      for (int a = 0; a < 3; ++a)
        if (std::string problem = io::parseCoordinate(t[a], kAxes[a], p[a]); !problem.empty())
          fail("vertex " + std::to_string(i) + ": " + problem);
      mesh_.positions.push_back(p);
    }

    std::vector<std::string_view> tokens;
    std::vector<uint32_t> face;
    for (uint64_t f = 0; f < nf; ++f) {
      std::string_view line;
      if (!nextContentLine(line))
        endOfFile("face " + std::to_string(f) + " of " + std::to_string(nf));
      // A line holds at most one token per two bytes, which bounds the token list.
      tokens.resize(line.size() / 2 + 1);
      n = io::splitTokens(line, tokens.data(), tokens.size());
      const std::string what = "face " + std::to_string(f);
      uint64_t size = 0;
      if (!io::parseUnsigned(tokens[0], size))
        fail(what + ": bad vertex count " + io::quote(tokens[0]));
      if (size < 3) fail(what + ": a face needs at least 3 vertices, got " + std::to_string(size));
      if (size > n - 1)
        fail(what + ": declares " + std::to_string(size) + " vertices, but the line has " +
             std::to_string(n - 1) + " values");
      if (n - 1 - size > kMaxFaceColour)
        fail(what + ": " + std::to_string(n - 1 - size) + " values after the " +
             std::to_string(size) + " indices, expected at most " + std::to_string(kMaxFaceColour) +
             " (a colour)");
      face.resize(size);
      for (size_t k = 0; k < size; ++k) {
        uint64_t index = 0;
        if (!io::parseUnsigned(tokens[1 + k], index))
          fail(what + ": bad vertex index " + io::quote(tokens[1 + k]));
        if (index >= nv)
          fail(what + ": vertex index " + std::to_string(index) + " out of range (" +
               std::to_string(nv) + " vertices)");
        face[k] = static_cast<uint32_t>(index);
      }
      // A fan keeps the polygon's orientation; preparation drops what it makes degenerate.
      for (size_t k = 1; k + 1 < size; ++k)
        mesh_.triangles.push_back({face[0], face[k], face[k + 1]});
    }
    // Lines after the last declared face are not read: some files in circulation list more
    // faces than they declare, and other readers (OpenMesh, CGAL) stop at the count as well.
    finish();
    return mesh_;
  }

 private:
  // ---- ASCII ----------------------------------------------------------------------------

  // The next line with something before its comment, without the comment; false at the end.
  bool nextContentLine(std::string_view& line) {
    while (lines_.next(line)) {
      line = io::trim(line.substr(0, line.find('#')));
      if (!line.empty()) return true;
    }
    return false;
  }

  // Tokens of the next content line (at most @p max stored; returns how many there are), or 0
  // at the end of the file.
  size_t nextContent(std::string_view* t, size_t max) {
    std::string_view line;
    if (!nextContentLine(line)) return 0;
    return io::splitTokens(line, t, max);
  }

  // Like nextContent(), but the end of the file is an error: it should hold @p what (number
  // @p i of @p total when total > 0).
  size_t nextContentOrEnd(std::string_view* t, size_t max, const char* what, uint64_t i = 0,
                          uint64_t total = 0) {
    const size_t n = nextContent(t, max);
    if (n == 0)
      endOfFile(total ? std::string(what) + " " + std::to_string(i) + " of " + std::to_string(total)
                      : std::string(what));
    return n;
  }

  [[noreturn]] void endOfFile(const std::string& expected) const {
    io::failAtLine(name_, lines_.lineNumber() + 1, "unexpected end of file, expected " + expected);
  }

  [[noreturn]] void fail(const std::string& what) const {
    io::failAtLine(name_, lines_.lineNumber(), what);
  }

  void finish() {
    if (mesh_.triangles.empty())
      throw Error(name_ + ": mesh has no faces (" + std::to_string(mesh_.positions.size()) +
                  " vertices)");
    validateOrThrow(mesh_, name_);
  }

  // ---- binary ---------------------------------------------------------------------------

  // Geomview's binary OFF: after the header line, big-endian int32 counts, float32 vertex
  // records (position, then normal, colour RGBA and texture coordinates as the prefixes say),
  // and faces as int32 nverts, nverts int32 indices, int32 ncolours, ncolours float32.
  TriangleMesh parseBinary(const Header& h, size_t offset) {
    pos_ = offset;
    if (h.dimension) {
      const int32_t dim = readInt("the dimension of nOFF");
      if (dim != 3)
        binaryFail(pos_ - 4, "only 3D vertices are supported, the file has " + std::to_string(dim));
    }
    const size_t countsAt = pos_;
    const int32_t nv = readInt("the vertex count"), nf = readInt("the face count");
    readInt("the edge count");
    if (nv < 0 || nf < 0)
      binaryFail(countsAt, "negative count (" + std::to_string(nv) + " vertices, " +
                               std::to_string(nf) + " faces)");
    const uint64_t vertexBytes =
        4 * (3 + (h.normal ? 3 : 0) + (h.colour ? 4 : 0) + (h.texture ? 2 : 0));
    // A face is at least its size, three indices and its colour count.
    const uint64_t needed = uint64_t(nv) * vertexBytes + uint64_t(nf) * 20;
    if (needed > bytes_.size() - pos_)
      binaryFail(countsAt, "counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
                               " faces need at least " + std::to_string(needed) +
                               " bytes, but only " + std::to_string(bytes_.size() - pos_) +
                               " remain");
    mesh_.positions.reserve(size_t(nv));
    for (int32_t i = 0; i < nv; ++i) {
      const size_t at = pos_;
      glm::vec3 p;
      static const char* const kAxes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        p[a] = readFloat("vertex", i);
        if (const char* problem = io::nonFiniteFloatProblem(p[a]); *problem)
          binaryFail(at, "vertex " + std::to_string(i) + ": " + kAxes[a] + " " + problem);
      }
      pos_ += vertexBytes - 12;  // within the bytes checked above
      mesh_.positions.push_back(p);
    }
    std::vector<uint32_t> face;
    for (int32_t f = 0; f < nf; ++f) {
      const size_t at = pos_;
      const std::string what = "face " + std::to_string(f);
      const int32_t size = readInt("face", f);
      if (size < 3)
        binaryFail(at, what + ": a face needs at least 3 vertices, got " + std::to_string(size));
      if (uint64_t(size) * 4 + 4 > bytes_.size() - pos_)
        binaryFail(at,
                   what + ": " + std::to_string(size) + " vertices run past the end of the file");
      face.resize(size_t(size));
      for (int32_t k = 0; k < size; ++k) {
        const int32_t index = readInt("face", f);
        if (index < 0 || index >= nv)
          binaryFail(at, what + ": vertex index " + std::to_string(index) + " out of range (" +
                             std::to_string(nv) + " vertices)");
        face[size_t(k)] = static_cast<uint32_t>(index);
      }
      const int32_t colours = readInt("face", f);
      if (colours < 0 || size_t(colours) > kMaxFaceColour)
        binaryFail(at, what + ": bad colour count " + std::to_string(colours));
      for (int32_t k = 0; k < colours; ++k) readFloat("face", f);
      for (size_t k = 1; k + 1 < face.size(); ++k)
        mesh_.triangles.push_back({face[0], face[k], face[k + 1]});
    }
    finish();
    return mesh_;
  }

  [[noreturn]] void binaryFail(size_t at, const std::string& what) const {
    io::failAtByte(name_, at, what);
  }

  // The next big-endian 32-bit word; the end of the file is an error naming @p what (and
  // @p index when not negative).
  uint32_t readWord(const char* what, int64_t index) {
    if (bytes_.size() - pos_ < 4)
      binaryFail(pos_, "unexpected end of file in " + std::string(what) +
                           (index >= 0 ? " " + std::to_string(index) : std::string()) +
                           " (binary OFF)");
    const auto* b = reinterpret_cast<const unsigned char*>(bytes_.data() + pos_);
    pos_ += 4;
    return uint32_t(b[0]) << 24 | uint32_t(b[1]) << 16 | uint32_t(b[2]) << 8 | uint32_t(b[3]);
  }
  int32_t readInt(const char* what, int64_t index = -1) {
    return static_cast<int32_t>(readWord(what, index));
  }
  float readFloat(const char* what, int64_t index = -1) {
    return std::bit_cast<float>(readWord(what, index));
  }

  std::string_view bytes_;
  io::LineReader lines_;
  const std::string& name_;
  TriangleMesh mesh_;
  size_t pos_ = 0;  // binary cursor
};

}  // namespace

TriangleMesh parseTriangleMeshOff(std::string_view bytes, const std::string& name) {
  return OffParser(bytes, name).parse();
}

}  // namespace spheremesh
