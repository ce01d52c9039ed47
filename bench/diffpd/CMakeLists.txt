# diffpd_rollout: issue #25's side-by-side figure against DiffPD's C++ core. Built only when the user points
# FLING_DIFFPD_DIR at a DiffPD source tree (github.com/mit-gfx/diff_pd_public) whose core library is built
# outside this repository (bench/diffpd/README.md); never part of `make` or `make test`.
find_library(FLING_DIFFPD_LIBRARY diff_pd_core
             HINTS ${FLING_DIFFPD_DIR}/cpp/build ${FLING_DIFFPD_DIR}/build ${FLING_DIFFPD_DIR}
             DOC "DiffPD's libdiff_pd_core.so")
if(NOT FLING_DIFFPD_LIBRARY OR NOT EXISTS ${FLING_DIFFPD_DIR}/cpp/core/include/fem/tet_deformable.h)
  message(FATAL_ERROR "FLING_DIFFPD_DIR=${FLING_DIFFPD_DIR}: needs cpp/core/include/ and a built libdiff_pd_core "
                      "(set FLING_DIFFPD_LIBRARY to it)")
endif()
find_package(OpenMP REQUIRED)
add_executable(diffpd_rollout diffpd_rollout.cpp)
target_include_directories(diffpd_rollout SYSTEM PRIVATE ${FLING_DIFFPD_DIR}/cpp/core/include)
target_include_directories(diffpd_rollout PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(diffpd_rollout PRIVATE fling ${FLING_DIFFPD_LIBRARY} OpenMP::OpenMP_CXX)
message(STATUS "diffpd_rollout against ${FLING_DIFFPD_LIBRARY}")
