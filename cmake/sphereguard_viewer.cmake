# The report viewer (viewer/): `npm ci` from the committed package-lock.json in the build tree,
# esbuild bundles viewer/src with three.js, and the bundle is compiled into the library as
# viewer_assets.cpp (see src/report/viewer_assets.hpp). Needs node and npm at configure time.
find_program(SPHEREGUARD_NPM NAMES npm)
find_program(SPHEREGUARD_NODE NAMES node nodejs)
if(NOT SPHEREGUARD_NPM OR NOT SPHEREGUARD_NODE)
  message(FATAL_ERROR
    "sphereguard: the HTML report's viewer is bundled at build time with npm and esbuild, but "
    "node/npm were not found (npm: '${SPHEREGUARD_NPM}', node: '${SPHEREGUARD_NODE}'). Install "
    "them (Debian 12: apt-get install nodejs npm; scripts/install-deps.sh does this) and "
    "configure again.")
endif()

set(SPHEREGUARD_VIEWER_SOURCE ${PROJECT_SOURCE_DIR}/viewer)
set(SPHEREGUARD_VIEWER_BUILD ${PROJECT_BINARY_DIR}/viewer)
file(MAKE_DIRECTORY ${SPHEREGUARD_VIEWER_BUILD})  # the npm step runs in it
file(GLOB SPHEREGUARD_VIEWER_SOURCES CONFIGURE_DEPENDS ${SPHEREGUARD_VIEWER_SOURCE}/src/*.js
     ${SPHEREGUARD_VIEWER_SOURCE}/src/*.css)

# npm ci into the build tree (node_modules never lands in the source tree). Scripts are not run:
# esbuild's JavaScript launcher finds its platform binary without its install script.
add_custom_command(
  OUTPUT ${SPHEREGUARD_VIEWER_BUILD}/node_modules/.sphereguard-npm-ci
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SPHEREGUARD_VIEWER_BUILD}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SPHEREGUARD_VIEWER_SOURCE}/package.json
          ${SPHEREGUARD_VIEWER_SOURCE}/package-lock.json ${SPHEREGUARD_VIEWER_BUILD}
  COMMAND ${SPHEREGUARD_NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${SPHEREGUARD_VIEWER_BUILD}/node_modules/.sphereguard-npm-ci
  DEPENDS ${SPHEREGUARD_VIEWER_SOURCE}/package.json ${SPHEREGUARD_VIEWER_SOURCE}/package-lock.json
  WORKING_DIRECTORY ${SPHEREGUARD_VIEWER_BUILD}
  COMMENT "npm ci for the report viewer (three, esbuild)"
  VERBATIM)

add_custom_command(
  OUTPUT ${SPHEREGUARD_VIEWER_BUILD}/bundle.js ${SPHEREGUARD_VIEWER_BUILD}/bundle.css
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${SPHEREGUARD_VIEWER_BUILD}/node_modules
          ${SPHEREGUARD_NODE} ${SPHEREGUARD_VIEWER_BUILD}/node_modules/esbuild/bin/esbuild
          ${SPHEREGUARD_VIEWER_SOURCE}/src/main.js --bundle --minify --format=iife
          --target=es2020 --charset=ascii --log-level=warning
          --outfile=${SPHEREGUARD_VIEWER_BUILD}/bundle.js
  DEPENDS ${SPHEREGUARD_VIEWER_BUILD}/node_modules/.sphereguard-npm-ci ${SPHEREGUARD_VIEWER_SOURCES}
  COMMENT "esbuild: bundling the report viewer"
  VERBATIM)

add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DSCRIPT=${SPHEREGUARD_VIEWER_BUILD}/bundle.js
          -DSTYLE=${SPHEREGUARD_VIEWER_BUILD}/bundle.css
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake
  DEPENDS ${SPHEREGUARD_VIEWER_BUILD}/bundle.js ${SPHEREGUARD_VIEWER_BUILD}/bundle.css
          ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake
  COMMENT "Embedding the report viewer bundle"
  VERBATIM)
