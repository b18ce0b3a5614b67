# The viewer's tests: its file reading in node (viewer/test/trajectory_test.mjs, label viewer) and
# the page in headless Chromium (viewer/test/browser_test.mjs, label browser). Registered when node
# is found; the browser test reports "skipped" (77) when Chromium or viewer/node_modules (npm ci)
# is missing. Its screenshots land in <build>/viewer/browser_test/.
find_program(WBIK_NODE node)
if(NOT WBIK_NODE)
  message(STATUS "node not found: the viewer's tests are not registered")
  return()
endif()
add_test(NAME viewer_trajectory_js
  COMMAND ${WBIK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/trajectory_test.mjs)
set_tests_properties(viewer_trajectory_js PROPERTIES LABELS viewer TIMEOUT 30)
add_test(NAME viewer_browser
  COMMAND ${WBIK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/browser_test.mjs
    --pouring $<TARGET_FILE:pouring> --out ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
set_tests_properties(viewer_browser PROPERTIES LABELS browser TIMEOUT 120 SKIP_RETURN_CODE 77)
