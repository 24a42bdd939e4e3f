#include "report.h"

#include <unistd.h>

#include <cstdio>

namespace spheremesh::cli {

void printAssessment(const AssessmentResult& r) {
  auto row = [&](const char* name, const OneSided& s) {
    std::printf("  %-20s %8.3f%% %8.3f%% %8.3f%%   %10.4g %8zu\n", name, s.maxPercent,
                s.meanPercent, s.rmsPercent, s.max, s.samples);
  };
  std::printf("  %-20s %9s %9s %9s   %10s %8s\n", "distance", "max", "mean", "rms", "max (units)",
              "samples");
  row("mesh -> sphere-mesh", r.meshToSphereMesh);
  row("sphere-mesh -> mesh", r.sphereMeshToMesh);
  std::printf("  two-sided Hausdorff %.3f%% of the bounding-box diagonal (%.4g)\n",
              r.hausdorffPercent(), r.diagonal);
  if (!r.boundaryComplete)
    std::printf("  note: boundary sampling stopped early (most of the parts are swallowed)\n");
}

std::string assessmentJson(const AssessmentResult& r) {
  auto side = [](const OneSided& s) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "{\"max\": %.9g, \"mean\": %.9g, \"rms\": %.9g, \"max_percent\": %.6g, "
                  "\"mean_percent\": %.6g, \"rms_percent\": %.6g, \"samples\": %zu}",
                  s.max, s.mean, s.rms, s.maxPercent, s.meanPercent, s.rmsPercent, s.samples);
    return std::string(buf);
  };
  char head[160];
  std::snprintf(head, sizeof head,
                "\"diagonal\": %.9g, \"hausdorff_percent\": %.6g, \"boundary_complete\": %s",
                r.diagonal, r.hausdorffPercent(), r.boundaryComplete ? "true" : "false");
  return "{" + std::string(head) + ", \"mesh_to_sphere_mesh\": " + side(r.meshToSphereMesh) +
         ", \"sphere_mesh_to_mesh\": " + side(r.sphereMeshToMesh) + "}";
}

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      terminal_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressBar::update(float fraction) {
  if (!terminal_) return;
  auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1)) return;
  if (drawn_ && now - last_ < std::chrono::milliseconds(50) && fraction < 1.0f) return;
  last_ = now;
  drawn_ = true;
  const int width = 40;
  int filled = static_cast<int>(fraction * width + 0.5f);
  if (filled < 0) filled = 0;
  if (filled > width) filled = width;
  std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), static_cast<int>(fraction * 100 + 0.5f));
  std::fflush(stderr);
}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
}

}  // namespace spheremesh::cli
