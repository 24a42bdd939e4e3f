#pragma once
/// @file fit.h
/// The SQEM side of the editor (Thiery, Guy, Boubekeur 2013, section 4): the target mesh's
/// per-vertex spherical quadrics, handed to the spheres of an edited sphere-mesh by proximity,
/// the quadric fit of a collapse, and "collapse N more automatically" from the current state.
///
/// The builder keeps each sphere's quadric only while it runs; an edited sphere-mesh has lost
/// it (spheres were moved, added, loaded from a file). So a sphere's quadric is recomputed from
/// the current geometry: every target vertex gives its quadric (area/3-weighted plane quadrics
/// of its faces, TGB13 eq. 4) to the sphere whose surface is nearest to it. Collapses then sum
/// quadrics exactly as the builder does.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/sqem.h"
#include "spheremesh/triangle_distance.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh::editor {

/// The target triangle mesh prepared for fitting: per-vertex quadrics and a distance
/// structure. Immutable; share it as std::shared_ptr<const FitTarget> (queries are const and
/// thread-safe).
class FitTarget {
 public:
  /// Prepares @p mesh (validated: throws spheremesh::Error when it has no faces, a bad index or
  /// a non-finite position). Zero-area faces contribute nothing.
  explicit FitTarget(TriangleMesh mesh);

  /// The mesh as given.
  const TriangleMesh& mesh() const { return mesh_; }
  /// Quadric of each vertex: its faces' plane quadrics weighted by area / 3.
  const std::vector<Sqem>& vertexQuadrics() const { return vertexQuadrics_; }
  /// Bounding-box diagonal of the mesh (the unit of the seed paper's eps and percentages).
  float diagonal() const { return diagonal_; }
  /// Total surface area.
  double area() const { return area_; }
  /// Radius of the largest sphere centred at @p center that stays inside the mesh: the distance
  /// to the nearest triangle when @p center is inside (judged by that triangle's outward
  /// normal), infinity when it is outside (no bound: a heuristic, like the builder's).
  double insideRadius(const glm::dvec3& center) const;

 private:
  TriangleMesh mesh_;
  std::vector<Sqem> vertexQuadrics_;
  std::vector<glm::vec3> faceNormals_;
  TriangleMeshDistance distance_;
  float diagonal_ = 0.0f;
  double area_ = 0.0;
};

/// How collapses are fitted and which pairs the automatic collapse considers.
struct FitSettings {
  /// Tikhonov weight of the SQEM minimiser (SqemMinimizeOptions::regularization).
  double regularization = 1e-6;
  /// Cap the merged radius by FitTarget::insideRadius() at the merged centre (re-solved with the
  /// radius at that bound a few times as the centre moves, then clamped at the last centre),
  /// so a flat region cannot grow a sphere through the other side.
  bool radiusBound = true;
  /// Automatic collapse: besides element-joined pairs, spheres whose centres are closer than
  /// eps x diagonal are candidates (as in the builder); 0 = element pairs only.
  double eps = 0.04;
};

/// For each target vertex, the sphere of @p mesh whose surface is nearest (|p - c| - r, ties to
/// the lower index); empty when @p mesh has no spheres.
std::vector<uint32_t> vertexOwners(const FitTarget& target, const SphereMesh& mesh);

/// The quadric of each sphere of @p mesh: the sum of the quadrics of the vertices it owns
/// (vertexOwners()), in vertex order (so the sums are deterministic).
std::vector<Sqem> sphereQuadrics(const FitTarget& target, const SphereMesh& mesh);

/// The sphere that replaces @p a and @p b (with quadrics @p qa, @p qb) in a collapse: the
/// minimiser of qa + qb with the builder's regulariser (toward the weight-averaged sphere) and
/// segment fallback, then capped by the inside radius (FitSettings::radiusBound).
SqemMinimum fitCollapse(const FitTarget& target, const Sphere& a, const Sqem& qa, const Sphere& b,
                        const Sqem& qb, const FitSettings& settings = {});

/// The sphere that replaces every sphere of @p group (indices into @p mesh, two or more) in one
/// collapse: the fit of their summed quadrics, starting from @p quadrics (one per sphere). For
/// two spheres it equals fitCollapse().
SqemMinimum fitGroup(const FitTarget& target, const SphereMesh& mesh,
                     const std::vector<Sqem>& quadrics, const std::vector<uint32_t>& group,
                     const FitSettings& settings = {});

/// What autoCollapse() did.
struct AutoCollapseResult {
  SphereMesh mesh;       ///< The result, canonical.
  size_t collapses = 0;  ///< Collapses performed (fewer than asked when candidates ran out).
};

/// The builder's collapse loop continued from @p mesh: quadrics from sphereQuadrics(), then
/// @p count times the cheapest candidate pair (element-joined, or within eps x diagonal) is
/// merged into its lower index with fitCollapse(), quadrics summed, connectivity updated as in
/// collapseSpheres(). Deterministic. One step equals collapseSpheres() of the cheapest pair.
AutoCollapseResult autoCollapse(const FitTarget& target, const SphereMesh& mesh, size_t count,
                                const FitSettings& settings = {});

}  // namespace spheremesh::editor
