# The examples as a project of their own, built against an installed
# hgvopt with find_package (CMAKE_PREFIX_PATH=PREFIX): .ci/examples.
cmake_minimum_required(VERSION 3.18)
project(hgvopt_examples LANGUAGES C)
find_package(hgvopt 0.1 REQUIRED)
foreach(example solve sweep simulate)
  add_executable(${example} ${example}.c)
  target_link_libraries(${example} PRIVATE hgvopt::hgvopt)
endforeach()
# the same program linked statically, to check the static target's dependencies
add_executable(solve_static solve.c)
target_link_libraries(solve_static PRIVATE hgvopt::hgvopt_static)
