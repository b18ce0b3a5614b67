# A project outside the wbik source tree that uses an installed wbik, exactly as the getting-started
# guide tells users to. Built and run by tests/install_and_consume.cmake.
cmake_minimum_required(VERSION 3.22)
project(wbik_consumer LANGUAGES CXX)

find_package(wbik 0.3 CONFIG REQUIRED)

add_executable(wbik_consumer main.cpp)
target_link_libraries(wbik_consumer PRIVATE wbik::wbik)
target_compile_options(wbik_consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
