#pragma once
/// @file optimize.h
/// Beyond the SQEM collapse (issue 9): coarse sphere-meshes at hand-tweaked quality. The seed
/// paper (section 3.2) names what the quadric misses: the surface between spheres, the
/// connectivity, and being on the boundary rather than on a sphere. This stage measures the real
/// two-sided distance on samples and optimises it: a collapse from a finer SQEM result whose cost
/// is the measured error; a search over connectivity and placement at the target count
/// (split the sphere carrying the worst error and collapse the cheapest pair elsewhere; add
/// segments and triangles between nearby spheres, drop elements), each move kept only when the
/// measured error drops; and a continuous fit of centres and radii to a smooth surrogate of the
/// max distance (after Tkach et al. 2016's sphere-mesh fitting, with exact distances both ways).

#include <cstddef>
#include <cstdint>

#include "spheremesh/assessment.h"
#include "spheremesh/builder.h"
#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// How the optimiser runs; every field has a working default.
struct OptimizeSettings {
  /// Area-uniform mesh samples used inside the optimiser (the mesh's vertices come too).
  size_t meshSamples = 3000;
  /// Boundary samples of the sphere-mesh used inside the optimiser.
  size_t boundarySamples = 2500;
  /// Seed of every random stream: the same seed gives the same result.
  uint64_t seed = 1;
  /// The collapse starts from the SQEM result at this many times the target sphere count.
  double startFactor = 2.0;
  /// Inverse mode: when > 0, the fewest spheres whose two-sided Hausdorff distance stays under
  /// this percentage of the bounding-box diagonal (BuildSettings::targetSpheres is then ignored).
  double maxHausdorffPercent = -1.0;
  /// Soft wall-clock budget of the search in milliseconds, 0 = none (the collapse still reaches
  /// the target when it runs out, with cheaper steps). A budget makes the result depend on the
  /// machine's speed and load, so it is off by default to keep the result deterministic.
  double timeBudgetMs = 0.0;
  /// Samples each way of the final check, which decides between the optimised result and the
  /// plain SQEM result (the optimiser never returns one worse than the SQEM result on it).
  size_t checkSamples = 20000;
};

/// What the optimiser did.
struct OptimizeReport {
  double sqemAbPercent = 0.0;    ///< SQEM result at the target, mesh -> sphere-mesh (check).
  double sqemBaPercent = 0.0;    ///< SQEM result at the target, sphere-mesh -> mesh (check).
  double abPercent = 0.0;        ///< Returned result, mesh -> sphere-mesh (check).
  double baPercent = 0.0;        ///< Returned result, sphere-mesh -> mesh (check).
  size_t startSpheres = 0;       ///< Spheres of the finer SQEM result the search started from.
  size_t collapses = 0;          ///< Measured-cost collapses performed.
  size_t connectivityMoves = 0;  ///< Element and split-merge moves accepted.
  bool keptSqem = false;         ///< True when the plain SQEM result was better and returned.
  /// Inverse mode: false when no result passed the check under the bound (the best is returned).
  bool boundMet = true;
  double optimizeMs = 0.0;  ///< Time of the optimisation (SQEM builds included).
};

/// A result of buildOptimized().
struct OptimizeResult {
  BuildResult build;        ///< The sphere-mesh (build.mesh) and the SQEM report of its start.
  OptimizeReport optimize;  ///< What the optimiser did.
};

/// The check measure: assess() with @p samples samples each way and @p seed, single-threaded so
/// that it is the same on every machine.
AssessmentResult measure(const TriangleMesh& mesh, const SphereMesh& model, size_t samples,
                         uint64_t seed);

/// Builds an optimised sphere-mesh of @p mesh with @p build.targetSpheres spheres (64 when 0), or
/// in the inverse mode the smallest one under settings.maxHausdorffPercent. Deterministic for a
/// seed. Throws spheremesh::Error as buildSphereMesh() does.
OptimizeResult buildOptimized(const TriangleMesh& mesh, const BuildSettings& build = {},
                              const OptimizeSettings& settings = {});

/// Refines @p model against @p mesh at its sphere count: element moves and the continuous fit.
/// Never returns a sphere-mesh worse than @p model on measure(mesh, ., checkSamples, seed)'s
/// two-sided maximum.
SphereMesh optimizeSphereMesh(const TriangleMesh& mesh, const SphereMesh& model,
                              const OptimizeSettings& settings = {},
                              OptimizeReport* report = nullptr);

}  // namespace spheremesh
