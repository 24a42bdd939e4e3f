#include "cli.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace spheremesh::cli {

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& flags,
           const std::vector<std::string>& valued) {
  auto isIn = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  bool onlyPositionals = false;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (onlyPositionals || a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9')) {
      positionals_.push_back(a);
      continue;
    }
    if (a == "--") {
      onlyPositionals = true;
      continue;
    }
    std::string name = a, inlineValue;
    bool hasInline = false;
    if (size_t eq = a.find('='); eq != std::string::npos) {
      name = a.substr(0, eq);
      inlineValue = a.substr(eq + 1);
      hasInline = true;
    }
    if (isIn(flags, name)) {
      if (hasInline) throw UsageError("option " + name + " takes no value");
      options_[name] = "";
    } else if (isIn(valued, name)) {
      if (hasInline) {
        options_[name] = inlineValue;
      } else {
        if (i + 1 >= argv.size()) throw UsageError("option " + name + " needs a value");
        options_[name] = argv[++i];
      }
    } else {
      throw UsageError("unknown option '" + a + "' (see --help)");
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::optional<double> Args::number(const std::string& name) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(d))
    throw UsageError("option " + name + ": '" + *v + "' is not a finite number");
  return d;
}

std::optional<long long> Args::count(const std::string& name) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  long long n = std::strtoll(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || n < 0)
    throw UsageError("option " + name + ": '" + *v + "' is not a non-negative integer");
  return n;
}

void Args::expectPositionals(size_t lo, size_t hi, const std::string& usage) const {
  if (positionals_.size() < lo || positionals_.size() > hi)
    throw UsageError(positionals_.size() < lo ? "missing argument; usage: " + usage
                                              : "too many arguments; usage: " + usage);
}

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

bool stdoutIsTerminal() {
  return ::isatty(STDOUT_FILENO) != 0;
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

}  // namespace spheremesh::cli
