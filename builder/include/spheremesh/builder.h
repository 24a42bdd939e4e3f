#pragma once
/// @file builder.h
/// The automatic builder: a triangle mesh in, a sphere-mesh out, by spherical-quadric edge
/// collapse (Thiery, Guy, Boubekeur 2013, sections 3-4; DESIGN.md, "The automatic builder").

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/triangle_mesh.h"

namespace spheremesh {

/// What the build aims for and how; every field has a working default.
struct BuildSettings {
  /// Stop when this many spheres remain; 0 = no target (collapse until another stop applies).
  size_t targetSpheres = 0;
  /// Stop before a collapse whose quadric cost exceeds this, in units of (bounding-box
  /// diagonal)^2 x (total surface area) so it does not depend on scale; < 0 = no bound.
  double maxError = -1.0;
  /// Besides element-joined pairs, spheres whose centres are closer than eps x bounding-box
  /// diagonal are candidates (the seed paper's eps, Table 1); 0 = element pairs only.
  double eps = 0.04;
  /// Each sphere keeps at most this many proximity partners (its nearest within eps), so a
  /// dense mesh stays linear in memory; 0 = no cap.
  size_t maxProximityPartners = 64;
  /// Pre-decimate to about this many faces with OpenMesh's quadric decimater; 0 = off.
  size_t predecimateFaces = 0;
  /// Run prepareMesh() (weld, drop degenerate faces, orient) on the input first.
  bool prepare = true;
  /// Tikhonov weight of the SQEM minimiser (see SqemMinimizeOptions::regularization).
  double regularization = 1e-6;
  /// Cap each sphere's radius by the TGB13-style per-vertex bound (see radiusBoundScale).
  bool radiusBound = true;
  /// The per-vertex bound is this times the distance from the vertex to the first surface hit
  /// along its inward normal (0.5: the sphere tangent at the vertex that touches that hit).
  double radiusBoundScale = 0.5;
};

/// Why the collapse stopped.
enum class StopReason {
  TargetReached,    ///< targetSpheres spheres remain.
  MaxErrorReached,  ///< The cheapest remaining collapse costs more than maxError.
  NoCandidates,     ///< No candidate pair is left (one sphere per connected part, or none).
  Cancelled,        ///< BuildCallbacks::cancelled asked to stop; the result is still valid.
};

/// Name of @p reason for reports ("target reached", ...).
const char* toString(StopReason reason);

/// What a build did.
struct BuildReport {
  size_t inputVertices = 0;     ///< Vertices of the mesh given.
  size_t inputFaces = 0;        ///< Faces of the mesh given.
  size_t preparedVertices = 0;  ///< Vertices after preparation (= initial spheres).
  size_t preparedFaces = 0;     ///< Faces after preparation (and pre-decimation).
  size_t candidatePairs = 0;    ///< Initial candidate pairs (element-joined plus proximity).
  size_t proximityPairs = 0;    ///< Of those, pairs found by proximity only.
  size_t collapses = 0;         ///< Collapses performed.
  Counts counts;                ///< Counts of the result (canonical).
  double prepareMs = 0.0;       ///< Time to weld, clean and pre-decimate.
  double setupMs = 0.0;         ///< Time for quadrics, radius bounds, pairs and the queue.
  double collapseMs = 0.0;      ///< Time for the collapse loop.
  double outputMs = 0.0;        ///< Time to compact and canonicalise the result.
  double totalMs = 0.0;         ///< Wall time of the whole call.
  StopReason stopReason = StopReason::NoCandidates;  ///< Why the collapse stopped.
  /// Sum over the final spheres of their quadric error (area x length^2, unregularised).
  double finalError = 0.0;
  /// finalError in the unit of maxError: divided by diagonal^2 x total area.
  double finalErrorRelative = 0.0;
  std::string note;  ///< Anything worth telling the user (e.g. from preparation).
};

/// A build's sphere-mesh and report.
struct BuildResult {
  SphereMesh mesh;     ///< Canonical, compacted (every sphere is used or isolated on purpose).
  BuildReport report;  ///< What happened.
};

/// Hooks into a running build; both optional. Called on the building thread.
struct BuildCallbacks {
  /// Called with the fraction done, 0 to 1 (non-decreasing, about every 1%).
  std::function<void(float fraction)> progress;
  /// Polled every few hundred collapses; returning true stops the build (StopReason::Cancelled).
  std::function<bool()> cancelled;
  /// Alternative to cancelled: a flag another thread sets; null = none.
  const std::atomic<bool>* cancelFlag = nullptr;
};

/// Builds a sphere-mesh approximating @p mesh: one sphere per vertex and one triangle per face
/// to start with, then the cheapest SQEM collapse again and again until a stop applies.
/// Deterministic: the same mesh and settings give the same result, field by field. Throws
/// spheremesh::Error for a mesh with no faces (before or after preparation), a non-finite
/// coordinate or an index out of range.
BuildResult buildSphereMesh(const TriangleMesh& mesh, const BuildSettings& settings = {},
                            const BuildCallbacks& callbacks = {});

}  // namespace spheremesh
