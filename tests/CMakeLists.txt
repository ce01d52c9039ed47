find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: every *_test.cpp outside validation/. Physics validation against analytic truth is its own
# binary with the CTest label "validation".
file(GLOB_RECURSE FLING_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER FLING_UNIT_TESTS EXCLUDE REGEX "/validation/")
if(NOT FLING_WITH_IPOPT)
  list(FILTER FLING_UNIT_TESTS EXCLUDE REGEX "/ipopt_[^/]*_test\\.cpp$")
endif()
file(GLOB_RECURSE FLING_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
file(GLOB_RECURSE FLING_VALIDATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*_test.cpp)
# Only the test sources whose path under tests/ matches this regex (`make sanitize-ci`: CI's sanitized build
# compiles the input-facing tests only, the whole sanitized suite does not fit its time). Empty: every test.
set(FLING_TEST_SOURCES_REGEX "" CACHE STRING "Build only the tests/ sources whose relative path matches this regex")
if(FLING_TEST_SOURCES_REGEX)
  foreach(list_name FLING_UNIT_TESTS FLING_VALIDATION_TESTS)
    set(kept)
    foreach(source ${${list_name}})
      file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
      if(relative MATCHES "${FLING_TEST_SOURCES_REGEX}")
        list(APPEND kept ${source})
      endif()
    endforeach()
    set(${list_name} ${kept})
  endforeach()
  if(NOT FLING_UNIT_TESTS)
    message(FATAL_ERROR "FLING_TEST_SOURCES_REGEX '${FLING_TEST_SOURCES_REGEX}' matches no unit test source")
  endif()
endif()

add_library(fling_test_support STATIC ${FLING_TEST_SUPPORT} )
target_include_directories(fling_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fling_test_support PUBLIC fling GTest::gtest fling_warnings)
# Tests find the repository's scenes and data through it (the library itself never does).
target_compile_definitions(fling_test_support PUBLIC FLING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fling_tests ${FLING_UNIT_TESTS})
target_link_libraries(fling_tests PRIVATE fling_test_support fling_api GTest::gtest_main nlohmann_json::nlohmann_json)
if(FLING_WITH_IPOPT)
  target_link_libraries(fling_tests PRIVATE fling_ipopt)
endif()
target_compile_definitions(fling_tests PRIVATE FLING_CLI_PATH="$<TARGET_FILE:fling_cli>")
# tests/io/c3d_reader_test.cpp runs tests/support/c3d_writer.py (the standard library only) for its C3D files.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
target_compile_definitions(fling_tests PRIVATE FLING_PYTHON3="${Python3_EXECUTABLE}")
add_dependencies(fling_tests fling_cli)
gtest_discover_tests(fling_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# KDL (orocos_kdl + kdl_parser) is the independent reference for the robot kinematics, in the tests only.
# kdl_parser's CMake config and .pc file pull in ROS (ament, pluginlib), so its library is found directly.
find_package(orocos_kdl REQUIRED CONFIG)
find_library(FLING_OROCOS_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl REQUIRED)
find_library(FLING_KDL_PARSER_LIBRARY NAMES kdl_parser REQUIRED)
find_path(FLING_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
target_include_directories(fling_tests SYSTEM PRIVATE ${FLING_KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(fling_tests PRIVATE ${FLING_KDL_PARSER_LIBRARY} ${FLING_OROCOS_KDL_LIBRARY})

if(FLING_VALIDATION_TESTS)
  add_executable(fling_validation_tests ${FLING_VALIDATION_TESTS})
  target_link_libraries(fling_validation_tests PRIVATE fling_test_support GTest::gtest_main)
  gtest_discover_tests(fling_validation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validation)
endif()

# The browser viewer end to end (label "browser"): `fling solve` writes a result folder (the fixture), then
# headless Chromium opens its index.html (web/viewer/test/e2e.mjs, playwright-core) and `fling render`
# takes a picture of it. Needs Debian's chromium (scripts/install-deps.sh) and the npm packages (built).
if(FLING_BUILD_VIEWER)
  # A solved `scene` in viewer_e2e<suffix>/ (fixture viewer_result<suffix>) and e2e.mjs on its page.
  function(fling_viewer_e2e suffix scene)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/viewer_e2e${suffix})
    add_test(NAME viewer_result_folder${suffix}
      COMMAND fling_cli solve ${PROJECT_SOURCE_DIR}/scenes/${scene}.json --quiet --out ${dir})
    set_tests_properties(viewer_result_folder${suffix} PROPERTIES FIXTURES_SETUP viewer_result${suffix} LABELS browser)
    add_test(NAME viewer_e2e${suffix} COMMAND ${FLING_NODE} ${PROJECT_SOURCE_DIR}/web/viewer/test/e2e.mjs ${dir} ${dir}/e2e.png)
    set_tests_properties(viewer_e2e${suffix} PROPERTIES FIXTURES_REQUIRED viewer_result${suffix} LABELS browser TIMEOUT 300)
  endfunction()
  fling_viewer_e2e("" whip_1)
  fling_viewer_e2e(_pendulum pendulum_hit_1)  # a point mass on a cable: a ball and the cable line, no surface

  set(FLING_VIEWER_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/viewer_e2e)
  add_test(NAME viewer_render
    COMMAND fling_cli render ${FLING_VIEWER_TEST_DIR} --frames 0,20,40 --width 800 --height 500
            --out ${FLING_VIEWER_TEST_DIR}/render.png)
  add_test(NAME viewer_render_convergence
    COMMAND fling_cli render ${FLING_VIEWER_TEST_DIR} --convergence --width 640 --height 400
            --out ${FLING_VIEWER_TEST_DIR}/convergence.png)
  set_tests_properties(viewer_render viewer_render_convergence PROPERTIES
    FIXTURES_REQUIRED viewer_result LABELS browser TIMEOUT 300)
endif()

# find_package(fling) from an installed tree: tests/consumer built against `cmake --install` into a scratch prefix.
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "PYTHON=${Python_EXECUTABLE}")
