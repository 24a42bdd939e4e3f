#pragma once
/// @file headless_frame.h
/// The offscreen frame of `--headless --screenshot`: a hidden window for the GL context and an
/// offscreen target at the screenshot's size times the supersampling factor, read back,
/// filtered down and written as PNG. Shared by the viewer, the editor and the demos, which all
/// set this up the same way.

#include <cstdint>
#include <string>
#include <vector>

#include "spheremesh/viewer/camera.h"
#include "spheremesh/viewer/view_options.h"
#include "spheremesh/viewer/window.h"

namespace spheremesh::viewer {

/// One offscreen frame for @p options (width, height, supersample, screenshot).
class HeadlessFrame {
 public:
  /// Opens a hidden window of the output size (ImGui sizes its display from the window, so a
  /// panel lays out as in the screenshot), without MSAA or vsync, then the offscreen target;
  /// throws spheremesh::Error when there is no display or no GL 3.3 core context.
  HeadlessFrame(const ViewOptions& options, const std::string& title);

  /// Binds the offscreen target and sets the viewport: draw after this.
  void bind() const { target_.bind(); }
  /// The size drawn into: the output size times the supersampling factor.
  Viewport size() const { return target_.size(); }
  /// The impostors' sampling tolerance for this frame (SphereMeshViewStyle::pixelTolerance):
  /// half an output pixel, in the finer pixels actually drawn.
  float pixelTolerance() const { return 0.5f * float(options_.supersample); }
  /// The frame as RGBA8 at the output size, top row first (box-filtered when supersampled).
  std::vector<uint8_t> readColor() const;
  /// Writes readColor() to options.screenshot as PNG, atomically (throws on failure).
  void writeScreenshot() const;
  /// The hidden window (its renderer() names the GL driver for the program's report).
  GlWindow& window() { return window_; }
  /// The offscreen target (for depth read-back and the like).
  const OffscreenTarget& target() const { return target_; }

 private:
  ViewOptions options_;
  GlWindow window_;
  OffscreenTarget target_;
};

}  // namespace spheremesh::viewer
