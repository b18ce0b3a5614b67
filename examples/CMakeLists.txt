# Example programs. Each links the library and finds the bundled models through WBIK_MODELS_DIR.

add_executable(fk_demo fk_demo.cpp)
target_link_libraries(fk_demo PRIVATE wbik::wbik wbik_build_flags)
target_compile_definitions(fk_demo PRIVATE WBIK_MODELS_DIR="${WBIK_MODELS_DIR}")
if(WBIK_BUILD_TESTS)
  # Any URDF, not only the ASIMO-like one: every frame's pose at the zero points.
  add_test(NAME fk_demo_asimo21 COMMAND fk_demo)
  set_tests_properties(fk_demo_asimo21 PROPERTIES LABELS example
                       PASS_REGULAR_EXPRESSION "bottle tip relative to the glass orifice")
  if(EXISTS "${WBIK_SHARED_URDF_DIR}/panda.urdf")
    add_test(NAME fk_demo_panda COMMAND fk_demo "${WBIK_SHARED_URDF_DIR}/panda.urdf")
    set_tests_properties(fk_demo_panda PROPERTIES LABELS example
                         PASS_REGULAR_EXPRESSION "panda_hand_tcp +position \\[m\\] \\( *0\\.612")
  endif()
endif()

add_executable(pouring pouring.cpp)
target_link_libraries(pouring PRIVATE wbik::wbik wbik_build_flags)
target_compile_definitions(pouring PRIVATE WBIK_MODELS_DIR="${WBIK_MODELS_DIR}")

# Prints the clipping of Fig. 5/6 as CSV for scripts/plot_intervals.py.
add_executable(interval_clipping interval_clipping.cpp)
target_link_libraries(interval_clipping PRIVATE wbik::wbik wbik_build_flags)
if(WBIK_BUILD_TESTS)
  add_test(NAME interval_clipping_help COMMAND interval_clipping --help)
  set_tests_properties(interval_clipping_help PROPERTIES LABELS example
                       PASS_REGULAR_EXPRESSION "^usage: interval_clipping"
                       FAIL_REGULAR_EXPRESSION "fig5_single")
endif()

# The Panda tracking a pose trajectory (docs/examples.md); its command line needs CLI11.
if(TARGET CLI11::CLI11)
  add_executable(arm_pose_tracking arm_pose_tracking.cpp)
  target_link_libraries(arm_pose_tracking PRIVATE wbik::wbik CLI11::CLI11 wbik_build_flags)
  if(WBIK_BUILD_TESTS AND EXISTS "${WBIK_SHARED_URDF_DIR}/panda.urdf")
    add_test(NAME arm_pose_tracking_panda
             COMMAND arm_pose_tracking --model "${WBIK_SHARED_URDF_DIR}/panda.urdf" --laps 1)
    set_tests_properties(arm_pose_tracking_panda PROPERTIES LABELS example
                         PASS_REGULAR_EXPRESSION "free ")
  endif()
endif()

# TALOS reaching with both hands and looking at them (docs/examples.md).
if(TARGET CLI11::CLI11)
  add_executable(humanoid_reach_gaze humanoid_reach_gaze.cpp)
  target_link_libraries(humanoid_reach_gaze PRIVATE wbik::wbik CLI11::CLI11 wbik_build_flags)
  if(WBIK_BUILD_TESTS AND EXISTS "${WBIK_SHARED_URDF_DIR}/talos_full_v2.urdf")
    add_test(NAME humanoid_reach_gaze_talos
             COMMAND humanoid_reach_gaze --model "${WBIK_SHARED_URDF_DIR}/talos_full_v2.urdf")
    set_tests_properties(humanoid_reach_gaze_talos PROPERTIES LABELS example
                         PASS_REGULAR_EXPRESSION "gaze at the hands' midpoint")
  endif()
endif()
