# What `swarm view` shows (docs/view.md): frames and their JSON (no DDS, no
# HTTP), the feed and replay, and the web server with its page built in.
add_library(swarm_view STATIC frame.cpp feed.cpp)
target_include_directories(swarm_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_view PUBLIC swarm_core PRIVATE swarm_warnings)

# The page is compiled into the binary, so the viewer needs no files and no
# internet.
file(READ page.html SWARM_VIEW_PAGE)
configure_file(page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS page.html)

pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(swarm_view_server STATIC server.cpp ${CMAKE_CURRENT_BINARY_DIR}/page.cpp)
target_link_libraries(swarm_view_server PUBLIC swarm_view PRIVATE PkgConfig::HTTPLIB swarm_warnings)
