#pragma once
/// @file window.h
/// A GLFW window with a GL 3.3 core context (visible, or hidden for headless rendering), an
/// offscreen framebuffer for screenshots, and PNG output.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "spheremesh/viewer/camera.h"

struct GLFWwindow;

namespace spheremesh::viewer {

/// What window to open.
struct WindowSettings {
  int width = 1280;                  ///< Client width, pixels.
  int height = 800;                  ///< Client height, pixels.
  std::string title = "spheremesh";  ///< Title bar text.
  bool visible = true;               ///< False: hidden window, for offscreen rendering only.
  int samples = 4;                   ///< MSAA samples of the default framebuffer (0: none).
  bool vsync = true;                 ///< Wait for vertical sync on swap.
};

/// Input handlers; window coordinates (x right, y down, pixels). Unset ones are ignored.
struct WindowEvents {
  std::function<void(int button, int action, int mods)> mouseButton;  ///< GLFW codes.
  std::function<void(double x, double y)> cursor;                     ///< Cursor moved.
  std::function<void(double dx, double dy)> scroll;                   ///< Wheel.
  std::function<void(int key, int action, int mods)> key;             ///< GLFW codes.
};

/// Owns GLFW (initialised on the first window, terminated with the last) and one window whose
/// context is made current. Throws spheremesh::Error with one line when there is no display
/// ("cannot open a window: no display (DISPLAY is not set)"), or when GL 3.3 core is missing.
class GlWindow {
 public:
  /// Opens the window and makes its context current.
  explicit GlWindow(const WindowSettings& settings);
  /// Closes the window (and GLFW with the last one).
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  /// The GLFW handle (for ImGui and custom callbacks).
  GLFWwindow* handle() const { return window_; }
  /// Framebuffer size in pixels (may differ from the window size on HiDPI screens).
  Viewport framebufferSize() const;
  /// Window size in screen coordinates (what cursor positions are measured in).
  Viewport windowSize() const;
  /// True once the user asked to close.
  bool shouldClose() const;
  /// Presents the back buffer.
  void swapBuffers();
  /// Processes pending events (calls the handlers in events).
  void pollEvents();
  /// The GL_RENDERER string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;

  /// Input handlers, installed before ImGui so that ImGui's GLFW backend chains to them.
  WindowEvents events;

 private:
  GLFWwindow* window_ = nullptr;
};

/// An offscreen colour (RGBA8) + depth (24-bit) framebuffer. Needs a current context.
class OffscreenTarget {
 public:
  /// Creates the framebuffer; throws spheremesh::Error when it is incomplete.
  OffscreenTarget(int width, int height);
  /// Frees it.
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  /// Binds it for drawing and sets the GL viewport to its size.
  void bind() const;
  /// Binds the window's default framebuffer again.
  static void unbind();
  /// Its size.
  Viewport size() const { return {width_, height_}; }
  /// Reads back the colour, RGBA8, top row first.
  std::vector<uint8_t> readColor() const;
  /// Reads back the depth buffer as window depth in [0, 1], top row first.
  std::vector<float> readDepth() const;

 private:
  int width_ = 0, height_ = 0;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

/// Sets the GL viewport to @p viewport and clears colour (to @p color) and depth: the start of
/// every frame, so programs need no GL calls of their own.
void clearViewport(const Viewport& viewport, glm::vec4 color);

/// Writes @p rgba (width * height * 4 bytes, top row first) to @p path as PNG, atomically;
/// throws spheremesh::Error naming the path on failure.
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);

/// Box-filters @p rgba (width * height, RGBA8) down by an integer @p factor in each direction:
/// the cheap supersampling used for smooth screenshots.
std::vector<uint8_t> downsample(const std::vector<uint8_t>& rgba, int width, int height,
                                int factor);

}  // namespace spheremesh::viewer
