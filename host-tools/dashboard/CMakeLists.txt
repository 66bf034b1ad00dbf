# `rths dashboard`: its own library, since it alone needs cpp-httplib (Debian libcpp-httplib-dev,
# found through pkg-config) and the page's files (page/, and uPlot from node_modules/, which
# host-tools/setup-debian.sh installs with `npm ci` from package-lock.json).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(Threads REQUIRED)
file(GLOB RTHS_DASHBOARD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rths_dashboard STATIC ${RTHS_DASHBOARD_SOURCES})
target_link_libraries(rths_dashboard PUBLIC rths_host_tools PRIVATE PkgConfig::CPP_HTTPLIB Threads::Threads)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dashboard_command.cpp PROPERTIES COMPILE_DEFINITIONS
  "RTHS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";RTHS_DASHBOARD_PAGE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/page\";RTHS_DASHBOARD_VENDOR_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/node_modules\"")
