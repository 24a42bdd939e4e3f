#pragma once
// Access to shaders/*.glsl, compiled into the library by embed_shaders.cmake.

namespace spheremesh::viewer {

// The source of shaders/<name> (e.g. "mesh.frag.glsl"), or nullptr when there is none.
const char* embeddedShader(const char* name);

}  // namespace spheremesh::viewer
