#include "spheremesh/sphere_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include <glm/common.hpp>

#include "spheremesh/error.h"

namespace spheremesh {
namespace {

std::string describeSegment(size_t i, const Segment& s) {
  std::ostringstream out;
  out << "segment " << i << " (" << s.a << ", " << s.b << ")";
  return out.str();
}

std::string describeTriangle(size_t i, const Triangle& t) {
  std::ostringstream out;
  out << "triangle " << i << " (" << t.a << ", " << t.b << ", " << t.c << ")";
  return out.str();
}

// Rotates a triangle so its smallest index comes first; the orientation (cyclic order) stays.
Triangle rotateSmallestFirst(Triangle t) {
  if (t.b < t.a && t.b < t.c) return {t.b, t.c, t.a};
  if (t.c < t.a && t.c < t.b) return {t.c, t.a, t.b};
  return t;
}

std::array<uint32_t, 3> sortedCorners(const Triangle& t) {
  std::array<uint32_t, 3> k{t.a, t.b, t.c};
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

std::optional<ValidationIssue> validate(const SphereMesh& mesh) {
  using Kind = ValidationIssue::Kind;
  const size_t n = mesh.spheres.size();
  for (size_t i = 0; i < n; ++i) {
    const Sphere& s = mesh.spheres[i];
    if (!std::isfinite(s.center.x) || !std::isfinite(s.center.y) || !std::isfinite(s.center.z)) {
      std::ostringstream out;
      out << "sphere " << i << ": centre (" << s.center.x << ", " << s.center.y << ", "
          << s.center.z << ") is not finite";
      return ValidationIssue{Kind::NonFiniteCenter, out.str()};
    }
    if (!std::isfinite(s.radius)) {
      std::ostringstream out;
      out << "sphere " << i << ": radius " << s.radius << " is not finite";
      return ValidationIssue{Kind::NonFiniteRadius, out.str()};
    }
    if (s.radius < 0.0f) {
      std::ostringstream out;
      out << "sphere " << i << ": radius " << s.radius << " is negative";
      return ValidationIssue{Kind::NegativeRadius, out.str()};
    }
  }
  auto outOfRange = [&](const std::string& what, uint32_t index) {
    std::ostringstream out;
    out << what << ": index " << index << " out of range (" << n << " spheres)";
    return ValidationIssue{Kind::IndexOutOfRange, out.str()};
  };
  std::set<std::pair<uint32_t, uint32_t>> seenSegments;
  for (size_t i = 0; i < mesh.segments.size(); ++i) {
    const Segment& s = mesh.segments[i];
    for (uint32_t v : {s.a, s.b})
      if (v >= n) return outOfRange(describeSegment(i, s), v);
    if (s.a == s.b)
      return ValidationIssue{Kind::RepeatedSphere, describeSegment(i, s) + ": joins sphere " +
                                                       std::to_string(s.a) + " to itself"};
    if (!seenSegments.insert(std::minmax(s.a, s.b)).second)
      return ValidationIssue{Kind::DuplicateElement,
                             describeSegment(i, s) + ": duplicates an earlier segment"};
  }
  std::set<std::array<uint32_t, 3>> seenTriangles;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    for (uint32_t v : {t.a, t.b, t.c})
      if (v >= n) return outOfRange(describeTriangle(i, t), v);
    if (t.a == t.b || t.b == t.c || t.a == t.c)
      return ValidationIssue{Kind::RepeatedSphere,
                             describeTriangle(i, t) + ": names a sphere twice"};
    if (!seenTriangles.insert(sortedCorners(t)).second)
      return ValidationIssue{Kind::DuplicateElement,
                             describeTriangle(i, t) + ": duplicates an earlier triangle"};
  }
  return std::nullopt;
}

void validateOrThrow(const SphereMesh& mesh, const std::string& context) {
  if (auto issue = validate(mesh))
    throw Error(context.empty() ? issue->message : context + ": " + issue->message);
}

SphereMesh canonicalize(const SphereMesh& mesh) {
  const size_t n = mesh.spheres.size();
  auto check = [&](uint32_t v, const char* what) {
    if (v >= n)
      throw Error(std::string("canonicalize: ") + what + " index " + std::to_string(v) +
                  " out of range (" + std::to_string(n) + " spheres)");
  };
  std::set<std::pair<uint32_t, uint32_t>> segments;
  std::vector<Triangle> triangles;
  std::set<std::array<uint32_t, 3>> triangleKeys;
  for (const Segment& s : mesh.segments) {
    check(s.a, "segment");
    check(s.b, "segment");
    if (s.a != s.b) segments.insert(std::minmax(s.a, s.b));
  }
  for (const Triangle& t : mesh.triangles) {
    check(t.a, "triangle");
    check(t.b, "triangle");
    check(t.c, "triangle");
    if (t.a == t.b && t.b == t.c) continue;  // all one sphere: the sphere stays, as a sphere
    if (t.a == t.b || t.a == t.c) {
      segments.insert(std::minmax(t.a, t.a == t.b ? t.c : t.b));
      continue;
    }
    if (t.b == t.c) {
      segments.insert(std::minmax(t.a, t.b));
      continue;
    }
    // The first of two triangles over the same spheres wins, whatever the orientation.
    if (triangleKeys.insert(sortedCorners(t)).second) triangles.push_back(rotateSmallestFirst(t));
  }
  // A segment that is a side of a triangle adds nothing to the solid (the wedge contains its
  // edge cones).
  std::set<std::pair<uint32_t, uint32_t>> sides;
  for (const Triangle& t : triangles) {
    sides.insert(std::minmax(t.a, t.b));
    sides.insert(std::minmax(t.b, t.c));
    sides.insert(std::minmax(t.a, t.c));
  }
  SphereMesh out;
  out.spheres = mesh.spheres;
  for (const auto& [a, b] : segments)
    if (!sides.count({a, b})) out.segments.push_back({a, b});
  std::sort(triangles.begin(), triangles.end(), [](const Triangle& x, const Triangle& y) {
    return std::tie(x.a, x.b, x.c) < std::tie(y.a, y.b, y.c);
  });
  out.triangles = std::move(triangles);
  return out;
}

Counts countElements(const SphereMesh& mesh) {
  Counts c;
  c.spheres = mesh.spheres.size();
  c.segments = mesh.segments.size();
  c.triangles = mesh.triangles.size();
  std::vector<char> used(mesh.spheres.size(), 0);
  auto mark = [&](uint32_t v) {
    if (v < used.size()) used[v] = 1;
  };
  for (const Segment& s : mesh.segments) mark(s.a), mark(s.b);
  for (const Triangle& t : mesh.triangles) mark(t.a), mark(t.b), mark(t.c);
  c.isolated = static_cast<size_t>(std::count(used.begin(), used.end(), 0));
  return c;
}

Bounds solidBounds(const SphereMesh& mesh) {
  Bounds b;
  if (mesh.spheres.empty()) return b;
  b.min = glm::vec3(INFINITY);
  b.max = glm::vec3(-INFINITY);
  for (const Sphere& s : mesh.spheres) {
    b.min = glm::min(b.min, s.center - glm::vec3(s.radius));
    b.max = glm::max(b.max, s.center + glm::vec3(s.radius));
  }
  return b;
}

}  // namespace spheremesh
