# The Python module `dpb` (src/python): pybind11 bindings over the same headers, as the extension
# `dpb._dpb` inside the pure-Python package src/python/dpb. `cmake --install` puts the package into
# DPB_PYTHON_INSTALL_DIR (relative to the install prefix; by default the interpreter's own
# site-packages below /usr/local), component `python`.
set(dpb_python_root ${PROJECT_SOURCE_DIR}/src/python)

# The directory, relative to CMAKE_INSTALL_PREFIX, where the interpreter looks for packages:
# the default scheme's platlib when it lies below the prefix (Debian: lib/python3.X/dist-packages
# for /usr/local), else the posix_prefix scheme's.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import os, sys, sysconfig\nprefix = os.path.abspath(sys.argv[1])\nplat = sysconfig.get_path('platlib')\nif os.path.commonpath([prefix, plat]) == prefix:\n    print(os.path.relpath(plat, prefix), end='')\nelse:\n    print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': prefix, 'base': prefix})[len(prefix) + 1:], end='')"
          ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE dpb_python_site RESULT_VARIABLE dpb_python_site_status)
if(NOT dpb_python_site_status EQUAL 0 OR dpb_python_site STREQUAL "")
  set(dpb_python_site lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(DPB_PYTHON_INSTALL_DIR ${dpb_python_site} CACHE STRING
    "Where `cmake --install` puts the Python package dpb, relative to the install prefix")

file(GLOB dpb_python_sources CONFIGURE_DEPENDS ${dpb_python_root}/*.cpp)
pybind11_add_module(dpb_python MODULE ${dpb_python_sources})
set_target_properties(dpb_python PROPERTIES OUTPUT_NAME _dpb
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python/dpb)
target_include_directories(dpb_python PRIVATE ${dpb_python_root})
# pybind11 links Release modules with -flto; let the link-time optimiser use the machine's cores.
target_link_options(dpb_python PRIVATE $<$<CONFIG:Release>:-flto=auto>)
target_link_libraries(dpb_python PRIVATE dpb::dpb dpb::driver dpb_warnings)
target_compile_definitions(dpb_python PRIVATE DPB_PYTHON_VERSION="${PROJECT_VERSION}")
if(TARGET dpb::tosser)
  target_link_libraries(dpb_python PRIVATE dpb::tosser)
  target_compile_definitions(dpb_python PRIVATE DPB_PYTHON_TOSSER)
endif()
if(TARGET dpb::avoiding)
  target_link_libraries(dpb_python PRIVATE dpb::avoiding)
  target_compile_definitions(dpb_python PRIVATE DPB_PYTHON_AVOIDING)
endif()

# The build tree holds an importable package too (build/<preset>/python/dpb), for the tests:
# the pure-Python files are copied next to the extension whenever they change.
file(GLOB dpb_python_files CONFIGURE_DEPENDS ${dpb_python_root}/dpb/*)
set(dpb_python_copies)
foreach(file ${dpb_python_files})
  get_filename_component(name ${file} NAME)
  set(copy ${CMAKE_CURRENT_BINARY_DIR}/python/dpb/${name})
  add_custom_command(OUTPUT ${copy} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${copy}
                     DEPENDS ${file} COMMENT "Copying dpb/${name} into the build tree's package")
  list(APPEND dpb_python_copies ${copy})
endforeach()
add_custom_target(dpb_python_files ALL DEPENDS ${dpb_python_copies})
add_dependencies(dpb_python dpb_python_files)
set(DPB_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/python)

install(TARGETS dpb_python LIBRARY DESTINATION ${DPB_PYTHON_INSTALL_DIR}/dpb COMPONENT python)
install(FILES ${dpb_python_files} DESTINATION ${DPB_PYTHON_INSTALL_DIR}/dpb COMPONENT python)
