cmake_minimum_required(VERSION 3.25)
project(cslens VERSION 0.1.0 LANGUAGES C CXX)

# Options carry the project prefix; nothing here changes numerics globally.
option(CSLENS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CSLENS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CSLENS_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(CSLENS_WITH_MPI "Share training, recognition and sweeps over MPI ranks when MPI is found" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(OpenCVModules REQUIRED)  # OpenCV::core, OpenCV::imgproc (OpenCV::imgcodecs in tests only)
find_package(PNG REQUIRED)  # PNG::PNG (render/png.hpp)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)  # PkgConfig::BULLET
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
find_package(CHOLMOD REQUIRED)  # SuiteSparse::CHOLMOD
if(CSLENS_WITH_MPI)
  find_package(MPI COMPONENTS C QUIET)  # optional: without it every command runs as one process
endif()
if(MPI_C_FOUND)
  message(STATUS "cslens: MPI found (${MPI_C_VERSION}): train-cae, train-mtrnn, recognize and sweep share over ranks")
else()
  message(STATUS "cslens: built without MPI (CSLENS_WITH_MPI=${CSLENS_WITH_MPI}): every command runs as one process")
endif()

# Shared warning set, applied per target (see cslens_warnings()).
add_library(cslens_warnings INTERFACE)
target_compile_options(cslens_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# HDF5's CMake config gives variables, not targets; wrap them once.
add_library(cslens_hdf5 INTERFACE)
target_include_directories(cslens_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(cslens_hdf5 INTERFACE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_definitions(cslens_hdf5 INTERFACE ${HDF5_DEFINITIONS})

add_subdirectory(lib)
add_subdirectory(render)
add_subdirectory(world)
add_subdirectory(analysis)
add_subdirectory(figures)
add_subdirectory(verdict)
add_subdirectory(notebooks-export)
add_subdirectory(cli)

if(CSLENS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CSLENS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CSLENS_BUILD_FUZZ OR CSLENS_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
