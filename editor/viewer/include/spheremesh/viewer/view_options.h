#pragma once
/// @file view_options.h
/// The camera and output options every GL program of the project takes (--yaw --pitch --zoom
/// --width --height --supersample --headless --screenshot), parsed in one place so that the
/// viewer, the editor and the demos accept the same spellings, ranges and messages. GL-free.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include <glm/ext/quaternion_float.hpp>

#include "spheremesh/sphere_mesh.h"
#include "spheremesh/viewer/camera.h"

namespace spheremesh::viewer {

/// A bad command line (the message names the flag); programs print it with their usage, exit 2.
struct OptionError : std::runtime_error {
  using std::runtime_error::runtime_error;  ///< Takes the one-line message.
};

/// @p text as a T in [@p lo, @p hi], the whole text or nothing; throws OptionError naming
/// @p flag otherwise (so "--width 12px" and "--zoom nan" are refused, not half-read).
template <typename T>
T parseNumber(const std::string& flag, std::string_view text, T lo, T hi) {
  T v{};
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  bool ok = ec == std::errc() && ptr == text.data() + text.size();
  // A NaN is refused before it is compared: ordered comparisons of NaN raise FE_INVALID,
  // which the tests trap.
  if constexpr (std::is_floating_point_v<T>) ok = ok && !std::isnan(v);
  if (!ok || !(v >= lo && v <= hi))
    throw OptionError(flag + " expects a number in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got '" + std::string(text) + "'");
  return v;
}

/// The shared options; set the defaults a program wants before parsing (the demos look from
/// a little higher and closer than the viewer).
struct ViewOptions {
  float yaw = 30.0f;       ///< --yaw: degrees about world +Y.
  float pitch = -20.0f;    ///< --pitch: degrees about the view's X, in [-90, 90].
  float zoom = 1.0f;       ///< --zoom: camera distance factor after fitting (< 1 closer).
  int width = 1280;        ///< --width: window or screenshot width, pixels.
  int height = 800;        ///< --height: window or screenshot height, pixels.
  int supersample = 1;     ///< --supersample: render N x N times larger, box-filter down.
  bool headless = false;   ///< --headless: no window, offscreen only.
  std::string screenshot;  ///< --screenshot: PNG to write (needs --headless).
  /// Largest --supersample accepted; 1 leaves the option out (a program whose screenshot
  /// carries an ImGui panel drawn at window scale, which supersampling would shrink).
  int maxSupersample = 4;

  /// The camera orientation of yaw then pitch (what every program did by hand).
  glm::quat orientation() const;
  /// Points @p camera along orientation(), fits @p bounds into a viewport of @p aspect, then
  /// scales the distance by zoom.
  void frame(Camera& camera, const Bounds& bounds, float aspect) const;
};

/// The usage lines of the shared options, for a program's --help.
extern const char* const kViewOptionsUsage;

/// When argv[i] is a shared option, stores it (consuming its value, so i moves on) and returns
/// true; else returns false and leaves i alone. Throws OptionError for a missing or bad value.
bool parseViewOption(ViewOptions& options, int argc, char** argv, int& i);

/// Checks what the shared options need of each other once all are read (--screenshot needs
/// --headless); throws OptionError. A program adds its own (e.g. --headless needs --frames).
void checkViewOptions(const ViewOptions& options);

}  // namespace spheremesh::viewer
