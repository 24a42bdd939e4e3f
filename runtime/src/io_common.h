#pragma once
// Private helpers shared by the sphere-mesh readers and writers (sphere_mesh_io.cpp, ply_io.cpp):
// locale-independent number formatting and parsing, tokenising, and a line cursor that counts
// lines. std::to_chars / std::from_chars are used instead of printf / strtod because those
// follow the C locale, which a host application may have switched to a decimal comma.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace spheremesh::io {

/// Appends the shortest decimal form of @p v that reads back to the same float.
inline void appendNumber(std::string& out, float v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Appends the shortest decimal form of @p v that reads back to the same double.
inline void appendNumber(std::string& out, double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Appends @p v in decimal.
inline void appendNumber(std::string& out, uint64_t v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Parses all of @p token as a double (a leading '+' allowed; "nan" and "inf" parse, callers
/// reject them with their own message). False on syntax error or overflow.
inline bool parseDouble(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  auto r = std::from_chars(token.data(), token.data() + token.size(), out);
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

/// Parses all of @p token as an unsigned decimal integer (a leading '+' allowed).
inline bool parseUnsigned(std::string_view token, uint64_t& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  auto r = std::from_chars(token.data(), token.data() + token.size(), out);
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

/// True for the blanks that separate tokens inside a line.
inline bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// @p s without leading and trailing blanks.
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits @p line at blanks; stores up to @p maxTokens tokens and returns how many there are in
/// all (possibly more than stored), so a caller can say "expected 4, got 7".
inline size_t splitTokens(std::string_view line, std::string_view* tokens, size_t maxTokens) {
  size_t n = 0, i = 0;
  while (true) {
    while (i < line.size() && isBlank(line[i])) ++i;
    if (i >= line.size()) break;
    size_t start = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    if (n < maxTokens) tokens[n] = line.substr(start, i - start);
    ++n;
  }
  return n;
}

/// A short, printable quote of @p s for error messages (at most 40 characters, control bytes
/// shown as '?') so a binary file fed to a text reader gives a readable one-line error.
inline std::string quote(std::string_view s) {
  std::string out = "\"";
  size_t n = s.size() < 40 ? s.size() : 40;
  for (size_t i = 0; i < n; ++i) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > n) out += "...";
  return out + "\"";
}

/// Walks a text line by line, accepting LF and CRLF, counting lines from 1.
class LineReader {
 public:
  /// Reads @p text; @p offset is where to start (e.g. past a header).
  explicit LineReader(std::string_view text, size_t offset = 0) : text_(text), pos_(offset) {}

  /// Gets the next line (without its end) and returns true, or false at the end of the text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end < text_.size() ? end + 1 : end;
    ++line_;
    return true;
  }

  /// Like next() but skips lines that hold only blanks.
  bool nextNonBlank(std::string_view& line) {
    while (next(line))
      if (!trim(line).empty()) return true;
    return false;
  }

  /// Number of the line last returned (0 before the first).
  size_t lineNumber() const { return line_; }
  /// Bytes not yet read.
  size_t remaining() const { return text_.size() - pos_; }
  /// Byte offset of the next line.
  size_t offset() const { return pos_; }

  /// Position to come back to with restore() (to un-read a line).
  struct Mark {
    size_t pos, line;  ///< Offset and line count.
  };
  /// The current position.
  Mark mark() const { return {pos_, line_}; }
  /// Goes back to @p m.
  void restore(Mark m) { pos_ = m.pos, line_ = m.line; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_ = 0;
};

/// Describes a non-finite or out-of-float-range value, or returns "" when @p v is usable as a
/// float.
inline const char* nonFiniteFloatProblem(double v) {
  if (std::isnan(v)) return "is NaN";
  if (std::isinf(v)) return "is infinite";
  if (std::fabs(v) > 3.4028234663852886e38) return "is out of float range";
  return "";
}

}  // namespace spheremesh::io
