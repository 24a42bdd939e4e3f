cmake_minimum_required(VERSION 3.25)
project(SphereMesh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Sphere-mesh collision proxies: builder, runtime, editor")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHEREMESH_BUILD_BUILDER "Build the builder library and the spheremesh CLI (needs OpenMesh)" ON)
option(SPHEREMESH_BUILD_GUI "Build the viewer, editor and windowed demos (needs OpenGL, GLFW, ImGui)" ON)
option(SPHEREMESH_BUILD_TESTS "Build the Google Test suite" ON)
option(SPHEREMESH_BUILD_BENCHMARKS "Build the Google Benchmark programs (Bullet as the peer)" ON)
option(SPHEREMESH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(SPHEREMESH_WERROR "Treat warnings as errors" OFF)
set(SPHEREMESH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_compile_options(-Wall -Wextra)
# GCC 12's -Wrestrict misfires inside libstdc++'s std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(SPHEREMESH_WERROR)
  add_compile_options(-Werror)
endif()
# Clang may compute a guarded float operation ahead of its guard (a division behind its test for
# zero), an exception the source never raises and that the tests' floating-point traps
# (tests/fp_traps.h) stop on; "maytrap" keeps it from adding such exceptions.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-ffp-exception-behavior=maytrap)
endif()
# GCC before 14 computes a vec3's x and y as two lanes of a four-lane register (its V2SF
# operations, from the basic-block vectoriser) and may fill the other two lanes from stack
# leftovers; a division there raises FE_INVALID when a leftover is a signalling NaN (GCC bug
# 110762). That is a spurious trap for a user who runs with FP exceptions enabled, and it failed
# our CI once (tests/test_fp_traps.cpp now reproduces it every time), so that vectoriser is off.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14)
  add_compile_options(-fno-tree-slp-vectorize)
endif()
if(SPHEREMESH_FUZZ)
  # Coverage instrumentation for every library the fuzz targets reach, not only the targets'
  # own files: without it libFuzzer mutates almost blind (coverage 25 instead of 1864).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SPHEREMESH_SANITIZE)
  add_compile_options(-fsanitize=${SPHEREMESH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SPHEREMESH_SANITIZE})
endif()

find_package(glm REQUIRED CONFIG)
find_package(TinyGLTF REQUIRED CONFIG)
if(SPHEREMESH_BUILD_BUILDER)
  find_package(OpenMesh REQUIRED CONFIG)
endif()

add_subdirectory(runtime)
if(SPHEREMESH_BUILD_BUILDER)
  add_subdirectory(builder)
  # The editor's model is GL-free: built with the builder, so its unit tests and its script
  # fuzzer run in the sanitizer and fuzz builds too, which leave the GUI out.
  add_subdirectory(editor/editor)
endif()
if(SPHEREMESH_BUILD_GUI)
  find_package(OpenGL)
  find_package(glfw3 CONFIG)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
  endif()
  if(OPENGL_FOUND AND glfw3_FOUND AND IMGUI_FOUND)
    foreach(dir editor demos)
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
      endif()
    endforeach()
  else()
    message(STATUS "GUI parts left out: OpenGL, glfw3 or imgui not found")
  endif()
endif()
if(SPHEREMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPHEREMESH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SPHEREMESH_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()

# Install and export: a game project does find_package(SphereMesh) and links
# SphereMesh::runtime (or SphereMesh::builder).
install(EXPORT SphereMeshTargets NAMESPACE SphereMesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SphereMesh)
configure_package_config_file(cmake/SphereMeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/SphereMeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SphereMesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/SphereMeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/SphereMeshConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/SphereMeshConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SphereMesh)
