// The main() of every Google Test executable: Google Test's usual main, with floating-point
// exceptions trapped (see fp_traps.h). A trap names the exception and the running test, then
// aborts, so CTest reports the test as failed rather than a bare SIGFPE.
// SPHEREMESH_FP_TRAPS=0 in the environment runs without traps (to see a test's other failures).
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fp_traps.h"

namespace {

// Not async-signal-safe (it reads Google Test's state and uses stdio), but the process ends
// right after, and the message is the point.
void onFpTrap(int, siginfo_t* info, void*) {
  const char* what = "floating-point exception";
  switch (info->si_code) {
    case FPE_FLTINV:
      what = "invalid operation (a NaN was computed)";
      break;
    case FPE_FLTDIV:
      what = "division by zero";
      break;
    case FPE_FLTOVF:
      what = "overflow (an infinity was computed)";
      break;
    default:
      break;
  }
  const testing::TestInfo* test = testing::UnitTest::GetInstance()->current_test_info();
  std::fprintf(stderr, "\nFP trap: %s at %p in test %s.%s\n", what, info->si_addr,
               test ? test->test_suite_name() : "?", test ? test->name() : "?");
  std::fflush(stderr);
  std::signal(SIGABRT, SIG_DFL);
  std::abort();
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const char* env = std::getenv("SPHEREMESH_FP_TRAPS");
  if (!(env && std::strcmp(env, "0") == 0)) {
    struct sigaction action {};
    action.sa_sigaction = onFpTrap;
    action.sa_flags = SA_SIGINFO;
    sigaction(SIGFPE, &action, nullptr);
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(spheremesh::test_support::kTrappedFpExceptions);
  }
  return RUN_ALL_TESTS();
}
