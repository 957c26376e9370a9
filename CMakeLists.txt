cmake_minimum_required(VERSION 3.25)
project(dpb VERSION 0.1.0 DESCRIPTION "Discounted preference bandits for time-varying preferences"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(DPB_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(DPB_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(DPB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(DPB_WITH_TOSSER "Build the Tosser environment (needs MuJoCo)" ON)
option(DPB_WITH_AVOIDING "Build the Avoiding environment (needs OMPL, CGAL, Embree)" ON)
option(DPB_SANITIZE "Build the test suites under AddressSanitizer and UBSan (no examples, benchmarks or property tests)" OFF)
option(DPB_WERROR "Treat warnings in dpb's own code as errors" OFF)
option(DPB_NATIVE "Compile tests, examples and benchmarks with -march=native" OFF)
option(DPB_WITH_STUDY "Build dpb-study, the user-study program (needs SQLite, nlohmann-json, CLI11)" ON)
option(DPB_WITH_PYTHON "Build the Python module dpb (needs pybind11 and the Python headers; off when they are missing)" ON)
option(DPB_WITH_POOL_FILES "Build dpb::pool_files, pools from .npz files (needs libzip)" ON)
option(DPB_FUZZ "Build only the libFuzzer targets of tests/fuzz (needs clang; see scripts/fuzz)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

# The core: header-only, Eigen and Boost.Math only.
add_library(dpb INTERFACE)
add_library(dpb::dpb ALIAS dpb)
target_include_directories(dpb INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dpb INTERFACE cxx_std_20)
target_link_libraries(dpb INTERFACE Eigen3::Eigen Boost::headers)

# Warning flags for dpb's own tests, examples and benchmarks; never exported.
add_library(dpb_warnings INTERFACE)
target_compile_options(dpb_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${DPB_WERROR}>:-Werror>)
# -march=native on an AVX-512 machine: GCC 12 reports, inside its own avx512fintrin.h as inlined
# into Eigen's kernels, -W(maybe-)uninitialized on the deliberately undefined merge operand of
# _mm512_undefined_* (GCC bug 105593, fixed in GCC 13) and -Warray-bounds on Eigen's masked
# 8-lane loads of 2- and 3-element vectors. None is about dpb's code, so they are silenced in the
# native build only; the default build keeps all three.
target_compile_options(dpb_warnings INTERFACE
  $<$<BOOL:${DPB_NATIVE}>:-march=native -Wno-maybe-uninitialized -Wno-uninitialized -Wno-array-bounds>)

# Targets that the package exports, and the dependencies its config must find again.
set(DPB_EXPORTED_TARGETS dpb)
set(DPB_CONFIG_DEPENDENCIES "find_dependency(Eigen3 3.4 NO_MODULE)\nfind_dependency(Boost 1.74)\n")

# The environments, each its own target so heavy dependencies stay out of dpb::dpb.
include(cmake/driver.cmake)
if(DPB_WITH_TOSSER)
  include(cmake/tosser.cmake)
endif()
if(DPB_WITH_AVOIDING)
  include(cmake/avoiding.cmake)
endif()
if(DPB_WITH_POOL_FILES)
  include(cmake/pool_files.cmake)
endif()

if(DPB_WITH_STUDY AND NOT DPB_FUZZ)
  include(cmake/study.cmake)
endif()

# The Python module: on when pybind11 and the Python headers are found (never in the sanitizer or
# fuzz builds). Debian's interpreter is preferred to any other python3 on PATH.
if(DPB_WITH_PYTHON AND NOT DPB_SANITIZE AND NOT DPB_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    include(cmake/python.cmake)
  else()
    message(STATUS "dpb: the Python module is not built (pybind11 or the Python headers are missing)")
  endif()
endif()

if(DPB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(DPB_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  if(DPB_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(DPB_BUILD_EXAMPLES AND NOT DPB_SANITIZE)
    add_subdirectory(examples)
  endif()
  if(DPB_BUILD_BENCHMARKS AND NOT DPB_SANITIZE)
    add_subdirectory(bench)
  endif()
endif()

# Installation and the package config: find_package(dpb 0.1 CONFIG REQUIRED).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${DPB_EXPORTED_TARGETS} EXPORT dpbTargets)
install(EXPORT dpbTargets NAMESPACE dpb:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/dpb)
string(REPLACE "\\n" "\n" DPB_CONFIG_DEPENDENCIES "${DPB_CONFIG_DEPENDENCIES}")
configure_package_config_file(cmake/dpbConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/dpbConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/dpb)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dpbConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dpbConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/dpbConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/dpb)
