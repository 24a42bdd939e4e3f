#pragma once
/// @file figures.h
/// The live figures of the editor: counts, and both Hausdorff distances to the target mesh by
/// the exact assessment (assessment.h) with fewer samples, computed on a background thread
/// after each edit so the interaction never waits for them.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "spheremesh/assessment.h"
#include "spheremesh/editor/fit.h"
#include "spheremesh/sphere_mesh.h"

namespace spheremesh::editor {

/// Hausdorff figures of one sphere-mesh against the target.
struct Figures {
  uint64_t revision = 0;      ///< Document::revision() of the mesh measured.
  float a2b = 0.0f;           ///< Mesh -> sphere-mesh, max, % of the diagonal (Table 1's A->B).
  float b2a = 0.0f;           ///< Sphere-mesh -> mesh, max, % of the diagonal (Table 1's B->A).
  float a2bMean = 0.0f;       ///< Mesh -> sphere-mesh, mean, %.
  float b2aMean = 0.0f;       ///< Sphere-mesh -> mesh, mean, %.
  double milliseconds = 0.0;  ///< Time the assessment took.
  /// Distance of each target vertex to the sphere-mesh (model units), for colouring; empty
  /// unless asked for.
  std::vector<float> vertexDistances;
  std::string error;  ///< Non-empty when the mesh could not be measured (e.g. no spheres).
};

/// Measures @p mesh against @p target with @p samples area-uniform samples per side (and the
/// target's vertices); @p perVertex keeps the vertex distances. Never throws: a failure is
/// reported in Figures::error.
Figures measure(const FitTarget& target, const SphereMesh& mesh, size_t samples,
                bool perVertex = false, uint64_t revision = 0,
                const std::atomic<bool>* cancel = nullptr);

/// One worker thread that measures the latest requested sphere-mesh. A request made while it
/// measures an older one cancels that measurement (AssessmentSettings::cancel) and the newest
/// runs next, so an edit's figures never wait for a stale measurement; except when the figures
/// shown are over half a second old (a long drag), where the running one finishes and shows
/// first. The figures shown always catch up with the last edit.
class LiveFigures {
 public:
  /// Starts the worker for @p target with @p samples per side.
  LiveFigures(std::shared_ptr<const FitTarget> target, size_t samples);
  /// Stops the worker (waits for a running assessment to finish).
  ~LiveFigures();
  LiveFigures(const LiveFigures&) = delete;
  LiveFigures& operator=(const LiveFigures&) = delete;

  /// Asks for the figures of @p mesh at @p revision (replacing any pending request).
  void request(const SphereMesh& mesh, uint64_t revision, bool perVertex);
  /// The newest finished figures (of the newest request that has finished), if any.
  std::optional<Figures> latest() const;
  /// True while the figures shown are older than the last request ("updating...").
  bool updating() const;
  /// Blocks until the last request is measured (for headless runs and tests).
  void wait() const;
  /// Measurements stopped early because a newer request came (for tests and the status line).
  uint64_t cancelledRuns() const;

 private:
  void run();

  std::shared_ptr<const FitTarget> target_;
  size_t samples_;
  mutable std::mutex mutex_;
  mutable std::condition_variable wake_, done_;
  std::optional<SphereMesh> pending_;
  uint64_t pendingRevision_ = 0, requested_ = 0;
  bool pendingPerVertex_ = false, running_ = false, stop_ = false;
  std::atomic<bool> cancel_{false};  // set by request() and the destructor while running_
  uint64_t cancelledRuns_ = 0;
  std::chrono::steady_clock::time_point published_ = std::chrono::steady_clock::now();
  // A request cancels the running measurement only while the shown figures are younger.
  static constexpr std::chrono::milliseconds kRefresh{500};
  std::optional<Figures> latest_;
  std::thread worker_;
};

}  // namespace spheremesh::editor
