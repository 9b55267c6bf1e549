cmake_minimum_required(VERSION 3.22)
project(swarm_dds VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin, so the launcher finds its processes beside it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The static libraries also go into the libtorch plugin, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SWARM_WERROR "Treat warnings in our own code as errors" ON)
option(SWARM_BUILD_TESTS "Build the Catch2 test suite" ON)
# scripts/test.sh --sanitize: AddressSanitizer and UndefinedBehaviorSanitizer
# on everything we compile, without libtorch (not instrumented; its tests are
# left out).
option(SWARM_SANITIZE "Build with ASan and UBSan, without libtorch" OFF)
if(SWARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC's instrumentation makes -Wmaybe-uninitialized report false positives
  # (GCC 12: inside libstdc++'s <regex>, which Catch2 includes); GCC's manual
  # advises against -Werror with sanitizers. The Release build keeps the check.
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# Optional: learned policies (policies/). Found here so that every directory
# sees its imported targets.
if(NOT SWARM_SANITIZE)
  find_package(Torch QUIET)
endif()

# Our own targets get strict warnings; third-party headers are included as SYSTEM.
# -ffp-contract=off keeps floating-point results identical whichever code path
# (scalar or vectorised, in-process or over DDS) computes them.
add_library(swarm_warnings INTERFACE)
target_compile_options(swarm_warnings INTERFACE
  -ffp-contract=off
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${SWARM_WERROR}>>:-Werror>)

add_subdirectory(core)
add_subdirectory(evidence)
add_subdirectory(protocol)
add_subdirectory(view)
add_subdirectory(idl)
add_subdirectory(ground_station)
add_subdirectory(agents)
add_subdirectory(sim)
add_subdirectory(policies)
add_subdirectory(cli)
add_subdirectory(python)

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
