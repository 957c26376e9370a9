# dpb-study: the user-study program (src/study): the study database (SQLite), study files (JSON),
# the analysis of Figures 5 and 6. The protocol itself is the header-only include/dpb/study/.
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library; its pkg-config file carries the macros the header
# must see (the same TLS and compression switches as the library was built with).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The pages, embedded in the program (src/study/web/*.html → web_assets.cpp).
file(GLOB dpb_study_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/study/web/*.html)
set(dpb_study_generated ${CMAKE_CURRENT_BINARY_DIR}/study_generated)
add_custom_command(OUTPUT ${dpb_study_generated}/web_assets.cpp
                   COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/src/study/web
                           -DOUT=${dpb_study_generated}/web_assets.cpp -P ${PROJECT_SOURCE_DIR}/cmake/embed_web.cmake
                   DEPENDS ${dpb_study_pages} ${PROJECT_SOURCE_DIR}/cmake/embed_web.cmake
                   COMMENT "Embedding dpb-study's pages")

file(GLOB dpb_study_tool_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/study/*.cpp)
list(REMOVE_ITEM dpb_study_tool_sources ${PROJECT_SOURCE_DIR}/src/study/main.cpp)
add_library(dpb_study_tool STATIC ${dpb_study_tool_sources} ${dpb_study_generated}/web_assets.cpp)
target_include_directories(dpb_study_tool PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dpb_study_tool PUBLIC dpb::dpb dpb::driver SQLite::SQLite3 nlohmann_json::nlohmann_json
                      PkgConfig::HTTPLIB Threads::Threads PRIVATE dpb_warnings)
if(TARGET dpb::tosser)
  target_link_libraries(dpb_study_tool PUBLIC dpb::tosser)
  target_compile_definitions(dpb_study_tool PRIVATE DPB_STUDY_TOSSER)
endif()
if(TARGET dpb::avoiding)
  target_link_libraries(dpb_study_tool PUBLIC dpb::avoiding)
  target_compile_definitions(dpb_study_tool PRIVATE DPB_STUDY_AVOIDING)
endif()

add_executable(dpb-study ${PROJECT_SOURCE_DIR}/src/study/main.cpp)
target_link_libraries(dpb-study PRIVATE dpb_study_tool dpb_warnings CLI11::CLI11)
install(TARGETS dpb-study RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
