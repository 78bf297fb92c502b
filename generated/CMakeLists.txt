# CMakeLists.txt: generated — do not edit.
# Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0.
# Input hash: sha256:8a7bd4e6a180a090d3d48921980112a410f24112293af6372f45379635ddc9cb
# Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
# SPDX-License-Identifier: MIT (the generated code may be embedded in any firmware)
# Static library of the generated model.  Use: add_subdirectory(generated) and link `tricopter`.
cmake_minimum_required(VERSION 3.13)
project(tricopter LANGUAGES C)

option(TRI_SINGLE_PRECISION "Build tri_real as float" OFF)

add_library(tricopter STATIC tricopter.c)
target_include_directories(tricopter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(tricopter PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
# -ffinite-math-only (part of -ffast-math and -Ofast) would remove the NaN and Inf checks, so tricopter.c
# refuses to compile under it; this option, after the project's flags, keeps the rest of fast-math.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tricopter PRIVATE -fno-finite-math-only)
endif()
if(TRI_SINGLE_PRECISION)
  target_compile_definitions(tricopter PUBLIC TRI_SINGLE_PRECISION)
endif()
# libm by name, not by find_library: a cross toolchain's search (arm-none-eabi's newlib) does not find it on
# the host's paths, while the linker finds its own.  MSVC has no separate libm.
if(NOT MSVC)
  target_link_libraries(tricopter PUBLIC m)
endif()
