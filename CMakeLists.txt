cmake_minimum_required(VERSION 3.22)
project(wbik VERSION 0.3.0 DESCRIPTION "Whole-body inverse kinematics with task intervals"
        LANGUAGES CXX)

option(WBIK_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(WBIK_BUILD_EXAMPLES "Build the examples (fk_demo, pouring)" ${PROJECT_IS_TOP_LEVEL})
option(WBIK_BUILD_TOOLS "Build and install wbik-info when CLI11 and nlohmann-json are found"
       ${PROJECT_IS_TOP_LEVEL})
option(WBIK_BUILD_BENCHMARKS "Build bench/wbik_bench when Google Benchmark is found"
       ${PROJECT_IS_TOP_LEVEL})
option(WBIK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(WBIK_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(WBIK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python module needs pybind11 and the interpreter's headers; on by default when both are found.
set(WBIK_BUILD_PYTHON "AUTO" CACHE STRING "Build the wbik Python module (ON, OFF or AUTO)")
set_property(CACHE WBIK_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(WBIK_TSAN "Build with ThreadSanitizer (the tsan preset)" OFF)
option(WBIK_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (needs clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
# Optional: the command lines of wbik-info and the examples (CLI11) and wbik-info's JSON output
# (nlohmann-json). Debian: libcli11-dev, nlohmann-json3-dev (scripts/install-deps.sh).
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 CONFIG QUIET)

# Flags every wbik target gets: the warning set of the project, sanitizers, opt-in native code.
add_library(wbik_build_flags INTERFACE)
target_compile_options(wbik_build_flags INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${WBIK_WARNINGS_AS_ERRORS}>:-Werror>)
if(WBIK_SANITIZE)
  target_compile_options(wbik_build_flags INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(wbik_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(WBIK_TSAN)
  target_compile_options(wbik_build_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(wbik_build_flags INTERFACE -fsanitize=thread)
endif()
if(WBIK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WBIK_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Coverage feedback from the library's own code; the harnesses add -fsanitize=fuzzer.
  target_compile_options(wbik_build_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(WBIK_NATIVE)
  # Debian's KDL is built without AVX; Eigen objects it frees must keep its 16-byte alignment.
  target_compile_options(wbik_build_flags INTERFACE -march=native)
  target_compile_definitions(wbik_build_flags INTERFACE EIGEN_MAX_ALIGN_BYTES=16
                             EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

add_library(wbik
  src/names.cpp
  src/model.cpp
  src/model_builder.cpp
  src/urdf_loader.cpp
  src/collision_model.cpp
  src/collision_loading.cpp
  src/collision/distance_derivative.cpp
  src/collision/gjk.cpp
  src/collision/pair_distance.cpp
  src/collision/pair_search.cpp
  src/collision/penetration.cpp
  src/collision/segment_closest_points.cpp
  src/collision/shape.cpp
  src/collision/support.cpp
  src/collision_constraint.cpp
  src/collision_cost.cpp
  src/configuration_space.cpp
  src/cost.cpp
  src/data.cpp
  src/intervals/box_interval.cpp
  src/intervals/cone_interval.cpp
  src/intervals/displacement_interval.cpp
  src/intervals/ellipsoid_interval.cpp
  src/intervals/scalar_interval.cpp
  src/intervals/unit_sphere.cpp
  src/intervals/vector_interval.cpp
  src/joint_limit_cost.cpp
  src/kinematics.cpp
  src/solver.cpp
  src/solver/joint_velocity_bounds.cpp
  src/solver/saturated_solve.cpp
  src/solver/saturation_report.cpp
  src/task.cpp
  src/task_set.cpp
  src/tasks/attitude_1d_task.cpp
  src/tasks/attitude_2d_task.cpp
  src/tasks/attitude_geometry.cpp
  src/tasks/axes.cpp
  src/tasks/center_of_mass_task.cpp
  src/tasks/joint_task.cpp
  src/tasks/look_at_task.cpp
  src/tasks/orientation_task.cpp
  src/tasks/pose_task.cpp
  src/tasks/position_task.cpp
  src/tasks/relative_position_task.cpp
  src/trajectory_recorder.cpp
  src/weighted_cost_sum.cpp
)
add_library(wbik::wbik ALIAS wbik)
# The library is compiled as one translation unit, so that GCC inlines across the sources as it
# did when the kernels were header-only (the tasks, intervals and kinematics into Solver::step).
# A unity build rather than a hand-written file that includes the others: the sources stay an
# ordinary list (tools and IDEs see each one), and the build stays correct with UNITY_BUILD off.
# Helpers in anonymous namespaces must therefore have names unique across src/.
set_target_properties(wbik PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
# With -fPIC (CMAKE_POSITION_INDEPENDENT_CODE) GCC assumes that any exported function may be
# interposed at load time and neither inlines nor propagates across them; the library's own calls
# are meant to bind to its own definitions.
# The functions that moved out of the headers are no longer declared inline, and GCC's early
# inliner (a growth budget of 14 instructions at -O3) then left calls that the header versions did
# not have (TaskSet::update, the intervals' clip and slow-down, the saturated solve's helpers): the
# pouring step counted 1.2 % more instructions without the larger budget and 1.3 % fewer with it
# than before the move (callgrind, docs/performance.md). Inlining changes no floating-point
# operation.
target_compile_options(wbik PRIVATE -fno-semantic-interposition
                       $<$<CXX_COMPILER_ID:GNU>:--param=early-inlining-insns=200>)
target_include_directories(wbik PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wbik PUBLIC cxx_std_17)
target_link_libraries(wbik PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model
                      $<BUILD_INTERFACE:wbik_build_flags>)
set_target_properties(wbik PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

set(WBIK_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

# Python: the system interpreter unless the user names another one. A `python3` earlier on PATH
# (pyenv, a virtualenv) would not see the distribution's numpy, pytest and dask.
set(WBIK_PYTHON_ENABLED OFF)
if(WBIK_BUILD_PYTHON)  # AUTO or a true value
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the bindings")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(WBIK_PYTHON_ENABLED ON)
  elseif(NOT WBIK_BUILD_PYTHON STREQUAL "AUTO")
    message(FATAL_ERROR "WBIK_BUILD_PYTHON=ON needs the Python 3 headers and pybind11 "
                        "(Debian: python3-dev pybind11-dev)")
  else()
    message(STATUS "wbik: Python module not built (needs python3-dev and pybind11-dev)")
  endif()
endif()
if(WBIK_PYTHON_ENABLED)
  set(WBIK_PYTHON_BUILD_DIR "${CMAKE_BINARY_DIR}/python")
  set(WBIK_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
      CACHE STRING "Where the Python module is installed, relative to the install prefix")
endif()

if(WBIK_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(WBIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WBIK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(WBIK_BUILD_TESTS AND WBIK_BUILD_EXAMPLES)
  add_subdirectory(viewer)  # the viewer's browser test runs the pouring example
endif()
if(WBIK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(WBIK_PYTHON_ENABLED)
  add_subdirectory(python)
endif()
if(WBIK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Installation and the exported CMake package: find_package(wbik CONFIG REQUIRED) -> wbik::wbik.
if(WBIK_SANITIZE)
  # A sanitized wbik needs the sanitizer runtimes wherever it is linked, and code using its headers
  # must be compiled the same way: under ASan, Eigen switches to its own aligned allocator, so
  # memory allocated by instrumented code cannot be freed by uninstrumented code. Users, inside
  # and outside this build, inherit both flags.
  target_compile_options(wbik INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(wbik INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS wbik EXPORT wbikTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/wbik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(WBIK_INSTALL_MODELS_DIR ${CMAKE_INSTALL_DATADIR}/wbik/models)
install(FILES models/asimo21.urdf DESTINATION ${WBIK_INSTALL_MODELS_DIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/wbik OPTIONAL)
set(WBIK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wbik)
install(EXPORT wbikTargets NAMESPACE wbik:: DESTINATION ${WBIK_CMAKE_DIR})
configure_package_config_file(cmake/wbikConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wbikConfig.cmake INSTALL_DESTINATION ${WBIK_CMAKE_DIR}
  PATH_VARS WBIK_INSTALL_MODELS_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wbikConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wbikConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wbikConfigVersion.cmake
        DESTINATION ${WBIK_CMAKE_DIR})
