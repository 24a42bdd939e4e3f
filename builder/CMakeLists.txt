# The builder: triangle mesh in, sphere-mesh out (SQEM collapse and beyond).
# OpenMesh is private: no OpenMesh type appears in a public header.
file(GLOB builder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spheremesh_builder ${builder_sources})
add_library(SphereMesh::builder ALIAS spheremesh_builder)
set_target_properties(spheremesh_builder PROPERTIES EXPORT_NAME builder OUTPUT_NAME spheremesh_builder)
target_include_directories(spheremesh_builder PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(spheremesh_builder PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spheremesh_builder PUBLIC SphereMesh::runtime PRIVATE OpenMeshCore OpenMeshTools)
# OpenMesh's headers use M_PI and friends.
target_compile_definitions(spheremesh_builder PRIVATE _USE_MATH_DEFINES)

install(TARGETS spheremesh_builder EXPORT SphereMeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/spheremesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The spheremesh command-line tool (one source file per subcommand group).
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
if(tool_sources)
  add_executable(spheremesh ${tool_sources})
  target_link_libraries(spheremesh PRIVATE SphereMesh::builder)
  install(TARGETS spheremesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
