#pragma once
/// @file fixed_step.h
/// A fixed time step driven by a variable frame time: the accumulator of Fiedler's "Fix your
/// timestep!", with a cap on the steps per call so a stalled frame cannot start a spiral of
/// ever longer catch-ups.

#include <cmath>

#include "spheremesh/error.h"

namespace spheremesh {

/// Turns elapsed wall time into a whole number of fixed steps, carrying the remainder.
class FixedStep {
 public:
  /// @p step seconds per step (finite, > 0) and at most @p maxSteps steps per advance() (>= 1);
  /// throws spheremesh::Error otherwise.
  explicit FixedStep(float step = 1.0f / 60.0f, int maxSteps = 8)
      : step_(step), maxSteps_(maxSteps) {
    if (!(std::isfinite(step) && step > 0.0f))
      throw Error("fixed step: step must be finite and > 0");
    if (maxSteps < 1) throw Error("fixed step: maxSteps must be >= 1");
  }

  /// Adds @p elapsed seconds and returns how many steps to take now. A NaN, infinite or
  /// negative @p elapsed throws spheremesh::Error; time beyond maxSteps steps is dropped whole (the
  /// simulation runs slower than real time instead of freezing), see dropped().
  int advance(float elapsed) {
    if (!std::isfinite(elapsed) || elapsed < 0.0f)
      throw Error("fixed step: elapsed time must be finite and >= 0");
    accumulator_ += double(elapsed);
    int n = 0;
    while (accumulator_ >= double(step_) && n < maxSteps_) {
      accumulator_ -= double(step_);
      ++n;
    }
    if (accumulator_ >= double(step_)) {
      dropped_ += accumulator_;
      accumulator_ = 0.0;
    }
    return n;
  }

  /// Seconds per step.
  float step() const { return step_; }
  /// Time carried to the next advance(), in [0, step).
  double remainder() const { return accumulator_; }
  /// Fraction of a step carried, in [0, 1): the blend factor for interpolated rendering.
  float alpha() const { return float(accumulator_ / double(step_)); }
  /// Total seconds dropped by the maxSteps cap so far.
  double dropped() const { return dropped_; }

 private:
  float step_;
  int maxSteps_;
  double accumulator_ = 0.0;
  double dropped_ = 0.0;
};

}  // namespace spheremesh
