#pragma once
/// @file sphere_mesh.h
/// The sphere-mesh value type (spheres joined by segments and triangles), its validation and
/// its canonical form. See DESIGN.md, "What a sphere-mesh is".

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace spheremesh {

/// A sphere: centre and radius (radius >= 0; 0 is a point).
struct Sphere {
  glm::vec3 center{0.0f};  ///< Centre, in model units.
  float radius = 0.0f;     ///< Radius, in model units, >= 0.
};

/// A segment element: the round cone (tapered capsule) swept between two spheres.
struct Segment {
  uint32_t a = 0, b = 0;  ///< Sphere indices.
};

/// A triangle element: the wedge (sphere-swept triangle) swept over three spheres.
struct Triangle {
  uint32_t a = 0, b = 0, c = 0;  ///< Sphere indices.
};

/// A sphere-mesh (S, T): its solid is the union of the interpolated spheres over every element,
/// plus every sphere in no element.
struct SphereMesh {
  std::vector<Sphere> spheres;      ///< S.
  std::vector<Segment> segments;    ///< Segment elements of T.
  std::vector<Triangle> triangles;  ///< Triangle elements of T.

  /// True when there is not a single sphere.
  bool empty() const { return spheres.empty(); }
};

/// The first problem found by validate(): which element and what is wrong with it.
struct ValidationIssue {
  /// What kind of problem.
  enum class Kind {
    NonFiniteCenter,   ///< A centre coordinate is NaN or infinite.
    NonFiniteRadius,   ///< A radius is NaN or infinite.
    NegativeRadius,    ///< A radius is below zero.
    IndexOutOfRange,   ///< An element names a sphere index >= spheres.size().
    RepeatedSphere,    ///< An element names the same sphere twice.
    DuplicateElement,  ///< Two elements join the same spheres (in any order).
  };
  Kind kind;            ///< The problem.
  std::string message;  ///< One line, e.g. "segment 3 (7, 12): index 12 out of range (10 spheres)".
};

/// Returns the first problem of @p mesh, or nothing when the mesh is valid. An empty mesh is
/// valid here (callers that need a non-empty one check empty()).
std::optional<ValidationIssue> validate(const SphereMesh& mesh);

/// Throws spheremesh::Error with validate()'s message when @p mesh is invalid; @p context
/// (usually a file name) prefixes the message when not empty.
void validateOrThrow(const SphereMesh& mesh, const std::string& context = {});

/// Returns the canonical form of a mesh that may hold redundant elements: elements that repeat
/// a sphere degrade (a triangle (a, a, b) becomes segment (a, b); a segment (a, a) is dropped,
/// its sphere staying a sphere), duplicates go, a segment that is a side of a triangle goes,
/// every element is stored with its indices rotated so the smallest comes first (triangles keep
/// their orientation), and elements are sorted. Spheres are kept as they are, isolated ones too.
/// Indices must be in range (throws spheremesh::Error otherwise).
SphereMesh canonicalize(const SphereMesh& mesh);

/// Counts of a sphere-mesh, for reports.
struct Counts {
  size_t spheres = 0;    ///< Spheres.
  size_t segments = 0;   ///< Segments.
  size_t triangles = 0;  ///< Triangles.
  size_t isolated = 0;   ///< Spheres in no element (each a primitive of its own).
};

/// Counts spheres, elements and isolated spheres of @p mesh (indices must be in range).
Counts countElements(const SphereMesh& mesh);

/// Axis-aligned bounds of the solid (centres +- radii); both corners 0 for an empty mesh.
struct Bounds {
  glm::vec3 min{0.0f};  ///< Lower corner.
  glm::vec3 max{0.0f};  ///< Upper corner.
};

/// Bounds of the solid of @p mesh (every element lies in the hull of its spheres, so the
/// spheres' boxes suffice).
Bounds solidBounds(const SphereMesh& mesh);

}  // namespace spheremesh
