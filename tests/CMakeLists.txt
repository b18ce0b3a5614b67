find_package(GTest REQUIRED)
include(GoogleTest)

include(${PROJECT_SOURCE_DIR}/cmake/KdlReference.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/FclReference.cmake)

# Where the tests find the project's models and, when present, the shared corpus of real URDFs.
# The corpus sits beside the clone; -DWBIK_SHARED_URDF_DIR=... points elsewhere (a worktree).
get_filename_component(wbik_default_shared_urdf "${PROJECT_SOURCE_DIR}/../shared/urdf" ABSOLUTE)
set(WBIK_SHARED_URDF_DIR "${wbik_default_shared_urdf}" CACHE PATH
    "The shared corpus of real robots' URDFs; tests that need it skip when it is absent")

# nlohmann-json reads back what TrajectoryRecorder writes (the library itself does not need it).
find_package(nlohmann_json 3 QUIET)

# One test binary per test file: tests/test_<name>.cpp. WBIK_TESTS (a list of names, e.g.
# "test_threading") restricts the build to those, for the sanitizer presets that run one test.
set(WBIK_TESTS "" CACHE STRING "Only these test targets (empty: every tests/test_*.cpp)")
file(GLOB WBIK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${WBIK_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(WBIK_TESTS AND NOT name IN_LIST WBIK_TESTS)
    continue()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE wbik::wbik GTest::gtest GTest::gtest_main wbik_build_flags)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_compile_definitions(${name} PRIVATE
    WBIK_MODELS_DIR="${WBIK_MODELS_DIR}" WBIK_SHARED_URDF_DIR="${WBIK_SHARED_URDF_DIR}"
    WBIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name STREQUAL "test_trajectory_recorder")
    if(nlohmann_json_FOUND)
      target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
    else()
      message(STATUS "nlohmann-json not found: ${name} is not built")
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
      continue()
    endif()
  endif()
  if(name MATCHES "_kdl$")
    if(WBIK_HAVE_KDL)
      target_link_libraries(${name} PRIVATE wbik_kdl_reference)
    else()
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
      continue()
    endif()
  endif()
  if(name MATCHES "_fcl$")
    if(WBIK_HAVE_FCL)
      target_link_libraries(${name} PRIVATE wbik_fcl_reference)
    else()
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
      continue()
    endif()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
endforeach()

if(WBIK_TESTS)
  return()
endif()

# Install the library into a temporary prefix and build a small consumer project against it (and,
# when the Python module is built, import it from the prefix).
set(wbik_install_python_args "")
if(WBIK_PYTHON_ENABLED)
  set(wbik_install_python_args "-DPYTHON=${Python3_EXECUTABLE}"
                               "-DPYTHON_INSTALL_DIR=${WBIK_PYTHON_INSTALL_DIR}")
endif()
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_and_consume
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONFIG=$<CONFIG>
    "-DGENERATOR=${CMAKE_GENERATOR}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    ${wbik_install_python_args}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install_and_consume PROPERTIES LABELS packaging TIMEOUT 600)

# The umbrella header's compile time (GCC, the compiler its figure is for). Serial, since the
# figure is CPU time and a second compile on the same core would inflate it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  get_target_property(wbik_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  list(GET wbik_eigen_include 0 wbik_eigen_include)
  add_test(NAME umbrella_header_compile_time
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/umbrella_compile_time.sh ${CMAKE_CXX_COMPILER}
      ${PROJECT_SOURCE_DIR}/include ${wbik_eigen_include} 3.0)
  set_tests_properties(umbrella_header_compile_time PROPERTIES LABELS packaging RUN_SERIAL TRUE
                       TIMEOUT 120)
endif()

# wbik-info (built when CLI11 and nlohmann-json are found): run on the bundled and shared models.
if(TARGET wbik-info)
  add_executable(test_wbik_info tools/test_wbik_info.cpp)
  target_link_libraries(test_wbik_info PRIVATE wbik::wbik GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json wbik_build_flags)
  target_compile_definitions(test_wbik_info PRIVATE
    WBIK_MODELS_DIR="${WBIK_MODELS_DIR}" WBIK_SHARED_URDF_DIR="${WBIK_SHARED_URDF_DIR}"
    WBIK_INFO_PATH="$<TARGET_FILE:wbik-info>")
  add_dependencies(test_wbik_info wbik-info)
  gtest_discover_tests(test_wbik_info DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
endif()
