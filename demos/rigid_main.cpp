// spheremesh-rigid: sphere-mesh rigid bodies tumbling onto sphere-mesh scenery; in a window in
// real time, or headless (--headless --frames N [--screenshot out.png]).

#include "demo_app.h"

int main(int argc, char** argv) {
  return spheremesh::demo::runDemo(spheremesh::demo::Program::Rigid, argc, argv);
}
