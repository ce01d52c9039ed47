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

add_library(fling_test_support STATIC ${FLING_TEST_SUPPORT} )
target_include_directories(fling_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fling_test_support PUBLIC fling GTest::gtest fling_warnings)

add_executable(fling_tests ${FLING_UNIT_TESTS})
target_link_libraries(fling_tests PRIVATE fling_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
if(FLING_WITH_IPOPT)
  target_link_libraries(fling_tests PRIVATE fling_ipopt)
endif()
target_compile_definitions(fling_tests PRIVATE FLING_CLI_PATH="$<TARGET_FILE:fling_cli>")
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
