#pragma once
/// @file error.h
/// The one exception type the library throws at its file and input boundaries.

#include <stdexcept>
#include <string>

namespace spheremesh {

/// Thrown for bad input (malformed file, invalid sphere-mesh, unusable mesh); what() is one
/// line naming the problem, e.g. "foo.sphere-mesh:7: expected 4 numbers, got 3".
class Error : public std::runtime_error {
 public:
  /// Builds an error whose what() is @p message.
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace spheremesh
