// spheremesh: build, inspect, convert, sample and assess sphere-meshes.
// Every failure prints one line "spheremesh <command>: <reason>" on stderr and exits non-zero
// (1 for bad input or a failed operation, 2 for a command-line mistake).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"

namespace {

// Programs that link OpenGL (the viewer, the editor, the demos) are separate executables named
// spheremesh-<command> next to this one, so the CLI itself never depends on a GL stack.
std::string externalCommand(const std::string& name) {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  std::filesystem::path candidate = self.parent_path() / ("spheremesh-" + name);
  return ::access(candidate.c_str(), X_OK) == 0 ? candidate.string() : std::string();
}

void printOverview() {
  std::printf("usage: spheremesh <command> [options]\n\ncommands:\n");
  auto all = spheremesh::cli::commands();
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : all) std::printf("  %-10s %s\n", c.name.c_str(), c.summary.c_str());
  for (const char* name : {"view", "edit", "cloth", "rigid"})
    if (!externalCommand(name).empty())
      std::printf("  %-10s (program spheremesh-%s; see its --help)\n", name, name);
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
  if (std::string program = externalCommand(name); !program.empty()) {
    std::vector<char*> args{program.data()};
    for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
    args.push_back(nullptr);
    ::execv(program.c_str(), args.data());
    std::fprintf(stderr, "spheremesh %s: cannot run %s\n", name.c_str(), program.c_str());
    return 1;
  }
  std::fprintf(stderr, "spheremesh: unknown command '%s' (see spheremesh --help)\n", name.c_str());
  return 2;
}
