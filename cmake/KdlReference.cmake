# Optional orocos KDL + kdl_parser, used only as a reference in tests and benchmarks.
# Debian's kdl_parser CMake config pulls in ROS build tooling, so the library is found directly.
if(TARGET wbik_kdl_reference)
  return()
endif()
find_path(WBIK_KDL_INCLUDE_DIR kdl/tree.hpp)
find_path(WBIK_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_library(WBIK_KDL_LIBRARY orocos-kdl)
find_library(WBIK_KDL_PARSER_LIBRARY kdl_parser)
if(WBIK_KDL_INCLUDE_DIR AND WBIK_KDL_PARSER_INCLUDE_DIR AND WBIK_KDL_LIBRARY AND WBIK_KDL_PARSER_LIBRARY)
  add_library(wbik_kdl_reference INTERFACE)
  target_include_directories(wbik_kdl_reference SYSTEM INTERFACE ${WBIK_KDL_INCLUDE_DIR}
                             ${WBIK_KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(wbik_kdl_reference INTERFACE ${WBIK_KDL_PARSER_LIBRARY} ${WBIK_KDL_LIBRARY}
                        urdfdom::urdfdom_model)
  set(WBIK_HAVE_KDL ON)
else()
  set(WBIK_HAVE_KDL OFF)
endif()
message(STATUS "wbik: KDL reference (tests, benchmarks): ${WBIK_HAVE_KDL}")
