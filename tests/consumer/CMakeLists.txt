# A project of a fling user: built against an installed fling by tests/consumer/run.sh (CTest install_consumer).
cmake_minimum_required(VERSION 3.20)
project(fling_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(fling 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fling::api)
target_compile_definitions(consumer PRIVATE FLING_DATA_DIR="${fling_DATA_DIR}")
