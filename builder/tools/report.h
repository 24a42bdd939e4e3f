#pragma once
// Printing of assessment results and a terminal progress bar, shared by the subcommands.
// Private to builder/tools.

#include <chrono>
#include <string>

#include "spheremesh/assessment.h"

namespace spheremesh::cli {

/// Prints the two-sided Hausdorff table (max, mean, RMS, in % of the diagonal and in units).
void printAssessment(const AssessmentResult& result);

/// The assessment as a JSON object (no trailing newline), for --json.
std::string assessmentJson(const AssessmentResult& result);

/// A progress bar on stderr, drawn only when stderr is a terminal and the work has run longer
/// than a second (short runs stay quiet).
class ProgressBar {
 public:
  /// A bar labelled @p label.
  explicit ProgressBar(std::string label);
  /// Redraws for @p fraction in [0, 1] (throttled to about 20 redraws per second).
  void update(float fraction);
  /// Clears the bar's line if it was drawn.
  ~ProgressBar();

 private:
  std::string label_;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace spheremesh::cli
