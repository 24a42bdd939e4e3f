// Sphere-mesh file formats: the `.sphere-mesh` text of the seed paper's reference editor
// (UserAssistedSphereMeshEditor, Paolillo & Tarini: SphereMesh::saveTXT writes "Sphere Mesh 2.0",
// "Duration: <s> seconds", "Ns Nt Ne", 20 '=' and then the records, numbers through a default
// ostream, i.e. 6 significant digits) and the dispatch by content and extension. PLY lives in
// ply_io.cpp, glTF in gltf_io.cpp.

#include "spheremesh/sphere_mesh_io.h"

#include <algorithm>
#include <string>

#include "io_common.h"
#include "spheremesh/error.h"
#include "spheremesh/file_util.h"
#include "spheremesh/gltf_io.h"

namespace spheremesh {
namespace {

constexpr std::string_view kTextHeader = "Sphere Mesh 2.0";
constexpr std::string_view kTextRule = "====================";

// The shortest lines each record can have ("0 0 0 0\n", "0 1 2\n", "0 1\n"): a count that needs
// more bytes than are left is a lie, and is refused before anything is allocated for it.
constexpr uint64_t kMinSphereLine = 8, kMinTriangleLine = 6, kMinSegmentLine = 4;

class TextParser {
 public:
  TextParser(std::string_view text, const std::string& name) : lines_(text), name_(name) {}

  SphereMesh parse(double* durationSeconds) {
    std::string_view line;
    if (!lines_.nextNonBlank(line))
      throw Error(name_ + ": empty file, expected \"Sphere Mesh 2.0\"");
    std::string_view head = io::trim(line);
    if (lines_.lineNumber() == 1 && head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
    if (head != kTextHeader) {
      if (head.substr(0, 11) == "Sphere Mesh")
        fail("unsupported version " + io::quote(io::trim(head.substr(11))) +
             ", expected \"Sphere Mesh 2.0\"");
      fail("expected header \"Sphere Mesh 2.0\", got " + io::quote(head));
    }

    double duration = 0;
    if (!lines_.nextNonBlank(line)) endOfFile("the counts \"Ns Nt Ne\"");
    std::string_view tokens[4];
    // The editor's older files go straight from the header to the counts.
    if (io::trim(line).substr(0, 9) == "Duration:") {
      size_t n = io::splitTokens(io::trim(line).substr(9), tokens, 3);
      if (n < 1 || n > 2 || (n == 2 && tokens[1] != "seconds"))
        fail("expected \"Duration: <seconds> seconds\", got " + io::quote(io::trim(line)));
      if (!io::parseDouble(tokens[0], duration) || !std::isfinite(duration))
        fail("bad duration " + io::quote(tokens[0]) + ", expected a number of seconds");
      if (!lines_.nextNonBlank(line)) endOfFile("the counts \"Ns Nt Ne\"");
    }

    size_t n = io::splitTokens(line, tokens, 4);
    uint64_t counts[3] = {0, 0, 0};
    if (n != 3) fail("expected 3 counts \"Ns Nt Ne\", got " + std::to_string(n) + " values");
    for (int i = 0; i < 3; ++i)
      if (!io::parseUnsigned(tokens[i], counts[i]) || counts[i] > UINT32_MAX)
        fail("bad count " + io::quote(tokens[i]) + ", expected a whole number below 2^32");
    const size_t countsLine = lines_.lineNumber();

    // The row of '=' is optional on read (older files lack it); any length is accepted.
    auto mark = lines_.mark();
    if (lines_.nextNonBlank(line)) {
      std::string_view rule = io::trim(line);
      if (rule.find_first_not_of('=') != std::string_view::npos) lines_.restore(mark);
    }

    const uint64_t ns = counts[0], nt = counts[1], ne = counts[2];
    const uint64_t needed = ns * kMinSphereLine + nt * kMinTriangleLine + ne * kMinSegmentLine;
    // A file cut short by a few lines is better told by the line that is missing; a count
    // beyond twice what is left is a lie about the file, told here, before any allocation.
    if (needed > 2 * lines_.remaining() + 64)
      throw Error(name_ + ":" + std::to_string(countsLine) + ": counts " + std::to_string(ns) +
                  " spheres, " + std::to_string(nt) + " triangles, " + std::to_string(ne) +
                  " segments need at least " + std::to_string(needed) + " bytes, but only " +
                  std::to_string(lines_.remaining()) + " remain");

    SphereMesh mesh;
    const uint64_t room = lines_.remaining() + 1;  // reserve no more than the bytes could hold
    mesh.spheres.reserve(std::min(ns, room / kMinSphereLine));
    mesh.triangles.reserve(std::min(nt, room / kMinTriangleLine));
    mesh.segments.reserve(std::min(ne, room / kMinSegmentLine));
    for (uint64_t i = 0; i < ns; ++i) mesh.spheres.push_back(readSphere(i, ns));
    for (uint64_t i = 0; i < nt; ++i) {
      uint32_t v[3];
      readIndices(v, 3, "triangle", "\"i j k\"", i, nt, ns);
      mesh.triangles.push_back({v[0], v[1], v[2]});
    }
    for (uint64_t i = 0; i < ne; ++i) {
      uint32_t v[2];
      readIndices(v, 2, "segment", "\"i j\"", i, ne, ns);
      mesh.segments.push_back({v[0], v[1]});
    }
    if (lines_.nextNonBlank(line))
      fail("unexpected " + io::quote(io::trim(line)) + " after the last record (the counts say " +
           std::to_string(ns) + " spheres, " + std::to_string(nt) + " triangles, " +
           std::to_string(ne) + " segments)");
    validateOrThrow(mesh, name_);
    if (durationSeconds) *durationSeconds = duration;
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(name_ + ":" + std::to_string(lines_.lineNumber()) + ": " + what);
  }

  [[noreturn]] void endOfFile(const std::string& expected) const {
    throw Error(name_ + ":" + std::to_string(lines_.lineNumber() + 1) +
                ": unexpected end of file, expected " + expected);
  }

  Sphere readSphere(uint64_t i, uint64_t ns) {
    std::string_view line;
    if (!lines_.nextNonBlank(line))
      endOfFile("sphere " + std::to_string(i) + " of " + std::to_string(ns) + " (\"x y z r\")");
    std::string_view tokens[4];
    size_t n = io::splitTokens(line, tokens, 4);
    if (n != 4) fail("expected 4 numbers \"x y z r\", got " + std::to_string(n));
    static const char* const kNames[4] = {"x", "y", "z", "radius"};
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!io::parseDouble(tokens[k], v[k]))
        fail("sphere " + std::to_string(i) + ": bad number " + io::quote(tokens[k]) + " for " +
             kNames[k]);
      if (const char* problem = io::nonFiniteFloatProblem(v[k]); *problem)
        fail("sphere " + std::to_string(i) + ": " + kNames[k] + " " + problem);
    }
    if (v[3] < 0)
      fail("sphere " + std::to_string(i) + ": negative radius " + std::string(tokens[3]));
    return Sphere{glm::vec3(float(v[0]), float(v[1]), float(v[2])), float(v[3])};
  }

  void readIndices(uint32_t* out, size_t count, const char* what, const char* form, uint64_t i,
                   uint64_t total, uint64_t ns) {
    std::string_view line;
    if (!lines_.nextNonBlank(line))
      endOfFile(std::string(what) + " " + std::to_string(i) + " of " + std::to_string(total) +
                " (" + form + ")");
    std::string_view tokens[3];
    size_t n = io::splitTokens(line, tokens, 3);
    if (n != count)
      fail("expected " + std::to_string(count) + " indices " + form + " of " + what + " " +
           std::to_string(i) + ", got " + std::to_string(n));
    for (size_t k = 0; k < count; ++k) {
      uint64_t v = 0;
      if (!io::parseUnsigned(tokens[k], v))
        fail(std::string(what) + " " + std::to_string(i) + ": bad index " + io::quote(tokens[k]) +
             ", expected a whole number from 0");
      if (v >= ns)
        fail(std::string(what) + " " + std::to_string(i) + ": index " + std::to_string(v) +
             " out of range (" + std::to_string(ns) + " spheres)");
      out[k] = static_cast<uint32_t>(v);
    }
  }

  io::LineReader lines_;
  const std::string& name_;
};

// Skips a UTF-8 byte-order mark and leading whitespace, for sniffing text formats.
std::string_view skipLeadingSpace(std::string_view s) {
  if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
  while (!s.empty() && (io::isBlank(s.front()) || s.front() == '\n')) s.remove_prefix(1);
  return s;
}

}  // namespace

SphereMeshFormat formatFromPath(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext == "sphere-mesh" || ext == "sm") return SphereMeshFormat::Text;
  if (ext == "ply") return SphereMeshFormat::PlyBinary;
  if (ext == "gltf") return SphereMeshFormat::Gltf;
  if (ext == "glb") return SphereMeshFormat::Glb;
  throw Error(path + ": unknown sphere-mesh file extension " +
              (ext.empty() ? std::string("(none)") : "\"." + ext + "\"") +
              ", expected .sphere-mesh, .sm, .ply, .gltf or .glb");
}

SphereMesh parseSphereMeshText(std::string_view text, const std::string& name,
                               double* durationSeconds) {
  return TextParser(text, name).parse(durationSeconds);
}

std::string formatSphereMeshText(const SphereMesh& mesh, double durationSeconds) {
  validateOrThrow(mesh);
  std::string out;
  out.reserve(64 + mesh.spheres.size() * 48 + (mesh.triangles.size() + mesh.segments.size()) * 24);
  out += kTextHeader;
  out += "\nDuration: ";
  io::appendNumber(out, std::isfinite(durationSeconds) ? durationSeconds : 0.0);
  out += " seconds\n";
  io::appendNumber(out, uint64_t(mesh.spheres.size()));
  out += ' ';
  io::appendNumber(out, uint64_t(mesh.triangles.size()));
  out += ' ';
  io::appendNumber(out, uint64_t(mesh.segments.size()));
  out += '\n';
  out += kTextRule;
  out += '\n';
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
  for (const Triangle& t : mesh.triangles) {
    io::appendNumber(out, uint64_t(t.a));
    out += ' ';
    io::appendNumber(out, uint64_t(t.b));
    out += ' ';
    io::appendNumber(out, uint64_t(t.c));
    out += '\n';
  }
  for (const Segment& s : mesh.segments) {
    io::appendNumber(out, uint64_t(s.a));
    out += ' ';
    io::appendNumber(out, uint64_t(s.b));
    out += '\n';
  }
  return out;
}

SphereMesh parseSphereMesh(std::string_view bytes, const std::string& name) {
  if (bytes.substr(0, 4) == "glTF") return parseSphereMeshGltf(bytes, name);
  if (bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n")
    return parseSphereMeshPly(bytes, name);
  std::string_view start = skipLeadingSpace(bytes);
  if (start.substr(0, 11) == "Sphere Mesh") return parseSphereMeshText(bytes, name);
  if (!start.empty() && start.front() == '{') return parseSphereMeshGltf(bytes, name);
  // Nothing recognisable: let the extension pick the reader, whose error then says what it
  // expected to find.
  SphereMeshFormat format;
  try {
    format = formatFromPath(name);
  } catch (const Error&) {
    if (start.empty()) throw Error(name + ": empty file");
    throw Error(name + ": not a sphere-mesh file (neither .sphere-mesh text, PLY nor glTF)");
  }
  switch (format) {
    case SphereMeshFormat::Text:
      return parseSphereMeshText(bytes, name);
    case SphereMeshFormat::PlyAscii:
    case SphereMeshFormat::PlyBinary:
      return parseSphereMeshPly(bytes, name);
    case SphereMeshFormat::Gltf:
    case SphereMeshFormat::Glb:
      return parseSphereMeshGltf(bytes, name);
  }
  throw Error(name + ": unknown format");
}

std::string formatSphereMesh(const SphereMesh& mesh, SphereMeshFormat format,
                             const WriteOptions& options) {
  switch (format) {
    case SphereMeshFormat::Text:
      return formatSphereMeshText(mesh, options.durationSeconds);
    case SphereMeshFormat::PlyAscii:
      return formatSphereMeshPly(mesh, false);
    case SphereMeshFormat::PlyBinary:
      return formatSphereMeshPly(mesh, true);
    case SphereMeshFormat::Gltf:
      return formatSphereMeshGltf(mesh, options.renderMesh, false);
    case SphereMeshFormat::Glb:
      return formatSphereMeshGltf(mesh, options.renderMesh, true);
  }
  throw Error("formatSphereMesh: unknown format");
}

SphereMesh readSphereMesh(const std::string& path) {
  // Each parser ends with validateOrThrow(mesh, path).
  return parseSphereMesh(readFile(path), path);
}

void writeSphereMesh(const SphereMesh& mesh, const std::string& path, const WriteOptions& options) {
  SphereMeshFormat format = formatFromPath(path);
  if (format == SphereMeshFormat::PlyBinary && !options.binaryPly)
    format = SphereMeshFormat::PlyAscii;
  validateOrThrow(mesh, path);
  // Formatted in full before the file is touched, so a formatting error leaves no trace.
  writeFileAtomically(path, formatSphereMesh(mesh, format, options));
}

}  // namespace spheremesh
