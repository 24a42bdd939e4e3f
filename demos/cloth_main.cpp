// spheremesh-cloth: a cloth over a static sphere-mesh, or (--scene animated) over an animated
// one; in a window in real time, or headless (--headless --frames N [--screenshot out.png]).

#include "demo_app.h"

int main(int argc, char** argv) {
  return spheremesh::demo::runDemo(spheremesh::demo::Program::Cloth, argc, argv);
}
