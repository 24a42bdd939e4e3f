# Google Benchmark programs, one file per hot path (bench_<path>.cpp), peers
# (Bullet) side by side in the same binary so ratios hold on a noisy machine.
find_package(benchmark REQUIRED CONFIG)
find_package(Bullet CONFIG)

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^bench_builder" AND NOT TARGET SphereMesh::builder)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE SphereMesh::runtime benchmark::benchmark)
  if(TARGET SphereMesh::builder)
    target_link_libraries(${name} PRIVATE SphereMesh::builder)
  endif()
  if(Bullet_FOUND OR BULLET_FOUND)
    target_include_directories(${name} PRIVATE ${BULLET_INCLUDE_DIRS} ${BULLET_INCLUDE_DIR})
    target_link_libraries(${name} PRIVATE ${BULLET_LIBRARIES})
    target_compile_definitions(${name} PRIVATE SPHEREMESH_HAVE_BULLET=1)
  endif()
  target_compile_definitions(${name} PRIVATE
    SPHEREMESH_SHARED_MESHES="${CMAKE_SOURCE_DIR}/../shared/meshes")
endforeach()
