cmake_minimum_required(VERSION 3.22)
project(swarmsweep VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Bit-identical results across processes need the same floating-point code everywhere.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# Eigen's products use fused multiply-adds wherever the target has them, whatever -ffp-contract
# says, so a build with CXXFLAGS=-march=native gave other results (an LDR-Repulsive run of seed 4).
# agent/hal/include/swarmsweep/hal/geometry.hpp refuses to compile with FMA on.
# AVX-512 goes too: with it on, Eigen 3.4 refuses to build without FMA.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i[3-6]86")
  add_compile_options(-mno-fma -mno-fma4 -mno-avx512f)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenSSL REQUIRED)

include(cmake/ForbidIncludes.cmake)
include(cmake/HotCode.cmake)

add_subdirectory(idl)
add_subdirectory(agent)
add_subdirectory(worldsim)
add_subdirectory(monitor)

enable_testing()
add_subdirectory(tests)
