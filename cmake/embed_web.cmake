# Writes OUT, a source file defining every file of DIR/*.html as a std::string_view in
# dpb::study_tool::web (named after the file, dots and dashes as underscores; declared in
# src/study/web_assets.hpp), so dpb-study serves its pages from the binary.
# Run with cmake -DDIR=… -DOUT=… -P embed_web.cmake.
file(GLOB pages ${DIR}/*.html)
list(SORT pages)
set(text "// Generated from src/study/web by cmake/embed_web.cmake; do not edit.\n#include \"study/web_assets.hpp\"\nnamespace dpb::study_tool::web {\n")
foreach(page ${pages})
  get_filename_component(name ${page} NAME)
  string(REGEX REPLACE "[.-]" "_" id ${name})
  file(READ ${page} content)
  string(FIND "${content}" ")dpbweb\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${page} contains the raw-string delimiter )dpbweb\"")
  endif()
  string(APPEND text "extern const std::string_view ${id};\nconst std::string_view ${id} = R\"dpbweb(${content})dpbweb\";\n")
endforeach()
string(APPEND text "}  // namespace dpb::study_tool::web\n")
file(WRITE ${OUT}.tmp "${text}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
