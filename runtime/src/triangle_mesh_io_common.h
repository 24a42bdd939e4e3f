#pragma once
// Private helpers shared by the triangle-mesh readers (obj_io.cpp, off_io.cpp, stl_io.cpp):
// error prefixes, coordinate parsing with a named problem, and the exact weld of STL's
// unindexed corners. Numbers go through io_common.h (std::from_chars, locale-independent).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io_common.h"
#include "spheremesh/error.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh::io {

/// Throws "name:LINE: what".
[[noreturn]] inline void failAtLine(const std::string& name, size_t line, const std::string& what) {
  throw Error(name + ":" + std::to_string(line) + ": " + what);
}

/// Throws "name: byte OFFSET: what", the binary formats' counterpart of failAtLine().
[[noreturn]] inline void failAtByte(const std::string& name, uint64_t offset,
                                    const std::string& what) {
  throw Error(name + ": byte " + std::to_string(offset) + ": " + what);
}

/// Parses @p token as a coordinate usable as a float; otherwise returns a description of the
/// problem ("bad number \"x1\"", "is NaN", ...) for @p axis, so a caller only adds its place.
inline std::string parseCoordinate(std::string_view token, const char* axis, float& out) {
  double v = 0;
  if (!parseDouble(token, v)) return std::string("bad number ") + quote(token) + " for " + axis;
  if (const char* problem = nonFiniteFloatProblem(v); *problem)
    return std::string(axis) + " " + problem;
  out = static_cast<float>(v);
  return {};
}

/// Welds exactly equal positions of @p corners (three per triangle, as STL stores them) into
/// shared vertices numbered in order of first occurrence, so the result does not depend on
/// anything but the file. -0 and +0 are the same position.
TriangleMesh weldExactCorners(std::vector<glm::vec3>&& corners);

}  // namespace spheremesh::io
