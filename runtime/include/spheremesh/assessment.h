#pragma once
/// @file assessment.h
/// Two-sided Hausdorff distance between a triangle mesh M and a sphere-mesh's boundary dA, with
/// mean and RMS, in model units and as a percentage of M's bounding-box diagonal: the measure
/// of the seed paper's Table 1 (section 5), computed exactly per sample instead of through
/// MeshLab.
///
/// M -> dA: area-uniform samples of M plus all of its vertices, each at distance
/// |Shape::signedDistance| (a point inside the solid counts by how deep it is in the primitive
/// that holds it deepest). dA -> M: area-uniform samples of the boundary (sampleBoundary()),
/// each at its exact distance to the nearest triangle (TriangleMeshDistance).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "spheremesh/sampling.h"
#include "spheremesh/shape.h"
#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// Settings of assess().
struct AssessmentSettings {
  size_t meshSamples = 100000;      ///< Area-uniform samples on the mesh (its vertices come too).
  size_t boundarySamples = 100000;  ///< Area-uniform samples on the sphere-mesh boundary.
  uint64_t seed = 1;                ///< Seed of both sample streams.
  bool keepPerPoint = false;        ///< Keep the sample points and their distances in the result.
  /// Worker threads for the distance queries (1: the calling thread only; 0: the hardware
  /// count). The result is bit-identical for every value: points are drawn serially and sums
  /// are taken in point order.
  unsigned threads = 1;
  /// When set, assess() reads it between points and stops as soon as it turns true, returning
  /// a result with `cancelled` set and figures that mean nothing (an interactive caller whose
  /// input changed: the editor's live figures).
  const std::atomic<bool>* cancel = nullptr;
};

/// Statistics of one direction of the distance.
struct OneSided {
  float max = 0.0f;          ///< Largest sample distance (the one-sided Hausdorff distance).
  float mean = 0.0f;         ///< Mean distance over the area-uniform samples (an area average).
  float rms = 0.0f;          ///< Root mean square over the area-uniform samples.
  float maxPercent = 0.0f;   ///< max, in percent of the mesh's bounding-box diagonal.
  float meanPercent = 0.0f;  ///< mean, in percent of the diagonal.
  float rmsPercent = 0.0f;   ///< rms, in percent of the diagonal.
  size_t samples = 0;        ///< Points measured (vertices included for mesh -> sphere-mesh).
};

/// Result of assess().
struct AssessmentResult {
  OneSided meshToSphereMesh;      ///< M -> dA (Table 1's A->B).
  OneSided sphereMeshToMesh;      ///< dA -> M (Table 1's B->A).
  float diagonal = 0.0f;          ///< The mesh's bounding-box diagonal (the percentage unit).
  double boundaryArea = 0.0;      ///< Estimated area of dA, from the boundary sampling.
  bool boundaryComplete = false;  ///< False when the boundary sampling gave up early.
  bool cancelled = false;         ///< True when AssessmentSettings::cancel stopped it early.

  /// With keepPerPoint: the mesh points, first every vertex (point i is vertex i, element an
  /// incident face or UINT32_MAX for a vertex in no face, which is left out of the statistics),
  /// then the area-uniform samples.
  std::vector<SurfacePoint> meshPoints;
  std::vector<float> meshPointDistances;     ///< With keepPerPoint: distance of each meshPoints[i].
  std::vector<SurfacePoint> boundaryPoints;  ///< With keepPerPoint: the boundary samples.
  std::vector<float> boundaryPointDistances;  ///< With keepPerPoint: their distances to M.

  /// The two-sided Hausdorff distance, max of both directions, in model units.
  float hausdorff() const { return std::max(meshToSphereMesh.max, sphereMeshToMesh.max); }
  /// The two-sided Hausdorff distance in percent of the diagonal.
  float hausdorffPercent() const {
    return std::max(meshToSphereMesh.maxPercent, sphereMeshToMesh.maxPercent);
  }
};

/// Measures @p mesh against @p shape. Throws spheremesh::Error for a mesh that fails
/// validateOrThrow() (no faces, bad index, non-finite position).
AssessmentResult assess(const TriangleMesh& mesh, const Shape& shape,
                        const AssessmentSettings& settings = {});

/// Compiles @p model into a Shape (throws spheremesh::Error when invalid or empty) and measures.
AssessmentResult assess(const TriangleMesh& mesh, const SphereMesh& model,
                        const AssessmentSettings& settings = {});

}  // namespace spheremesh
