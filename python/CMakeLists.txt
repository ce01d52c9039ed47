# The Python module: the package fling/ (pure Python, fling/__init__.py) around the extension fling._fling
# (pybind11 over fling::api), built into <build>/python/fling so tests and examples run from the build tree
# (PYTHONPATH=<build>/python) and installed into Python's dist-packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's Python: its numpy and pybind11 are the ones we use
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(FLING_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/fling)
# NO_EXTRAS: no link-time optimization of the whole library into the module (minutes of linking for nothing).
pybind11_add_module(fling_python MODULE NO_EXTRAS fling_module.cpp)
set_target_properties(fling_python PROPERTIES OUTPUT_NAME _fling LIBRARY_OUTPUT_DIRECTORY ${FLING_PYTHON_PACKAGE}
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(fling_python PRIVATE fling_api fling_warnings)

set(FLING_PYTHON_FILES __init__.py _fling.pyi py.typed)
foreach(f ${FLING_PYTHON_FILES})
  add_custom_command(TARGET fling_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/fling/${f} ${FLING_PYTHON_PACKAGE}/${f})
endforeach()

set(FLING_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the fling package, relative to the prefix (Debian's python3 looks in /usr/local/lib/python3.X/dist-packages)")
install(TARGETS fling_python LIBRARY DESTINATION ${FLING_PYTHON_INSTALL_DIR}/fling)
foreach(f ${FLING_PYTHON_FILES})
  install(FILES fling/${f} DESTINATION ${FLING_PYTHON_INSTALL_DIR}/fling)
endforeach()

if(FLING_BUILD_TESTS)
  # pytest over python/tests and the examples (label "python").
  add_test(NAME python_api COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_api PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FLING_CLI=$<TARGET_FILE:fling_cli>;FLING_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()
