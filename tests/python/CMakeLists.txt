# pytest tests of the Python module (tests/python/test_*.py), one ctest entry per file, run by
# Debian's interpreter against the package in the build tree (<build>/python/dpb).
# reference.cpp is the C++ side of test_reference.py's bit-for-bit comparison.
add_executable(python_reference reference.cpp)
target_link_libraries(python_reference PRIVATE dpb::dpb dpb_warnings)

set(dpb_python_test_environment
    "PYTHONPATH=${DPB_PYTHON_PACKAGE_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "DPB_PYTHON_REFERENCE=$<TARGET_FILE:python_reference>"
    "DPB_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "DPB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The reproduction program is defined after the tests (examples/), so ask for the option, not
# the target; the generator expression resolves once every target exists.
if(DPB_BUILD_EXAMPLES)
  list(APPEND dpb_python_test_environment "DPB_REPRODUCE=$<TARGET_FILE:reproduce>")
endif()

file(GLOB dpb_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${dpb_python_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python:${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir ${CMAKE_CURRENT_SOURCE_DIR} ${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python:${name} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${dpb_python_test_environment}")
endforeach()
