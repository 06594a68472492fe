# The 3-D viewer's browser side (issue 14): three.js from the npm registry, pinned by
# web/package-lock.json, installed with `npm ci` into the build tree at configure
# time (again only when the lock file changes), and embedded with web/viewer.js into
# a generated source of tubewatch_report at build time (embed_viewer.cmake).
# Without npm, or when the install fails, CMake says so in one line and reports
# keep their SVG figures (viewer_bundled() is false); nothing else changes.
option(TUBEWATCH_VIEWER "Bundle the 3-D viewer (three.js from the npm registry) into HTML reports" ON)

set(TUBEWATCH_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(_web_bin ${CMAKE_BINARY_DIR}/web)
set(TUBEWATCH_HAVE_VIEWER OFF)
set(_three ${_web_bin}/node_modules/three/build/three.module.min.js)
set(_three_version "")
if(TUBEWATCH_VIEWER)
  find_program(TUBEWATCH_NPM npm)
  if(NOT TUBEWATCH_NPM)
    if("$ENV{CI}" STREQUAL "true")
      message(FATAL_ERROR "tubewatch: CI=true and no npm for the 3-D viewer (scripts/setup-debian.sh installs it)")
    endif()
    message(STATUS "tubewatch: 3-D viewer off: npm not found (scripts/setup-debian.sh installs it); reports keep their SVG figures")
  else()
    file(SHA256 ${TUBEWATCH_WEB_DIR}/package-lock.json _lock_hash)
    set(_stamp ${_web_bin}/installed-${_lock_hash})
    if(NOT EXISTS ${_stamp} OR NOT EXISTS ${_three})
      file(MAKE_DIRECTORY ${_web_bin})
      file(COPY ${TUBEWATCH_WEB_DIR}/package.json ${TUBEWATCH_WEB_DIR}/package-lock.json DESTINATION ${_web_bin})
      # IPv4 first: Node.js 18 (Debian 12's) tries addresses in the resolver's order
      # and fails where IPv6 is listed but not routed; 20 races both.
      execute_process(COMMAND ${CMAKE_COMMAND} -E env NODE_OPTIONS=--dns-result-order=ipv4first
                              ${TUBEWATCH_NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
                      WORKING_DIRECTORY ${_web_bin} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err
                      TIMEOUT 600)
      if(_rc EQUAL 0 AND EXISTS ${_three})
        file(TOUCH ${_stamp})
      else()
        file(WRITE ${_web_bin}/npm-ci.log "${_out}\n${_err}")
        string(REGEX REPLACE "\n.*" "" _first "${_err}")
        message(STATUS "tubewatch: 3-D viewer off: npm ci in ${_web_bin} failed (${_rc}: ${_first}; all of it in "
                       "${_web_bin}/npm-ci.log); reports keep their SVG figures")
      endif()
    endif()
    if(NOT (EXISTS ${_stamp} AND EXISTS ${_three}) AND "$ENV{CI}" STREQUAL "true")
      # A CI machine must build what a user gets: say why here, not in a test later.
      file(READ ${_web_bin}/npm-ci.log _log)
      message(FATAL_ERROR "tubewatch: CI=true and the 3-D viewer could not be installed:\n${_log}")
    endif()
    if(EXISTS ${_stamp} AND EXISTS ${_three})
      set(TUBEWATCH_HAVE_VIEWER ON)
      file(READ ${_web_bin}/node_modules/three/package.json _three_pkg)
      string(JSON _three_version GET "${_three_pkg}" version)
      message(STATUS "tubewatch: 3-D viewer on (three.js ${_three_version}, bundled into reports)")
    endif()
  endif()
endif()

set(TUBEWATCH_VIEWER_SOURCE ${CMAKE_BINARY_DIR}/generated/viewer_assets.cpp)
set(_deps ${TUBEWATCH_WEB_DIR}/viewer.js ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake)
if(TUBEWATCH_HAVE_VIEWER)
  list(APPEND _deps ${_three})
endif()
add_custom_command(OUTPUT ${TUBEWATCH_VIEWER_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DHAVE=${TUBEWATCH_HAVE_VIEWER} -DTHREE=${_three} -DAPP=${TUBEWATCH_WEB_DIR}/viewer.js
          -DVERSION=${_three_version} -DOUT=${TUBEWATCH_VIEWER_SOURCE} -P ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake
  DEPENDS ${_deps}
  COMMENT "Embedding the 3-D viewer (three.js ${_three_version}) into the report library"
  VERBATIM)
