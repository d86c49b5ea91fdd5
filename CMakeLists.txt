cmake_minimum_required(VERSION 3.25)
project(lobefx VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LOBEFX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOBEFX_WERROR "Treat warnings as errors" ON)
option(LOBEFX_FUZZ "Build the libFuzzer targets (clang only)" OFF)

add_compile_options(-Wall -Wextra)
if(LOBEFX_WERROR)
  add_compile_options(-Werror)
endif()
if(LOBEFX_SANITIZE OR LOBEFX_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # GCC 12 reports -Wmaybe-uninitialized inside <regex> and <functional> once
  # the sanitizers' instrumentation is inlined (false positives in libstdc++,
  # not in our code; the Release build keeps the warning as an error).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# Executables export their symbols: a unit verilated at run time
# (sim/cosim/runtime_verilate.hpp) is a shared object that binds to the
# golden model and Verilator's runtime in the executable that loads it.
set(CMAKE_ENABLE_EXPORTS ON)

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PNG REQUIRED)
find_package(verilator REQUIRED)
find_package(assimp 5.2 CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# The calibration scripts (sim/synth/calibration) generate the delay and area
# model's constants at build time. Debian's python3 (bootstrap.sh's) before
# any other on the PATH: a version manager's shim costs a second a start.
find_program(LOBEFX_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LOBEFX_DEBIAN_PYTHON3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${LOBEFX_DEBIAN_PYTHON3})
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

enable_testing()
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(tests)
add_subdirectory(bench)
include(cmake/lobefx_install.cmake)

add_subdirectory(doc)
