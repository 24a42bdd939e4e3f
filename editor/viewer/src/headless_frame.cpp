#include "spheremesh/viewer/headless_frame.h"

namespace spheremesh::viewer {

namespace {

WindowSettings hiddenWindow(const ViewOptions& o, const std::string& title) {
  WindowSettings ws;
  ws.width = o.width;
  ws.height = o.height;
  ws.visible = false;
  ws.samples = 0;  // the offscreen target has no MSAA; supersampling smooths instead
  ws.vsync = false;
  ws.title = title;
  return ws;
}

}  // namespace

HeadlessFrame::HeadlessFrame(const ViewOptions& options, const std::string& title)
    : options_(options),
      window_(hiddenWindow(options, title)),
      target_(options.width * options.supersample, options.height * options.supersample) {}

std::vector<uint8_t> HeadlessFrame::readColor() const {
  const int ss = options_.supersample;
  return downsample(target_.readColor(), options_.width * ss, options_.height * ss, ss);
}

void HeadlessFrame::writeScreenshot() const {
  writePng(options_.screenshot, options_.width, options_.height, readColor());
}

}  // namespace spheremesh::viewer
