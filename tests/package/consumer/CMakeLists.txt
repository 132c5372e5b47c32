# A project of a user's own, built against an installed rotpatch (tests/package/check_package.sh).
cmake_minimum_required(VERSION 3.22)
project(rotpatch_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rotpatch 0.1 REQUIRED)
foreach(t rotpatch::geometry rotpatch::fabrication rotpatch::exporters)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "the rotpatch package has no target ${t}")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rotpatch::exporters)
