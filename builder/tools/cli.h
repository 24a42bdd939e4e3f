#pragma once
// Shared plumbing of the spheremesh command-line tool: argument parsing and the subcommand
// table. Private to builder/tools.

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace spheremesh::cli {

/// Thrown for a command-line mistake; main prints "spheremesh <cmd>: <what>" and exits 2.
struct UsageError : std::runtime_error {
  /// Builds the error with its one-line message.
  explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

/// Parsed arguments of one subcommand: positionals, and options given as --name [value].
class Args {
 public:
  /// Parses @p argv; @p flags are options without a value, @p valued those that take one.
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& flags,
       const std::vector<std::string>& valued);
  /// True when the flag (without value) was given.
  bool has(const std::string& name) const { return options_.count(name) != 0; }
  /// The value of an option, if given.
  std::optional<std::string> value(const std::string& name) const;
  /// The value of an option as a number (throws UsageError when not a finite number).
  std::optional<double> number(const std::string& name) const;
  /// The value of an option as a non-negative integer (throws UsageError otherwise).
  std::optional<long long> count(const std::string& name) const;
  /// Positional arguments, in order.
  const std::vector<std::string>& positionals() const { return positionals_; }
  /// Throws UsageError unless there are between @p lo and @p hi positionals.
  void expectPositionals(size_t lo, size_t hi, const std::string& usage) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> options_;
};

/// A subcommand: its name, one-line summary, full help text, and entry point.
struct Command {
  std::string name;                                         ///< e.g. "info".
  std::string summary;                                      ///< One line for the overview.
  std::string help;                                         ///< Usage and options.
  std::function<int(const std::vector<std::string>&)> run;  ///< Arguments after the name.
};

/// The subcommands, in the order --help lists them; each cmd_*.cpp registers its own.
std::vector<Command>& commands();

/// Registers a command at static-initialisation time (one per cmd_*.cpp).
struct Register {
  /// Adds @p c to commands().
  explicit Register(Command c) { commands().push_back(std::move(c)); }
};

/// True when stdout is a terminal (progress bars and colour only then).
bool stdoutIsTerminal();

/// JSON string literal for @p s (quotes and escapes).
std::string jsonString(const std::string& s);

}  // namespace spheremesh::cli
