# The search console's page (console/): bundled by esbuild, from the npm packages that `make`
# installs beforehand (npm ci, from console/package-lock.json; nothing is downloaded here), into
# <build>/console, which castaway serve serves and `cmake --install` puts in share/castaway/console.
# Without Node.js or those packages the page is not built (castaway serve then says so at /).
find_program(CASTAWAY_NODE node)
set(CASTAWAY_CONSOLE_SOURCE ${PROJECT_SOURCE_DIR}/console)
set(CASTAWAY_CONSOLE_DIR ${PROJECT_BINARY_DIR}/console)
set(CASTAWAY_CONSOLE_BUILT OFF)
if(CASTAWAY_NODE AND EXISTS ${CASTAWAY_CONSOLE_SOURCE}/node_modules/esbuild/package.json)
  file(GLOB CASTAWAY_CONSOLE_SOURCES CONFIGURE_DEPENDS ${CASTAWAY_CONSOLE_SOURCE}/src/*)
  add_custom_command(
    OUTPUT ${CASTAWAY_CONSOLE_DIR}/index.html ${CASTAWAY_CONSOLE_DIR}/app.js
    COMMAND ${CASTAWAY_NODE} ${CASTAWAY_CONSOLE_SOURCE}/build.mjs ${CASTAWAY_CONSOLE_DIR}
    DEPENDS ${CASTAWAY_CONSOLE_SOURCES} ${CASTAWAY_CONSOLE_SOURCE}/build.mjs
            ${CASTAWAY_CONSOLE_SOURCE}/package-lock.json
    COMMENT "Bundling the search console's page into ${CASTAWAY_CONSOLE_DIR}")
  add_custom_target(console ALL DEPENDS ${CASTAWAY_CONSOLE_DIR}/index.html)
  install(DIRECTORY ${CASTAWAY_CONSOLE_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/castaway/console)
  set(CASTAWAY_CONSOLE_BUILT ON)
else()
  message(STATUS "castaway: the search console's page is not built (needs node and console/node_modules: "
                 "make installs them)")
endif()
