# A separate project that uses the installed dpb package, as a downstream user would.
cmake_minimum_required(VERSION 3.25)
project(dpb_consumer LANGUAGES CXX)
find_package(dpb 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dpb::dpb)

# Pools from .npz files, when the package was built with dpb::pool_files (libzip).
if(TARGET dpb::pool_files)
  add_executable(pool_consumer pool_consumer.cpp)
  target_link_libraries(pool_consumer PRIVATE dpb::pool_files)
endif()
