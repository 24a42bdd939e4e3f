# A tiny game project that uses the installed package the way users will:
# find_package(SphereMesh) and link one target.
cmake_minimum_required(VERSION 3.25)
project(SphereMeshConsumer LANGUAGES CXX)
find_package(SphereMesh REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE SphereMesh::runtime)
