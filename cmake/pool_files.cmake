# dpb::pool_files — pools from .npz files (include/dpb/io/pool_file.hpp): the trajectory sets of
# the published code's ctrl_samples/*_features.npz and numpy.savez archives, read and written with
# libzip. Kept apart from dpb::dpb so that a user of the core never needs libzip.
#
# libzip is found through pkg-config: Debian's libzip-dev ships a CMake package config too, but it
# imports the programs zipcmp, zipmerge and ziptool, which live in other Debian packages, and
# stops with a fatal error when they are not installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DPB_LIBZIP REQUIRED IMPORTED_TARGET libzip>=1.0)
add_library(dpb_pool_files INTERFACE)
add_library(dpb::pool_files ALIAS dpb_pool_files)
set_target_properties(dpb_pool_files PROPERTIES EXPORT_NAME pool_files)
target_link_libraries(dpb_pool_files INTERFACE dpb PkgConfig::DPB_LIBZIP)
list(APPEND DPB_EXPORTED_TARGETS dpb_pool_files)
# The installed package finds libzip the same way; without it, find_package(dpb) fails and says why.
string(APPEND DPB_CONFIG_DEPENDENCIES
  "find_dependency(PkgConfig)\n"
  "pkg_check_modules(DPB_LIBZIP QUIET IMPORTED_TARGET libzip>=1.0)\n"
  "if(NOT DPB_LIBZIP_FOUND)\n"
  "  set(\${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE \"dpb::pool_files needs libzip (pkg-config module libzip >= 1.0), which was not found\")\n"
  "  set(\${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)\n"
  "  return()\n"
  "endif()\n")
