# The editor's GL-free model (SphereMesh::editor_core): document, operations, undo/redo,
# autosave, scripts, live figures. Needs the builder (collapse and SQEM); the window program
# spheremesh-edit (editor/edit_main.cpp) is a thin layer over it.
file(GLOB editor_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spheremesh_editor_core STATIC ${editor_core_sources})
add_library(SphereMesh::editor_core ALIAS spheremesh_editor_core)
target_include_directories(spheremesh_editor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(spheremesh_editor_core PUBLIC SphereMesh::builder SphereMesh::runtime
                      Threads::Threads)
