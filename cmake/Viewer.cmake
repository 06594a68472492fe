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
    message(STATUS "tubewatch: 3-D viewer off: npm not found (scripts/setup-debian.sh installs it); reports keep their SVG figures")
  else()
    file(SHA256 ${TUBEWATCH_WEB_DIR}/package-lock.json _lock_hash)
    set(_stamp ${_web_bin}/installed-${_lock_hash})
    if(NOT EXISTS ${_stamp} OR NOT EXISTS ${_three})
      file(MAKE_DIRECTORY ${_web_bin})
      file(COPY ${TUBEWATCH_WEB_DIR}/package.json ${TUBEWATCH_WEB_DIR}/package-lock.json DESTINATION ${_web_bin})
      execute_process(COMMAND ${TUBEWATCH_NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
                      WORKING_DIRECTORY ${_web_bin} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err
                      TIMEOUT 600)
      if(_rc EQUAL 0 AND EXISTS ${_three})
        file(TOUCH ${_stamp})
      else()
        string(REGEX REPLACE "\n.*" "" _first "${_err}")
        message(STATUS "tubewatch: 3-D viewer off: npm ci in ${_web_bin} failed (${_rc}: ${_first}); reports keep their SVG figures")
      endif()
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
