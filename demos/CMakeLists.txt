# The simulation demos (added by the root CMakeLists when OpenGL, GLFW and ImGui are found). The
# scenes themselves are GL-free (scenes.h), shared with tests/test_determinism.cpp and
# benchmarks/bench_simulation.cpp. `spheremesh cloth ...` and `spheremesh rigid ...` run these
# from the folder of the `spheremesh` binary, hence the shared output folder.
add_library(spheremesh_demo_app STATIC demo_app.cpp)
target_link_libraries(spheremesh_demo_app PUBLIC SphereMesh::viewer SphereMesh::runtime)

foreach(demo cloth rigid)
  add_executable(spheremesh-${demo} ${demo}_main.cpp)
  target_link_libraries(spheremesh-${demo} PRIVATE spheremesh_demo_app)
  set_target_properties(spheremesh-${demo} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/builder)
  install(TARGETS spheremesh-${demo} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
