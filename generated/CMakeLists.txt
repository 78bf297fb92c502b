# CMakeLists.txt: generated — do not edit.
# Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0, jinja2 3.1.6.
# Input hash: sha256:e17d53a693c0df51d29dde6484a4f4aec9b664237ee0dc8ce630e314ba09d665
# Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
# Static library of the generated model.  Use: add_subdirectory(generated) and link `tricopter`.
cmake_minimum_required(VERSION 3.13)
project(tricopter LANGUAGES C)

option(TRI_SINGLE_PRECISION "Build tri_real as float" OFF)

add_library(tricopter STATIC tricopter.c)
target_include_directories(tricopter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(tricopter PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(TRI_SINGLE_PRECISION)
  target_compile_definitions(tricopter PUBLIC TRI_SINGLE_PRECISION)
endif()
find_library(TRI_LIBM m)
if(TRI_LIBM)
  target_link_libraries(tricopter PUBLIC ${TRI_LIBM})
endif()
