#pragma once
// Floating-point exception traps for the tests (issue: reliability). Every test executable runs
// with FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW trapped (tests/gtest_fp_main.cpp), as Jolt
// runs its tests: code that claims to be NaN-free must not even compute a NaN or an infinity on
// the way. A test that feeds NaN or infinity on purpose (to check that it is rejected) turns the
// traps off around that input with FpTrapsOff.
#include <cfenv>

namespace spheremesh::test_support {

/// The exceptions the tests trap: an invalid operation, a division by zero, an overflow.
inline constexpr int kTrappedFpExceptions = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

/// Turns the floating-point traps off for its lifetime (for inputs that are NaN on purpose) and
/// restores the previous traps, with the sticky flags raised meanwhile cleared.
class FpTrapsOff {
 public:
  /// Saves the enabled traps and disables them.
  FpTrapsOff() : saved_(fegetexcept()) { fedisableexcept(FE_ALL_EXCEPT); }
  /// Clears the flags raised while off and restores the traps.
  ~FpTrapsOff() {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(saved_);
  }
  FpTrapsOff(const FpTrapsOff&) = delete;             ///< Not copyable.
  FpTrapsOff& operator=(const FpTrapsOff&) = delete;  ///< Not assignable.

 private:
  int saved_;
};

}  // namespace spheremesh::test_support
