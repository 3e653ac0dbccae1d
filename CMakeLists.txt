cmake_minimum_required(VERSION 3.18)
project(remesh6d VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)

add_compile_options(-Wall -Wextra)

# The core knows nothing of Gmsh: mesh, metric, geometry, remesh, initial, report, judge.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS
  src/mesh/*.cpp src/metric/*.cpp src/geometry/*.cpp src/geometry/analytic/*.cpp
  src/remesh/*.cpp src/initial/*.cpp src/report/*.cpp src/pipeline/*.cpp src/judge/*.cpp)
add_library(remesh6d_core STATIC ${CORE_SOURCES})
target_include_directories(remesh6d_core PUBLIC src)
target_link_libraries(remesh6d_core PUBLIC Eigen3::Eigen Threads::Threads)

# Everything that talks to Gmsh (src/judge/cad: the stats command, which reads
# meshes and CAD references through Gmsh).
file(GLOB CAD_SOURCES CONFIGURE_DEPENDS src/cad/*.cpp src/judge/cad/*.cpp)
add_library(remesh6d_cad STATIC ${CAD_SOURCES})
target_include_directories(remesh6d_cad PUBLIC src ${GMSH_INCLUDE_DIR})
target_link_libraries(remesh6d_cad PUBLIC remesh6d_core ${GMSH_LIBRARY})

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(remesh6d ${CLI_SOURCES})
target_link_libraries(remesh6d PRIVATE remesh6d_cad)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS scripts/bench/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE remesh6d_core)
endforeach()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
