# Example programs. Each links the library and finds the bundled models through WBIK_MODELS_DIR.

add_executable(fk_demo fk_demo.cpp)
target_link_libraries(fk_demo PRIVATE wbik::wbik wbik_build_flags)
target_compile_definitions(fk_demo PRIVATE WBIK_MODELS_DIR="${WBIK_MODELS_DIR}")

add_executable(pouring pouring.cpp)
target_link_libraries(pouring PRIVATE wbik::wbik wbik_build_flags)
target_compile_definitions(pouring PRIVATE WBIK_MODELS_DIR="${WBIK_MODELS_DIR}")

# Prints the clipping of Fig. 5/6 as CSV for scripts/plot_intervals.py.
add_executable(interval_clipping interval_clipping.cpp)
target_link_libraries(interval_clipping PRIVATE wbik::wbik wbik_build_flags)
