// Live figures: the exact assessment (runtime/assessment.h) on a worker thread, newest request
// wins.
#include "spheremesh/editor/figures.h"

#include <chrono>
#include <exception>
#include <utility>

#include "spheremesh/error.h"

namespace spheremesh::editor {

Figures measure(const FitTarget& target, const SphereMesh& mesh, size_t samples, bool perVertex,
                uint64_t revision, const std::atomic<bool>* cancel) {
  Figures f;
  f.revision = revision;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (mesh.spheres.empty()) throw Error("no spheres");
    AssessmentSettings s;
    s.meshSamples = samples;
    s.boundarySamples = samples;
    s.keepPerPoint = perVertex;
    s.threads = 1;  // the editor shares the machine with the window; one core is enough
    s.cancel = cancel;
    AssessmentResult r = assess(target.mesh(), mesh, s);
    if (r.cancelled) throw Error("cancelled: a newer edit came");
    f.a2b = r.meshToSphereMesh.maxPercent;
    f.b2a = r.sphereMeshToMesh.maxPercent;
    f.a2bMean = r.meshToSphereMesh.meanPercent;
    f.b2aMean = r.sphereMeshToMesh.meanPercent;
    if (perVertex) {
      // Points 0 .. vertices-1 are the target's vertices, in order (assessment.h).
      const size_t n = target.mesh().positions.size();
      f.vertexDistances.assign(
          r.meshPointDistances.begin(),
          r.meshPointDistances.begin() + std::min(n, r.meshPointDistances.size()));
      f.vertexDistances.resize(n, 0.0f);
    }
  } catch (const std::exception& e) {
    f.error = e.what();
  }
  f.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

LiveFigures::LiveFigures(std::shared_ptr<const FitTarget> target, size_t samples)
    : target_(std::move(target)), samples_(samples), worker_([this] { run(); }) {}

LiveFigures::~LiveFigures() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void LiveFigures::request(const SphereMesh& mesh, uint64_t revision, bool perVertex) {
  {
    std::lock_guard lock(mutex_);
    pending_ = mesh;
    pendingRevision_ = revision;
    pendingPerVertex_ = perVertex;
    ++requested_;
    // Cancel the running measurement for this newer one, unless the figures shown are already
    // older than kRefresh: during a long drag every request would cancel the one before and
    // nothing would ever show, so then the running one finishes and is shown first.
    if (running_ && std::chrono::steady_clock::now() - published_ < kRefresh) cancel_ = true;
  }
  wake_.notify_all();
}

std::optional<Figures> LiveFigures::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

bool LiveFigures::updating() const {
  std::lock_guard lock(mutex_);
  return pending_.has_value() || running_;
}

uint64_t LiveFigures::cancelledRuns() const {
  std::lock_guard lock(mutex_);
  return cancelledRuns_;
}

void LiveFigures::wait() const {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return !pending_ && !running_; });
}

void LiveFigures::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    SphereMesh mesh = std::move(*pending_);
    pending_.reset();
    const uint64_t revision = pendingRevision_;
    const bool perVertex = pendingPerVertex_;
    running_ = true;
    cancel_ = false;
    lock.unlock();
    Figures f = measure(*target_, mesh, samples_, perVertex, revision, &cancel_);
    lock.lock();
    running_ = false;
    if (cancel_) {
      // Superseded mid-run: nothing worth showing; the newer request (or stop) is next.
      ++cancelledRuns_;
      if (!pending_) done_.notify_all();
      continue;
    }
    // Published even when a newer request is pending: these are closer to the current mesh
    // than what is shown, and updating() stays true until the newest is measured.
    latest_ = std::move(f);
    published_ = std::chrono::steady_clock::now();
    if (!pending_) done_.notify_all();
  }
}

}  // namespace spheremesh::editor
