#include "spheremesh/viewer/window.h"

#include <cstdlib>
#include <cstring>
#include <string>

#include "gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <stb_image_write.h>

#include "spheremesh/error.h"
#include "spheremesh/file_util.h"

namespace spheremesh::viewer {

namespace {

int gWindows = 0;
std::string gLastGlfwError;

void onGlfwError(int, const char* description) {
  gLastGlfwError = description;
}

GlWindow* owner(GLFWwindow* w) {
  return static_cast<GlWindow*>(glfwGetWindowUserPointer(w));
}

}  // namespace

GlWindow::GlWindow(const WindowSettings& settings) {
  if (gWindows == 0) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
      throw Error("cannot open a window: no display (DISPLAY is not set; try xvfb-run -a)");
    glfwSetErrorCallback(onGlfwError);
    gLastGlfwError.clear();
    if (!glfwInit()) throw Error("cannot open a window: no display (" + gLastGlfwError + ")");
  }
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, settings.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, settings.samples);
  gLastGlfwError.clear();
  window_ =
      glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr, nullptr);
  if (!window_) {
    if (gWindows == 0) glfwTerminate();
    throw Error("cannot create an OpenGL 3.3 core context: " +
                (gLastGlfwError.empty() ? std::string("unknown GLFW error") : gLastGlfwError));
  }
  ++gWindows;
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(settings.vsync ? 1 : 0);
  glfwSetWindowUserPointer(window_, this);
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
    if (owner(w)->events.mouseButton) owner(w)->events.mouseButton(button, action, mods);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    if (owner(w)->events.cursor) owner(w)->events.cursor(x, y);
  });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double dx, double dy) {
    if (owner(w)->events.scroll) owner(w)->events.scroll(dx, dy);
  });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    if (owner(w)->events.key) owner(w)->events.key(key, action, mods);
  });
  if (settings.samples > 0) glEnable(GL_MULTISAMPLE);
}

GlWindow::~GlWindow() {
  glfwDestroyWindow(window_);
  if (--gWindows == 0) glfwTerminate();
}

Viewport GlWindow::framebufferSize() const {
  Viewport v;
  glfwGetFramebufferSize(window_, &v.width, &v.height);
  if (v.width < 1) v.width = 1;
  if (v.height < 1) v.height = 1;
  return v;
}

Viewport GlWindow::windowSize() const {
  Viewport v;
  glfwGetWindowSize(window_, &v.width, &v.height);
  if (v.width < 1) v.width = 1;
  if (v.height < 1) v.height = 1;
  return v;
}

bool GlWindow::shouldClose() const {
  return glfwWindowShouldClose(window_);
}
void GlWindow::swapBuffers() {
  glfwSwapBuffers(window_);
}
void GlWindow::pollEvents() {
  glfwPollEvents();
}

std::string GlWindow::renderer() const {
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error("offscreen framebuffer " + std::to_string(width) + "x" + std::to_string(height) +
                " is incomplete (status 0x" + std::to_string(status) + ")");
}

OffscreenTarget::~OffscreenTarget() {
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
  glDeleteFramebuffers(1, &fbo_);
}

void OffscreenTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void OffscreenTarget::unbind() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

std::vector<uint8_t> OffscreenTarget::readColor() const {
  std::vector<uint8_t> rows(size_t(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // GL's first row is the bottom one.
  std::vector<uint8_t> out(rows.size());
  size_t stride = size_t(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&out[size_t(y) * stride], &rows[size_t(height_ - 1 - y) * stride], stride);
  return out;
}

std::vector<float> OffscreenTarget::readDepth() const {
  std::vector<float> rows(size_t(width_) * height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, rows.data());
  std::vector<float> out(rows.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(&out[size_t(y) * width_], &rows[size_t(height_ - 1 - y) * width_],
                size_t(width_) * sizeof(float));
  return out;
}

void clearViewport(const Viewport& viewport, glm::vec4 color) {
  glViewport(0, 0, viewport.width, viewport.height);
  glDepthMask(GL_TRUE);
  glClearColor(color.r, color.g, color.b, color.a);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, width, height, 4, rgba.data(), width * 4))
    throw Error(path + ": cannot encode PNG");
  writeFileAtomically(path, bytes);
}

std::vector<uint8_t> downsample(const std::vector<uint8_t>& rgba, int width, int height,
                                int factor) {
  if (factor <= 1) return rgba;
  int w = width / factor, h = height / factor;
  std::vector<uint8_t> out(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) {
        unsigned sum = 0;
        for (int j = 0; j < factor; ++j)
          for (int i = 0; i < factor; ++i)
            sum += rgba[(size_t(y * factor + j) * width + size_t(x * factor + i)) * 4 + c];
        out[(size_t(y) * w + x) * 4 + c] = uint8_t((sum + factor * factor / 2) / (factor * factor));
      }
  return out;
}

}  // namespace spheremesh::viewer
