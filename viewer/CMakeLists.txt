# The browser viewer's web app (static files: three.js from npm, bundled with Vite), built into
# ${CMAKE_BINARY_DIR}/viewer where nomo-view serves it from. Node.js and npm come from
# tools/install-deps.sh; the packages from package-lock.json (npm ci), never from a CDN.
find_program(NOMO_NPM npm)
set(NOMO_VIEWER_OUT ${CMAKE_BINARY_DIR}/viewer)
file(GLOB NOMO_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
if(NOMO_NPM)
  add_custom_command(
    OUTPUT ${NOMO_VIEWER_OUT}/index.html
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build.sh ${NOMO_VIEWER_OUT}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build.sh ${CMAKE_CURRENT_SOURCE_DIR}/index.html
            ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
            ${CMAKE_CURRENT_SOURCE_DIR}/vite.config.js ${NOMO_VIEWER_SOURCES}
    COMMENT "viewer: npm ci (when needed) and vite build into ${NOMO_VIEWER_OUT}"
    VERBATIM)
  add_custom_target(nomo-viewer-web ALL DEPENDS ${NOMO_VIEWER_OUT}/index.html)
else()
  message(WARNING "npm not found: the viewer's web app is not built (tools/install-deps.sh installs Node.js and npm)")
  add_custom_target(nomo-viewer-web)
endif()
