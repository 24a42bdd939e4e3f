#pragma once
/// @file imgui_layer.h
/// Dear ImGui on a GlWindow (Debian's libimgui-dev 1.86: GLFW + OpenGL3 backends).

#include "spheremesh/viewer/window.h"

namespace spheremesh::viewer {

/// Creates the ImGui context and backends for @p window, and tears them down. One at a time.
class ImGuiLayer {
 public:
  /// Initialises ImGui for @p window (which must outlive this).
  explicit ImGuiLayer(GlWindow& window);
  /// Shuts ImGui down.
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  /// Starts a frame: call before any ImGui:: widget.
  void beginFrame();
  /// Renders the frame's widgets into the bound framebuffer.
  void endFrame();
  /// True when ImGui wants the mouse (the camera should ignore it).
  static bool wantsMouse();
  /// True when ImGui wants the keyboard.
  static bool wantsKeyboard();
};

}  // namespace spheremesh::viewer
