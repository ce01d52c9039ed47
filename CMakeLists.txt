cmake_minimum_required(VERSION 3.20)
project(fling VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)

option(FLING_BUILD_TESTS "Build the test suite" ON)
option(FLING_BUILD_BENCH "Build the benchmarks" ON)
option(FLING_BUILD_VIEWER "Bundle the browser viewer into fling (web/viewer; needs Node.js and npm)" ON)
option(FLING_BUILD_PYTHON "Build the Python module fling (pybind11 and numpy from Debian)" ON)
option(FLING_BUILD_FUZZ "Build the libFuzzer targets (fuzz/; needs clang; `make fuzz`)" OFF)
# The instruction set fling (and, through fling::fling's interface, everything built against it) is compiled
# for. The default is a portable baseline, so installed binaries and the Python package run on any x86-64 CPU
# of the last decade (AVX2 and FMA: Haswell, Zen and later); `native` tunes for the building machine only.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(fling_default_arch "x86-64-v3")
else()
  set(fling_default_arch "none")
endif()
set(FLING_ARCH "${fling_default_arch}" CACHE STRING
    "-march for fling and its consumers: x86-64-v3 (default, portable: AVX2 + FMA), native (this CPU only), x86-64 (SSE2, no FMA), any -march value, or none (the compiler's default)")
option(FLING_WITH_IPOPT "Build the direct-collocation solver on Ipopt (fling_ipopt, `fling solve --solver ipopt`)" ON)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(CHOLMOD REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(urdfdom REQUIRED CONFIG)
# TinyXML 2.6 (urdfdom's parser, Debian's libtinyxml-dev): robot/urdf_tree.cpp reads the joint tree with it first.
find_path(FLING_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(FLING_TINYXML_LIBRARY tinyxml REQUIRED)
if(FLING_WITH_IPOPT)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
endif()

# Warnings shared by every target of ours (IPC Toolkit style).
add_library(fling_warnings INTERFACE)
target_compile_options(fling_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-sign-compare)

# The library: every source under src/fling. Layers are folders; dependencies point one way
# (core <- mesh <- physics <- sim; core <- robot <- sim, for sim/control_derivatives only; scene/io see all
# below).
file(GLOB_RECURSE FLING_SOURCES CONFIGURE_DEPENDS src/fling/*.cpp)
# The Ipopt adapter is its own target, so only it sees Ipopt's headers and libraries; the transcription
# (opt/collocation/collocation_problem) is solver independent and stays in the library.
set(FLING_IPOPT_REGEX "/opt/collocation/ipopt_[^/]*\\.cpp$")
set(FLING_IPOPT_SOURCES ${FLING_SOURCES})
list(FILTER FLING_IPOPT_SOURCES INCLUDE REGEX "${FLING_IPOPT_REGEX}")
list(FILTER FLING_SOURCES EXCLUDE REGEX "${FLING_IPOPT_REGEX}")
# api/ (what the command line and Python call: solve or simulate a scene, its checks, summary.json, result
# folders, the viewer) sits on top of everything, Ipopt included: its own target.
set(FLING_API_SOURCES ${FLING_SOURCES})
list(FILTER FLING_API_SOURCES INCLUDE REGEX "/fling/api/")
list(FILTER FLING_SOURCES EXCLUDE REGEX "/fling/api/")
add_library(fling ${FLING_SOURCES})
add_library(fling::fling ALIAS fling)
target_include_directories(fling PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fling
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE CHOLMOD::CHOLMOD nlohmann_json::nlohmann_json urdfdom::urdfdom_model ${FLING_TINYXML_LIBRARY}
          $<BUILD_INTERFACE:fling_warnings>)
target_include_directories(fling SYSTEM PRIVATE ${FLING_TINYXML_INCLUDE_DIR})
set_target_properties(fling PROPERTIES POSITION_INDEPENDENT_CODE ON)
include(FlingArch)
fling_set_arch(fling "${FLING_ARCH}")
set_source_files_properties(src/fling/core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS FLING_VERSION="${PROJECT_VERSION}")

if(FLING_WITH_IPOPT)
  add_library(fling_ipopt ${FLING_IPOPT_SOURCES})
  add_library(fling::ipopt ALIAS fling_ipopt)
  target_link_libraries(fling_ipopt PUBLIC fling PRIVATE PkgConfig::IPOPT $<BUILD_INTERFACE:fling_warnings>)
  target_compile_definitions(fling_ipopt PUBLIC FLING_WITH_IPOPT)
  set_target_properties(fling_ipopt PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# The library's top layer (fling::api), with the browser viewer's bundled script embedded
# (cmake/FlingViewer.cmake), so every front end writes the same self-contained index.html.
include(FlingViewer)
add_library(fling_api ${FLING_API_SOURCES} ${FLING_VIEWER_SCRIPT_CPP})
add_library(fling::api ALIAS fling_api)
# The bundle is one ~0.6 MB string literal: more than the 64 KiB ISO C++ asks compilers to support, fine for GCC.
set_source_files_properties(${FLING_VIEWER_SCRIPT_CPP} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
target_link_libraries(fling_api PUBLIC fling PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:fling_warnings>)
if(FLING_WITH_IPOPT)
  target_link_libraries(fling_api PUBLIC fling_ipopt)
endif()
set_target_properties(fling_api PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command-line program (target name differs from the library's; the binary is `fling`): a shell over
# fling::api.
file(GLOB FLING_CLI_SOURCES CONFIGURE_DEPENDS apps/fling/*.cpp)
add_executable(fling_cli ${FLING_CLI_SOURCES})
set_target_properties(fling_cli PROPERTIES OUTPUT_NAME fling)
target_link_libraries(fling_cli PRIVATE fling_api CLI11::CLI11 nlohmann_json::nlohmann_json fling_warnings)

if(FLING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLING_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLING_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FLING_BUILD_TESTS OR FLING_BUILD_FUZZ)
  add_subdirectory(fuzz)  # the corpus replays (with the tests) and the libFuzzer targets (FLING_BUILD_FUZZ)
endif()

# Installation: headers, the libraries (fling::fling, fling::ipopt, fling::api), the CLI, the Python package
# (python/), the viewer bundle, the scenes and robots, and a CMake package so that find_package(fling) works.
set(FLING_INSTALL_TARGETS fling fling_api fling_cli)
if(FLING_WITH_IPOPT)
  list(APPEND FLING_INSTALL_TARGETS fling_ipopt)
  set_target_properties(fling_ipopt PROPERTIES EXPORT_NAME ipopt)
endif()
set_target_properties(fling_api PROPERTIES EXPORT_NAME api)
set_target_properties(fling_cli PROPERTIES EXPORT_NAME cli)
install(TARGETS ${FLING_INSTALL_TARGETS} EXPORT flingTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY src/fling DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY scenes robots DESTINATION ${CMAKE_INSTALL_DATADIR}/fling)
if(FLING_BUILD_VIEWER)
  install(FILES ${FLING_VIEWER_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/fling/viewer)
endif()

include(CMakePackageConfigHelpers)
set(FLING_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fling)
install(EXPORT flingTargets NAMESPACE fling:: DESTINATION ${FLING_CMAKE_DIR})
configure_package_config_file(cmake/flingConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/flingConfig.cmake
  INSTALL_DESTINATION ${FLING_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flingConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flingConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/flingConfigVersion.cmake
  cmake/FindCHOLMOD.cmake DESTINATION ${FLING_CMAKE_DIR})
