# The `wbik` Python module (pybind11). Built into ${CMAKE_BINARY_DIR}/python, so that the tests and
# examples import it from the build tree (PYTHONPATH); installed into
# <prefix>/${WBIK_PYTHON_INSTALL_DIR}.

pybind11_add_module(wbik_python NO_EXTRAS
  src/module.cpp
  src/bind_model.cpp
  src/bind_kinematics.cpp
  src/bind_tasks.cpp
  src/bind_intervals.cpp
  src/bind_solver.cpp
  src/bind_trajectory_recorder.cpp
  src/bind_collision.cpp
)
target_link_libraries(wbik_python PRIVATE wbik::wbik wbik_build_flags)
target_compile_definitions(wbik_python PRIVATE WBIK_VERSION="${PROJECT_VERSION}")
# pybind11's headers are not written for -Wpedantic -Werror; SYSTEM keeps their warnings out.
target_include_directories(wbik_python SYSTEM PRIVATE ${pybind11_INCLUDE_DIRS}
                           ${Python3_INCLUDE_DIRS})
set_target_properties(wbik_python PROPERTIES
  OUTPUT_NAME wbik
  LIBRARY_OUTPUT_DIRECTORY ${WBIK_PYTHON_BUILD_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

install(TARGETS wbik_python LIBRARY DESTINATION ${WBIK_PYTHON_INSTALL_DIR})

# The pytest suites, one ctest test per file, run by the interpreter the module was built for.
if(WBIK_BUILD_TESTS)
  file(GLOB WBIK_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  set(wbik_python_test_env
    "PYTHONPATH=${WBIK_PYTHON_BUILD_DIR}"
    "WBIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "WBIK_MODELS_DIR=${WBIK_MODELS_DIR}"
    "MPLBACKEND=Agg")
  if(DEFINED WBIK_SHARED_URDF_DIR)  # the real robots' URDFs (tests/CMakeLists.txt); may be absent
    list(APPEND wbik_python_test_env "WBIK_SHARED_URDF_DIR=${WBIK_SHARED_URDF_DIR}")
  endif()
  if(TARGET pouring)
    list(APPEND wbik_python_test_env "WBIK_POURING_BINARY=$<TARGET_FILE:pouring>")
  endif()
  foreach(test_file ${WBIK_PYTHON_TESTS})
    get_filename_component(name ${test_file} NAME_WE)
    set(selection "")
    if(NOT TARGET pouring)  # the comparison with the C++ binary needs the binary
      set(selection -k "not summary_of_the_cpp_binary")
    endif()
    # -p no:cacheprovider: no .pytest_cache in the source tree.
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file} ${selection})
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "${wbik_python_test_env}" LABELS python TIMEOUT 600)
  endforeach()
endif()
