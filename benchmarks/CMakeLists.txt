# Google Benchmark programs, one file per hot path (bench_<path>.cpp), peers
# (Bullet) side by side in the same binary so ratios hold on a noisy machine.
find_package(benchmark REQUIRED CONFIG)
# Debian's BulletConfig.cmake gives paths relative to BULLET_ROOT_DIR and plain
# library names; make them absolute here.
find_package(Bullet CONFIG)
if(BULLET_FOUND)
  set(bullet_include ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
  set(bullet_libs "")
  # The collision peers need the last three, the soft-body cloth peer BulletSoftBody too (the
  # config also lists libraries Debian leaves out).
  foreach(lib BulletSoftBody BulletDynamics BulletCollision LinearMath)
    find_library(bullet_${lib} ${lib} HINTS ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS} REQUIRED)
    list(APPEND bullet_libs ${bullet_${lib}})
  endforeach()
endif()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^bench_builder" AND NOT TARGET SphereMesh::builder)
    continue()
  endif()
  # The viewer's frame times need the GUI parts (and the builder for their sphere-meshes).
  if(name STREQUAL "bench_viewer" AND NOT (TARGET SphereMesh::viewer AND TARGET SphereMesh::builder))
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE SphereMesh::runtime benchmark::benchmark)
  if(TARGET SphereMesh::builder)
    target_link_libraries(${name} PRIVATE SphereMesh::builder)
  endif()
  if(BULLET_FOUND)
    target_include_directories(${name} SYSTEM PRIVATE ${bullet_include})
    target_link_libraries(${name} PRIVATE ${bullet_libs})
    target_compile_definitions(${name} PRIVATE SPHEREMESH_HAVE_BULLET=1)
  endif()
  target_compile_definitions(${name} PRIVATE
    SPHEREMESH_SHARED_MESHES="${CMAKE_SOURCE_DIR}/../shared/meshes")
  if(name STREQUAL "bench_viewer")
    target_link_libraries(${name} PRIVATE SphereMesh::viewer)
    target_compile_definitions(${name} PRIVATE SPHEREMESH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endforeach()
