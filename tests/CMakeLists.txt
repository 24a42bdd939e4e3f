# One test file per concept (test_<concept>.cpp), each its own executable so a
# crash in one names its concept; globbed so that adding a concept adds a test.
find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# Every test runs with floating-point exceptions trapped (gtest_fp_main.cpp, fp_traps.h).
add_library(spheremesh_test_main STATIC gtest_fp_main.cpp)
target_link_libraries(spheremesh_test_main PUBLIC GTest::gtest)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  # Tests that exercise the builder say so by their name prefix (test_builder_*);
  # they are left out of a runtime-only build.
  if(name MATCHES "^test_builder" AND NOT TARGET SphereMesh::builder)
    continue()
  endif()
  # Likewise the editor model's tests (test_editor_*), built whenever the builder is.
  if(name MATCHES "^test_editor" AND NOT TARGET SphereMesh::editor_core)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE SphereMesh::runtime spheremesh_test_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/runtime/src)
  if(name MATCHES "^test_builder")
    target_link_libraries(${name} PRIVATE SphereMesh::builder)
  endif()
  if(name MATCHES "^test_editor")
    target_link_libraries(${name} PRIVATE SphereMesh::editor_core)
  endif()
  target_compile_definitions(${name} PRIVATE
    SPHEREMESH_SHARED_MESHES="${CMAKE_SOURCE_DIR}/../shared/meshes"
    SPHEREMESH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# The installed package works for a consumer project (find_package + one target).
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/consumer-test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# The command-line tool: every subcommand's success and failure paths (one clear line, exit
# status, no partial output), driven by a shell script against the built binary.
if(TARGET spheremesh)
  add_test(NAME cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:spheremesh>
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/cli-test)
  set_tests_properties(cli PROPERTIES TIMEOUT 600)
endif()

# The viewer under a display: pixel/depth checks of the impostors and screenshots in every mode
# (tests/viewer/screenshot_test.sh runs itself under xvfb-run when no display is set; it exits
# 77, a skip, where no GL context can be had).
if(TARGET spheremesh-view)
  add_test(NAME viewer_screenshots
           COMMAND xvfb-run -a -s "-screen 0 1280x800x24" bash
                   ${CMAKE_CURRENT_SOURCE_DIR}/viewer/screenshot_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/viewer-test)
  set_tests_properties(viewer_screenshots PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# The editor: every script operation, file:line errors, recovery from the autosave, and
# screenshots under xvfb-run; and a foot session (automatic collapse from the builder's 64 spheres
# down to 14), which skips without the seed paper's meshes.
if(TARGET spheremesh-edit)
  add_test(NAME editor_program
           COMMAND xvfb-run -a -s "-screen 0 1280x800x24" bash
                   ${CMAKE_CURRENT_SOURCE_DIR}/editor/edit_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/editor-test)
  set_tests_properties(editor_program PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  add_test(NAME editor_foot_session
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor/foot_session.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/editor-foot)
  set_tests_properties(editor_foot_session PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
