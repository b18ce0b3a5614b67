# The packaging test (ctest: install_and_consume). Installs the already built project from
# BINARY_DIR into WORK_DIR/prefix, then configures, builds and runs the small project in
# CONSUMER_DIR against that prefix alone, as another project would use an installed wbik.
#
#   cmake -DSOURCE_DIR=<src> -DBINARY_DIR=<build> -DWORK_DIR=<scratch> -DCONSUMER_DIR=<dir>
#         -DCONFIG=<build type> [-DGENERATOR=<name>] [-DCXX_COMPILER=<path>]
#         [-DPYTHON=<interpreter> -DPYTHON_INSTALL_DIR=<site-packages relative to the prefix>]
#         -P install_and_consume.cmake
#
# Any failure ends in message(FATAL_ERROR), which fails the test. The consumer gets no wbik-specific
# flags: whatever it needs (include paths, dependencies, sanitizer runtimes) must come from the
# installed package.
cmake_minimum_required(VERSION 3.22)

foreach(var SOURCE_DIR BINARY_DIR WORK_DIR CONSUMER_DIR)
  if("${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_and_consume: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
# Start clean so that nothing from an earlier run can make this one pass.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(config_args "")
if(NOT "${CONFIG}" STREQUAL "")
  set(config_args --config "${CONFIG}")
endif()

# Runs a command; on failure stops with its full output. The output is left in step_output.
function(run_step title)
  message(STATUS "install_and_consume: ${title}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output
                  ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "install_and_consume: ${title} failed (${result}):\n${output}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

run_step("install ${BINARY_DIR} into ${prefix}"
  "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${prefix}" ${config_args})

# The package must be complete: headers, the library and the CMake package files.
file(GLOB_RECURSE package_config "${prefix}/*/wbikConfig.cmake")
file(GLOB_RECURSE package_version "${prefix}/*/wbikConfigVersion.cmake")
file(GLOB_RECURSE package_library "${prefix}/*libwbik.a" "${prefix}/*libwbik.so")
foreach(required package_config package_version package_library)
  if(NOT ${required})
    message(FATAL_ERROR "install_and_consume: no ${required} installed under ${prefix}")
  endif()
endforeach()
foreach(header wbik/wbik.hpp wbik/model_builder.hpp wbik/kinematics.hpp wbik/urdf.hpp
               wbik/trajectory.hpp)
  if(NOT EXISTS "${prefix}/include/${header}")
    message(FATAL_ERROR "install_and_consume: ${header} is not installed in ${prefix}/include")
  endif()
endforeach()

# The Python module: installed in the site-packages layout and importable from there alone.
if(NOT "${PYTHON}" STREQUAL "")
  file(GLOB python_module "${prefix}/${PYTHON_INSTALL_DIR}/wbik*.so")
  if(NOT python_module)
    message(FATAL_ERROR "install_and_consume: no Python module in ${prefix}/${PYTHON_INSTALL_DIR}")
  endif()
  run_step("import wbik from ${prefix}/${PYTHON_INSTALL_DIR}"
    "${CMAKE_COMMAND}" -E env "PYTHONPATH=${prefix}/${PYTHON_INSTALL_DIR}" "${PYTHON}" -c
    # Lines, not semicolons: a ';' would split the argument into a CMake list.
    "import wbik\nm = wbik.load_urdf('${SOURCE_DIR}/models/asimo21.urdf')\n\
assert wbik.__file__.startswith('${prefix}'), wbik.__file__\nprint('wbik python: ok', m.nq)")
  if(NOT step_output MATCHES "wbik python: ok 21")
    message(FATAL_ERROR "install_and_consume: importing the installed module:\n${step_output}")
  endif()
endif()

set(generator_args "")
if(NOT "${GENERATOR}" STREQUAL "")
  set(generator_args -G "${GENERATOR}")
endif()
set(compiler_args "")
if(NOT "${CXX_COMPILER}" STREQUAL "")
  set(compiler_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
# Package registries could point at a build tree; only the prefix may provide wbik.
run_step("configure the consumer"
  "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${consumer_build}" ${generator_args}
    ${compiler_args} "-DCMAKE_BUILD_TYPE=${CONFIG}" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)

file(STRINGS "${consumer_build}/CMakeCache.txt" wbik_dir_entry REGEX "^wbik_DIR:")
string(REGEX REPLACE "^wbik_DIR:[A-Z]*=" "" found_wbik_dir "${wbik_dir_entry}")
file(REAL_PATH "${prefix}" real_prefix)
if(EXISTS "${found_wbik_dir}")
  file(REAL_PATH "${found_wbik_dir}" found_wbik_dir)
endif()
string(FIND "${found_wbik_dir}" "${real_prefix}/" position)
if(NOT position EQUAL 0)
  message(FATAL_ERROR "install_and_consume: the consumer found wbik in '${found_wbik_dir}', "
                      "not in the install prefix ${real_prefix}")
endif()

run_step("build the consumer" "${CMAKE_COMMAND}" --build "${consumer_build}" ${config_args})

set(consumer "${consumer_build}/wbik_consumer")
if(NOT EXISTS "${consumer}" AND EXISTS "${consumer_build}/${CONFIG}/wbik_consumer")
  set(consumer "${consumer_build}/${CONFIG}/wbik_consumer")
endif()
run_step("run the consumer" "${consumer}")
message(STATUS "${step_output}")
if(NOT step_output MATCHES "wbik consumer: ok")
  message(FATAL_ERROR "install_and_consume: the consumer did not report success:\n${step_output}")
endif()
message(STATUS "install_and_consume: passed")
