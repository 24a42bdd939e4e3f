#include "spheremesh/viewer/view_options.h"

#include <glm/ext/quaternion_trigonometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

namespace spheremesh::viewer {

const char* const kViewOptionsUsage =
    "  --yaw/--pitch DEG view direction, degrees\n"
    "  --zoom F          camera distance factor after fitting (< 1 zooms in)\n"
    "  --width/--height  window or screenshot size, pixels (16 to 8192)\n"
    "  --supersample N   with --screenshot: render N x N larger and filter down (1 to 4)\n"
    "  --headless        no window: render offscreen (with --screenshot OUT.png) and exit\n";

glm::quat ViewOptions::orientation() const {
  return glm::angleAxis(glm::radians(yaw), glm::vec3(0, 1, 0)) *
         glm::angleAxis(glm::radians(pitch), glm::vec3(1, 0, 0));
}

void ViewOptions::frame(Camera& camera, const Bounds& bounds, float aspect) const {
  camera.orientation = orientation();
  camera.fit(bounds, aspect);
  camera.distance *= zoom;
}

bool parseViewOption(ViewOptions& o, int argc, char** argv, int& i) {
  const std::string a = argv[i];
  auto value = [&]() -> std::string_view {
    if (i + 1 >= argc) throw OptionError(a + " needs a value");
    return argv[++i];
  };
  if (a == "--yaw")
    o.yaw = parseNumber(a, value(), -3600.0f, 3600.0f);
  else if (a == "--pitch")
    o.pitch = parseNumber(a, value(), -90.0f, 90.0f);
  else if (a == "--zoom")
    o.zoom = parseNumber(a, value(), 1e-3f, 1e3f);
  else if (a == "--width")
    o.width = parseNumber(a, value(), 16, 8192);
  else if (a == "--height")
    o.height = parseNumber(a, value(), 16, 8192);
  else if (a == "--supersample" && o.maxSupersample > 1)
    o.supersample = parseNumber(a, value(), 1, o.maxSupersample);
  else if (a == "--headless")
    o.headless = true;
  else if (a == "--screenshot")
    o.screenshot = std::string(value());
  else
    return false;
  return true;
}

void checkViewOptions(const ViewOptions& o) {
  if (!o.screenshot.empty() && !o.headless) throw OptionError("--screenshot needs --headless");
}

}  // namespace spheremesh::viewer
