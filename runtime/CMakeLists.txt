# The runtime: what a game links. GLM is its only public dependency; tinygltf
# is private, used by the glTF reader and writer alone.
#
# Sources are globbed (CONFIGURE_DEPENDS) so that one file pair per concept can
# be added without editing this list; the folder is the list.
file(GLOB runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spheremesh_runtime ${runtime_sources})
add_library(SphereMesh::runtime ALIAS spheremesh_runtime)
set_target_properties(spheremesh_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME spheremesh_runtime)
target_include_directories(spheremesh_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(spheremesh_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spheremesh_runtime PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF)
target_compile_features(spheremesh_runtime PUBLIC cxx_std_20)

install(TARGETS spheremesh_runtime EXPORT SphereMeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/spheremesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Queries take square roots in their inner loops. With errno semantics GCC guards every inlined
# sqrtss with a compare and a libcall to sqrtf for negative input (only to set errno, which
# nothing here reads); -fno-math-errno drops the guard and lets loops vectorise to sqrtps.
# NaN and infinity results are unchanged (unlike -ffast-math, which validation relies on not
# having). Private: consumers' own flags are theirs to choose.
# -ffp-contract=off: no fused multiply-adds, even where the target has them (-march=native), so
# that the answers the tests pin bit for bit (the four-wide cone test against the scalar one, the
# wide and binary ray walks, the simulation's state hashes) stay the same on every x86-64 build.
# On the default target, which has no FMA, it changes nothing.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(spheremesh_runtime PRIVATE -fno-math-errno -ffp-contract=off)
endif()
