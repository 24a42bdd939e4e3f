# The viewer, in two layers so the GL-free part can be unit-tested without a display:
#   spheremesh_viewer_core (SphereMesh::viewer_core): camera, impostor placement, sampling of
#     interpolated spheres, picking, colour map, point-cloud and fallback mesh readers.
#   spheremesh_viewer (SphereMesh::viewer): the GL 3.3 renderers, window, offscreen target,
#     ImGui layer; what the editor and the demos link.

file(GLOB viewer_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(spheremesh_viewer_core STATIC ${viewer_core_sources})
add_library(SphereMesh::viewer_core ALIAS spheremesh_viewer_core)
target_include_directories(spheremesh_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spheremesh_viewer_core PUBLIC SphereMesh::runtime)

# Triangle-mesh input goes through the builder's OpenMesh reader when it exists; until then (or
# in a build without the builder) a small OBJ/OFF reader of our own stands in.
if(TARGET SphereMesh::builder AND EXISTS ${CMAKE_SOURCE_DIR}/builder/include/spheremesh/mesh_input.h)
  target_link_libraries(spheremesh_viewer_core PRIVATE SphereMesh::builder)
  target_compile_definitions(spheremesh_viewer_core PRIVATE SPHEREMESH_VIEWER_HAS_MESH_INPUT=1)
endif()
# Likewise the sphere-mesh reader, which is being written beside this.
if(EXISTS ${CMAKE_SOURCE_DIR}/runtime/src/sphere_mesh_io.cpp)
  target_compile_definitions(spheremesh_viewer_core PRIVATE SPHEREMESH_VIEWER_HAS_SPHERE_MESH_IO=1)
endif()

# Shaders are compiled into the binary so the programs run from any folder.
file(GLOB shader_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${CMAKE_SOURCE_DIR}/shaders -DOUT=${embedded}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)

find_package(PkgConfig REQUIRED)
# Debian's libstb-dev: headers in /usr/include/stb, the implementations in libstb.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spheremesh_viewer STATIC ${viewer_sources} ${embedded})
add_library(SphereMesh::viewer ALIAS spheremesh_viewer)
target_include_directories(spheremesh_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spheremesh_viewer PUBLIC SphereMesh::viewer_core SphereMesh::runtime
                      OpenGL::GL glfw PkgConfig::IMGUI PRIVATE PkgConfig::STB)

# The GL-free unit tests (tests/test_viewer_*.cpp) are created by tests/CMakeLists.txt, which
# links only the runtime; once every directory is read, hand them the viewer core too. Without
# the GUI parts this never runs and those tests compile to a skip (they test __has_include).
function(spheremesh_link_viewer_tests)
  file(GLOB viewer_tests ${CMAKE_SOURCE_DIR}/tests/test_viewer_*.cpp)
  foreach(src ${viewer_tests})
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE SphereMesh::viewer_core)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL spheremesh_link_viewer_tests)
