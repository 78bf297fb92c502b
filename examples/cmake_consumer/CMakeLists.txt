# A firmware project that embeds tririse's output: add_subdirectory() of the generated folder and
# link the `tricopter` target, nothing else (the target brings its include path and libm).  hover_step is
# the C program, hover_step_cpp the same step through the C++ wrapper tricopter.hpp.
#   host:       cmake -S . -B build -DTRI_GENERATED=/path/to/generated && cmake --build build && build/hover_step
#   Cortex-M4F: cmake -S . -B build-arm -DTRI_GENERATED=/path/to/generated \
#                     -DCMAKE_TOOLCHAIN_FILE=arm-none-eabi.cmake -DTRI_SINGLE_PRECISION=ON
cmake_minimum_required(VERSION 3.13)
project(hover_step LANGUAGES C CXX)

set(TRI_GENERATED "${CMAKE_CURRENT_SOURCE_DIR}/../../generated" CACHE PATH "folder written by tririse generate")
add_subdirectory(${TRI_GENERATED} tricopter)

add_executable(hover_step main.c)
target_link_libraries(hover_step PRIVATE tricopter)
set_target_properties(hover_step PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hover_step PRIVATE -Wall -Wextra -Werror -pedantic -Wconversion -Wdouble-promotion)

# C++11, without exceptions and RTTI as firmware builds it; tricopter.c stays C
add_executable(hover_step_cpp main.cpp)
target_link_libraries(hover_step_cpp PRIVATE tricopter)
set_target_properties(hover_step_cpp PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(hover_step_cpp PRIVATE -Wall -Wextra -Werror -pedantic -Wconversion -Wdouble-promotion
                       -fno-exceptions -fno-rtti)
