# The editor side: the viewer library shared with the demos (editor/viewer/) and the
# `spheremesh-view` program. Added by the root CMakeLists only when OpenGL, GLFW and ImGui
# were found, so nothing here has to check for them again.
add_subdirectory(viewer)

# `spheremesh view ...` runs this program from the folder of the `spheremesh` binary, so the
# CLI itself never links GL; hence the shared output folder.
add_executable(spheremesh-view view_main.cpp)
target_link_libraries(spheremesh-view PRIVATE SphereMesh::viewer)
set_target_properties(spheremesh-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/builder)
install(TARGETS spheremesh-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Offscreen pixel and depth checks of the renderers (run under xvfb-run; exit 77 = skip when
# there is no display). tests/viewer/screenshot_test.sh runs it with the program smoke tests.
add_executable(spheremesh-viewer-glcheck viewer_gl_check.cpp)
target_link_libraries(spheremesh-viewer-glcheck PRIVATE SphereMesh::viewer)

# The editor (issue 8): its GL-free model in editor/editor/ (SphereMesh::editor_core, with the
# tests/test_editor_* unit tests; added by the root CMakeLists with the builder, GUI or not) and
# the program spheremesh-edit, beside `spheremesh` so that `spheremesh edit ...` runs it.
if(TARGET SphereMesh::editor_core)
  add_executable(spheremesh-edit edit_main.cpp)
  target_link_libraries(spheremesh-edit PRIVATE SphereMesh::editor_core SphereMesh::viewer)
  set_target_properties(spheremesh-edit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/builder)
  install(TARGETS spheremesh-edit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
