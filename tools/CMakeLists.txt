# Installed command-line tools. wbik-info needs CLI11 and nlohmann-json (Debian: libcli11-dev,
# nlohmann-json3-dev; scripts/install-deps.sh installs both); without them it is left out.

if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "wbik-info: not built (needs CLI11 and nlohmann_json; see scripts/install-deps.sh)")
  return()
endif()

add_executable(wbik-info wbik_info.cpp)
target_link_libraries(wbik-info PRIVATE wbik::wbik urdfdom::urdfdom_model CLI11::CLI11
                      nlohmann_json::nlohmann_json wbik_build_flags)
install(TARGETS wbik-info RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
