// spheremesh: build, inspect, convert, sample and assess sphere-meshes.
// Every failure prints one line "spheremesh <command>: <reason>" on stderr and exits non-zero
// (1 for bad input or a failed operation, 2 for a command-line mistake).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli.h"

namespace {

void printOverview() {
  std::printf("usage: spheremesh <command> [options]\n\ncommands:\n");
  auto all = spheremesh::cli::commands();
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : all)
    std::printf("  %-10s %s\n", c.name.c_str(), c.summary.c_str());
  std::printf("\n'spheremesh <command> --help' shows a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace spheremesh::cli;
  if (argc < 2) {
    printOverview();
    return 2;
  }
  std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printOverview();
    return 0;
  }
  for (const auto& c : commands()) {
    if (c.name != name) continue;
    std::vector<std::string> args(argv + 2, argv + argc);
    for (const auto& a : args)
      if (a == "--help" || a == "-h") {
        std::printf("%s", c.help.c_str());
        return 0;
      }
    try {
      return c.run(args);
    } catch (const UsageError& e) {
      std::fprintf(stderr, "spheremesh %s: %s\n", name.c_str(), e.what());
      return 2;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "spheremesh %s: out of memory\n", name.c_str());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "spheremesh %s: %s\n", name.c_str(), e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "spheremesh: unknown command '%s' (see spheremesh --help)\n", name.c_str());
  return 2;
}
