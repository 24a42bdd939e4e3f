# One test file per concept (test_<concept>.cpp), each its own executable so a
# crash in one names its concept; globbed so that adding a concept adds a test.
find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  # Tests that exercise the builder say so by their name prefix (test_builder_*);
  # they are left out of a runtime-only build.
  if(name MATCHES "^test_builder" AND NOT TARGET SphereMesh::builder)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE SphereMesh::runtime GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/runtime/src)
  if(name MATCHES "^test_builder")
    target_link_libraries(${name} PRIVATE SphereMesh::builder)
  endif()
  target_compile_definitions(${name} PRIVATE
    SPHEREMESH_SHARED_MESHES="${CMAKE_SOURCE_DIR}/../shared/meshes"
    SPHEREMESH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
