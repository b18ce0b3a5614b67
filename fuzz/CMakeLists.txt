# libFuzzer harnesses (clang only): fuzz_urdf on loadUrdfString, fuzz_solver on the solver API.
# Built by the `fuzz` preset with ASan and UBSan; scripts/fuzz.sh runs them.
foreach(name fuzz_urdf fuzz_solver)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE wbik::wbik wbik_build_flags)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
