# Writes ${OUT}: a header defining DPB_REPRODUCE_SOURCE_HASH, the SHA-256 of every library header
# and source under ${ROOT}/include and ${ROOT}/src, of the program's files under
# examples/reproduce/ and of the examples' gnuplot.hpp (paths and contents, in sorted order). The reproduction program puts it into every cell's fingerprint, so
# cells computed by other code are computed again instead of being mixed into a resumed sweep.
# Usage: cmake -DROOT=<source dir> -DOUT=<header> -P reproduce_source_hash.cmake
file(GLOB_RECURSE files RELATIVE "${ROOT}" "${ROOT}/include/*.hpp" "${ROOT}/src/*.cpp" "${ROOT}/src/*.hpp")
file(GLOB reproduce_files RELATIVE "${ROOT}" "${ROOT}/examples/reproduce/*.cpp" "${ROOT}/examples/reproduce/*.hpp")
list(APPEND files ${reproduce_files} examples/gnuplot.hpp)
list(SORT files)
set(all "")
foreach(f IN LISTS files)
  file(SHA256 "${ROOT}/${f}" h)
  string(APPEND all "${f} ${h}\n")
endforeach()
string(SHA256 hash "${all}")
string(SUBSTRING "${hash}" 0 16 hash)
set(text "#pragma once\n#define DPB_REPRODUCE_SOURCE_HASH \"${hash}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
else()
  file(TOUCH_NOCREATE "${OUT}")
endif()
