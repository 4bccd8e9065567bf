cmake_minimum_required(VERSION 3.18)
project(hgvopt VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)

option(HGV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(HGV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

# SuiteSparse 5.x ships no CMake config: find it by header and library.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(CXSPARSE_LIBRARY cxsparse REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)

# ---- the library: every src/LAYER/*.c but the command's src/cli ----
set(HGV_LAYERS base model sim core problem io entry study)
set(HGV_LIB_SOURCES "")
foreach(layer ${HGV_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${layer}/*.c)
  list(APPEND HGV_LIB_SOURCES ${layer_sources})
endforeach()
add_library(hgvopt ${HGV_LIB_SOURCES})
target_include_directories(hgvopt
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(hgvopt
  PUBLIC PkgConfig::IPOPT PkgConfig::INIH PkgConfig::JANSSON
         ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${CXSPARSE_LIBRARY} ${AMD_LIBRARY}
         ${SUITESPARSE_CONFIG_LIBRARY} m)
target_link_libraries(hgvopt PRIVATE PkgConfig::PLPLOT)
set_target_properties(hgvopt PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# ---- the command: src/cli/*.c ----
file(GLOB HGV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(hgvopt_cli ${HGV_CLI_SOURCES})
set_target_properties(hgvopt_cli PROPERTIES OUTPUT_NAME hgvopt)
target_include_directories(hgvopt_cli PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/src/cli)
target_link_libraries(hgvopt_cli PRIVATE hgvopt)

install(TARGETS hgvopt hgvopt_cli
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/hgvopt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY problems/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hgvopt/problems)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hgvopt/data)

# ---- tests: every tests/test_*.c is a cmocka program; every tests/e2e_*.sh
# a shell test given the hgvopt binary and the source tree ----
enable_testing()
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
file(GLOB HGV_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${HGV_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE HGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE hgvopt PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
file(GLOB HGV_E2E CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/e2e_*.sh)
foreach(src ${HGV_E2E})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${src} $<TARGET_FILE:hgvopt_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# ---- benchmarks: tests/bench/*.c, built, never run by ctest ----
file(GLOB HGV_BENCH CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/bench/*.c)
foreach(src ${HGV_BENCH})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE HGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE hgvopt)
endforeach()

# ---- fuzzing (tests/fuzz, .ci/fuzz): HGV_FUZZ=ON, clang only --------------
# fuzz_problem is a libFuzzer target over the problem-file parser; it links
# its own copy of the library built with coverage instrumentation and ASan +
# UBSan, so HGV_FUZZ does not change libhgvopt or the other tests.
# ctest runs it for a bounded time as fuzz_problem_smoke.
option(HGV_FUZZ "Build the libFuzzer target fuzz_problem and the ctest fuzz_problem_smoke (clang only)" OFF)
set(HGV_FUZZ_SECONDS 60 CACHE STRING "Length of the fuzz_problem_smoke run [s]")
if(HGV_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HGV_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang-14")
  endif()
  set(HGV_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_library(hgvopt_fuzz STATIC ${HGV_LIB_SOURCES})
  target_include_directories(hgvopt_fuzz
    PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR})
  target_compile_options(hgvopt_fuzz PRIVATE -fsanitize=fuzzer-no-link ${HGV_FUZZ_FLAGS})
  target_link_libraries(hgvopt_fuzz  # as hgvopt's
    PUBLIC PkgConfig::IPOPT PkgConfig::INIH PkgConfig::JANSSON
           ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${CXSPARSE_LIBRARY} ${AMD_LIBRARY}
           ${SUITESPARSE_CONFIG_LIBRARY} m)
  target_link_libraries(hgvopt_fuzz PRIVATE PkgConfig::PLPLOT)  # plot.c needs <plplot.h>
  add_executable(fuzz_problem ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_problem.c)
  target_compile_options(fuzz_problem PRIVATE -fsanitize=fuzzer ${HGV_FUZZ_FLAGS})
  target_link_options(fuzz_problem PRIVATE -fsanitize=fuzzer ${HGV_FUZZ_FLAGS})
  target_link_libraries(fuzz_problem PRIVATE hgvopt_fuzz)
  # New inputs go to the scratch corpus in the build tree; the committed
  # seeds (tests/fuzz/corpus) are only read.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz-corpus ${CMAKE_BINARY_DIR}/fuzz-artifacts)
  add_test(NAME fuzz_problem_smoke
    COMMAND fuzz_problem -max_total_time=${HGV_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=5 -max_len=8192
            -print_final_stats=1 -dict=${CMAKE_SOURCE_DIR}/tests/fuzz/problem.dict
            -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-artifacts/
            ${CMAKE_BINARY_DIR}/fuzz-corpus ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus)
  math(EXPR HGV_FUZZ_TIMEOUT "${HGV_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_problem_smoke PROPERTIES TIMEOUT ${HGV_FUZZ_TIMEOUT}
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
# ---- end of fuzzing --------------------------------------------------------
