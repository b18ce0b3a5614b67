# wbik_bench: Google Benchmark cases of wbik side by side with orocos KDL (docs/performance.md).
# Timing is not pass/fail, so nothing here is registered with ctest.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "wbik: Google Benchmark not found, bench/ skipped")
  return()
endif()

include(${PROJECT_SOURCE_DIR}/cmake/KdlReference.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/FclReference.cmake)

get_filename_component(WBIK_SHARED_URDF_DIR "${PROJECT_SOURCE_DIR}/../shared/urdf" ABSOLUTE)

file(GLOB WBIK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(wbik_bench ${WBIK_BENCH_SOURCES})
target_link_libraries(wbik_bench PRIVATE wbik::wbik benchmark::benchmark wbik_build_flags)
# examples/pouring_scenario.hpp: the pouring example's model, tasks, intervals and solver.
target_include_directories(wbik_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/examples)
target_compile_definitions(wbik_bench PRIVATE
  WBIK_MODELS_DIR="${WBIK_MODELS_DIR}" WBIK_SHARED_URDF_DIR="${WBIK_SHARED_URDF_DIR}")
# The tests may have included KdlReference.cmake first, in their own scope: then only the target
# tells that KDL is there.
if(TARGET wbik_kdl_reference)
  target_link_libraries(wbik_bench PRIVATE wbik_kdl_reference)
  target_compile_definitions(wbik_bench PRIVATE WBIK_HAVE_KDL=1)
endif()
if(TARGET wbik_fcl_reference)
  target_link_libraries(wbik_bench PRIVATE wbik_fcl_reference)
  target_compile_definitions(wbik_bench PRIVATE WBIK_HAVE_FCL=1)
endif()
