find_package(benchmark REQUIRED)
file(GLOB FLING_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${FLING_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fling benchmark::benchmark fling_warnings)
  target_compile_definitions(${name} PRIVATE FLING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The solver figures (Figs. 3, 5, 8, 9) as CSV: a plain program, run by run.sh, never by ctest.
file(GLOB FLING_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
add_executable(fling_sweep ${FLING_SWEEP_SOURCES})
target_link_libraries(fling_sweep PRIVATE fling fling_warnings)
if(FLING_WITH_IPOPT)  # the option of the top-level CMakeLists (the target may be defined after us)
  target_link_libraries(fling_sweep PRIVATE fling_ipopt)
endif()
target_compile_definitions(fling_sweep PRIVATE FLING_BUILD_TYPE="${CMAKE_BUILD_TYPE}" FLING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Issue #25's ratio to DiffPD: only against an external DiffPD build (bench/diffpd/README.md).
set(FLING_DIFFPD_DIR "" CACHE PATH "DiffPD source tree with a built core library (optional; bench/diffpd/)")
if(FLING_DIFFPD_DIR)
  add_subdirectory(diffpd)
endif()
