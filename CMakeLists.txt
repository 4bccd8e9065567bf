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

# Only what a program uses is loaded: a library that no object references
# is not recorded as needed (the start-up cost of each is paid by every run).
add_link_options(LINKER:--as-needed)

# ---- the library: every src/LAYER/*.c but the command's src/cli and the
# drawing code (the plot module, below) ----
# One set of position-independent objects makes both libhgvopt.so.0 (target
# hgvopt) and libhgvopt.a (target hgvopt_static). -fno-semantic-interposition
# keeps calls inside the library inlinable, as in a non-PIC build.
set(HGV_LAYERS base model sim core problem io entry study api)
set(HGV_LIB_SOURCES "")
foreach(layer ${HGV_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${layer}/*.c)
  list(APPEND HGV_LIB_SOURCES ${layer_sources})
endforeach()
set(HGV_PLOT_SOURCES ${CMAKE_SOURCE_DIR}/src/io/plot.c ${CMAKE_SOURCE_DIR}/src/study/plot_study.c)
list(REMOVE_ITEM HGV_LIB_SOURCES ${HGV_PLOT_SOURCES} ${CMAKE_SOURCE_DIR}/src/io/plot_module.c)
add_library(hgvopt_objects OBJECT ${HGV_LIB_SOURCES})
set_target_properties(hgvopt_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hgvopt_objects PRIVATE -fno-semantic-interposition)
endif()
target_include_directories(hgvopt_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(hgvopt_objects PRIVATE PkgConfig::IPOPT PkgConfig::INIH PkgConfig::JANSSON)
# Where plot_load.c looks for the plot module when installed: from BINDIR
# (a program linked with the static library) and the absolute LIBDIR/hgvopt.
file(RELATIVE_PATH HGV_PLOT_FROM_BINDIR /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR}/hgvopt)
set_property(SOURCE ${CMAKE_SOURCE_DIR}/src/io/plot_load.c APPEND PROPERTY COMPILE_DEFINITIONS
  HGV_PLOT_FROM_BINDIR="${HGV_PLOT_FROM_BINDIR}" HGV_PLOT_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/hgvopt")
set(HGV_LIB_DEPS PkgConfig::IPOPT PkgConfig::INIH PkgConfig::JANSSON
    ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${CXSPARSE_LIBRARY} ${AMD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY}
    ${CMAKE_DL_LIBS} m)
# No public header includes a dependency's header: they are link-time only.
foreach(lib hgvopt hgvopt_static)
  if(lib STREQUAL "hgvopt")
    add_library(${lib} SHARED $<TARGET_OBJECTS:hgvopt_objects>)
    set_target_properties(${lib} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
  else()
    add_library(${lib} STATIC $<TARGET_OBJECTS:hgvopt_objects>)
    set_target_properties(${lib} PROPERTIES OUTPUT_NAME hgvopt)
  endif()
  target_include_directories(${lib}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${lib} PRIVATE ${HGV_LIB_DEPS} INTERFACE m)  # m: inline jet_ops.h
endforeach()
add_library(hgvopt::hgvopt ALIAS hgvopt)
add_library(hgvopt::hgvopt_static ALIAS hgvopt_static)

# ---- the plot module: plot.c and plot_study.c with PLplot, as
# hgvopt-plot.so, loaded by the library on the first figure (plot_module.h,
# plot_load.c). Every symbol but its table is hidden; the rest of hgvopt it
# takes from libhgvopt.so.0 (beside it in the build tree, one directory up
# when installed in LIBDIR/hgvopt). ----
add_library(hgvopt_plot_objects OBJECT ${HGV_PLOT_SOURCES})
set_target_properties(hgvopt_plot_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(hgvopt_plot_objects PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(hgvopt_plot_objects PRIVATE PkgConfig::PLPLOT PkgConfig::JANSSON)
add_library(hgvopt_plot MODULE $<TARGET_OBJECTS:hgvopt_plot_objects> ${CMAKE_SOURCE_DIR}/src/io/plot_module.c)
set_target_properties(hgvopt_plot PROPERTIES OUTPUT_NAME hgvopt-plot PREFIX "" C_VISIBILITY_PRESET hidden
  BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN/..")
target_include_directories(hgvopt_plot PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(hgvopt_plot PRIVATE hgvopt PkgConfig::PLPLOT PkgConfig::JANSSON m)
target_link_options(hgvopt_plot PRIVATE LINKER:--no-undefined)
install(TARGETS hgvopt_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hgvopt)

# ---- the command: src/cli/*.c ----
file(GLOB HGV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(hgvopt_cli ${HGV_CLI_SOURCES})
set_target_properties(hgvopt_cli PROPERTIES OUTPUT_NAME hgvopt)
target_include_directories(hgvopt_cli PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/src/cli)
target_link_libraries(hgvopt_cli PRIVATE hgvopt_static)
add_dependencies(hgvopt_cli hgvopt_plot)  # the commands that draw load it

install(TARGETS hgvopt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hgvopt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY problems/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hgvopt/problems)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hgvopt/data)

# ---- packaging: shared + static library, hgvopt.pc, CMake package config,
# Python package (cmake/, python/) ----
install(TARGETS hgvopt hgvopt_static EXPORT hgvoptTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(HGV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hgvopt)
install(EXPORT hgvoptTargets NAMESPACE hgvopt:: DESTINATION ${HGV_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/hgvoptConfig.cmake.in ${CMAKE_BINARY_DIR}/hgvoptConfig.cmake
  INSTALL_DESTINATION ${HGV_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hgvoptConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hgvoptConfig.cmake ${CMAKE_BINARY_DIR}/hgvoptConfigVersion.cmake
  DESTINATION ${HGV_CMAKE_DIR})
# pkg-config: SuiteSparse 5 has no .pc files, so its libraries go in
# Libs.private; the prefix is found from the .pc file's own place, so the
# installed tree can move.
set(HGV_PC_LIBS_PRIVATE "")
set(HGV_PC_LIBDIRS "")
foreach(path ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${CXSPARSE_LIBRARY} ${AMD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
  get_filename_component(dir ${path} DIRECTORY)
  get_filename_component(name ${path} NAME_WE)
  string(REGEX REPLACE "^lib" "" name ${name})
  if(NOT dir IN_LIST HGV_PC_LIBDIRS)
    list(APPEND HGV_PC_LIBDIRS ${dir})
    string(APPEND HGV_PC_LIBS_PRIVATE " -L${dir}")
  endif()
  string(APPEND HGV_PC_LIBS_PRIVATE " -l${name}")
endforeach()
file(RELATIVE_PATH HGV_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" HGV_PC_TO_PREFIX "${HGV_PC_TO_PREFIX}")
configure_file(cmake/hgvopt.pc.in ${CMAKE_BINARY_DIR}/hgvopt.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/hgvopt.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# Python: the hgvopt package, with the path from it to the shared library.
set(HGV_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Where the hgvopt Python package is installed, relative to the prefix")
file(RELATIVE_PATH HGV_PY_TO_LIB /${HGV_PYTHON_DIR}/hgvopt /${CMAKE_INSTALL_LIBDIR})
configure_file(cmake/_paths.py.in ${CMAKE_BINARY_DIR}/python/_paths.py @ONLY)
install(DIRECTORY python/hgvopt DESTINATION ${HGV_PYTHON_DIR} PATTERN __pycache__ EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/python/_paths.py DESTINATION ${HGV_PYTHON_DIR}/hgvopt)
# ---- end of packaging ----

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
  target_link_libraries(${name} PRIVATE hgvopt_static PkgConfig::CMOCKA)
  if(name STREQUAL "test_plot")  # the drawing code itself, not through the module
    target_link_libraries(${name} PRIVATE hgvopt_plot_objects PkgConfig::PLPLOT)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
file(GLOB HGV_E2E CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/e2e_*.sh)
foreach(src ${HGV_E2E})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${src} $<TARGET_FILE:hgvopt_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# ---- Python: tests/python/test_api.py over the built shared library -----
# The interpreter must import numpy (Debian's python3-numpy): the first of
# HGV_PYTHON, python3 on PATH and /usr/bin/python3 that does. Not under
# HGV_SANITIZE: an ASan library cannot be loaded into an uninstrumented python.
find_program(HGV_PYTHON_ON_PATH python3)
set(HGV_PYTHON "" CACHE FILEPATH "Python 3 with numpy for the Python test")
foreach(py ${HGV_PYTHON} ${HGV_PYTHON_ON_PATH} /usr/bin/python3)
  if(NOT HGV_PYTHON_NUMPY AND EXISTS ${py})
    execute_process(COMMAND ${py} -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(HGV_PYTHON_NUMPY ${py})
    endif()
  endif()
endforeach()
if(HGV_SANITIZE)
  message(STATUS "python_api test: off under HGV_SANITIZE")
elseif(NOT HGV_PYTHON_NUMPY)
  message(WARNING "no python3 with numpy (python3-numpy): the python_api test is not added")
else()
  add_test(NAME python_api COMMAND ${HGV_PYTHON_NUMPY} ${CMAKE_SOURCE_DIR}/tests/python/test_api.py)
  set_tests_properties(python_api PROPERTIES ENVIRONMENT
    "OMP_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_SOURCE_DIR}/python;HGVOPT_LIBRARY=$<TARGET_FILE:hgvopt>;HGV_CLI=$<TARGET_FILE:hgvopt_cli>;HGV_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()
# ---- end of Python ----

# ---- benchmarks: tests/bench/*.c, built, never run by ctest ----
file(GLOB HGV_BENCH CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/bench/*.c)
foreach(src ${HGV_BENCH})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE HGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                              HGV_CLI_PATH="$<TARGET_FILE:hgvopt_cli>")
  target_link_libraries(${name} PRIVATE hgvopt_static PkgConfig::JANSSON)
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
           ${SUITESPARSE_CONFIG_LIBRARY} ${CMAKE_DL_LIBS} m)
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
