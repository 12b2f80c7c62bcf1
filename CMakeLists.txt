cmake_minimum_required(VERSION 3.22)
project(volvis VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VOLVIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VOLVIS_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
option(VOLVIS_WERROR "Treat warnings as errors" OFF)
option(VOLVIS_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)
option(VOLVIS_MPI "Build distributed rendering over MPI (mpirun -np N volvis render ...)" OFF)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The 16-lane vectors of src/volvis/util/simd.h are passed by value inside VolVis only;
  # without -march=native GCC notes that their ABI differs from an AVX-512 build's.
  add_compile_options(-Wno-psabi)
endif()
if(VOLVIS_WERROR)
  add_compile_options(-Werror)
endif()
if(VOLVIS_NATIVE)
  add_compile_options(-march=native)
endif()
if(VOLVIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # See src/volvis/util/force_inline.h.
  add_compile_definitions(VOLVIS_SANITIZE)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(TIFF REQUIRED)
# Blosc, one of the chunk compressors of OME-Zarr stores (Debian ships no CMake config).
find_path(BLOSC_INCLUDE_DIR blosc.h REQUIRED)
find_library(BLOSC_LIBRARY blosc REQUIRED)
# Debian's GDCM config lists every program of the separate gdcm-tools package as missing, at
# STATUS level; keep that out of the configure output.
set(VOLVIS_SAVED_LOG_LEVEL "${CMAKE_MESSAGE_LOG_LEVEL}")
set(CMAKE_MESSAGE_LOG_LEVEL NOTICE)
find_package(GDCM 3.0 REQUIRED CONFIG)
set(CMAKE_MESSAGE_LOG_LEVEL "${VOLVIS_SAVED_LOG_LEVEL}")
# Debian's NIFTI config names library paths that do not exist, so find the NIfTI-2 library
# (which reads NIfTI-1 as well) directly.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
add_library(VolVis::nifti2 UNKNOWN IMPORTED)
set_target_properties(VolVis::nifti2 PROPERTIES
    IMPORTED_LOCATION "${NIFTI2_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${NIFTI_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS HAVE_ZLIB
    INTERFACE_LINK_LIBRARIES "${ZNZ_LIBRARY};ZLIB::ZLIB")

# HDF5 files (BigDataViewer, Imaris, h5py's): Debian's serial C library, through its
# pkg-config file (CMake's FindHDF5 needs the C language enabled).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
# BigDataViewer's XML beside its .h5 files: Debian's libxml2.
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)

# The library: every .cpp under src/volvis except the tests beside them.
file(GLOB_RECURSE VOLVIS_SOURCES CONFIGURE_DEPENDS src/volvis/*.cpp)
file(GLOB_RECURSE VOLVIS_TEST_SOURCES CONFIGURE_DEPENDS src/volvis/*_test.cpp)
list(REMOVE_ITEM VOLVIS_SOURCES ${VOLVIS_TEST_SOURCES})
# The MPI side of distributed rendering has a library of its own (see the MPI section).
file(GLOB_RECURSE VOLVIS_MPI_SOURCES CONFIGURE_DEPENDS src/volvis/distributed/mpi/*.cpp)
file(GLOB_RECURSE VOLVIS_MPI_TEST_SOURCES CONFIGURE_DEPENDS
     src/volvis/distributed/mpi/*_test.cpp)
list(REMOVE_ITEM VOLVIS_MPI_SOURCES ${VOLVIS_MPI_TEST_SOURCES})
list(REMOVE_ITEM VOLVIS_SOURCES ${VOLVIS_MPI_SOURCES})
list(REMOVE_ITEM VOLVIS_TEST_SOURCES ${VOLVIS_MPI_TEST_SOURCES})

add_library(volvis_lib STATIC ${VOLVIS_SOURCES})
set_target_properties(volvis_lib PROPERTIES OUTPUT_NAME volvis)
target_include_directories(volvis_lib PUBLIC src)
target_link_libraries(volvis_lib PUBLIC Threads::Threads ZLIB::ZLIB PNG::PNG
                                        nlohmann_json::nlohmann_json)
# The DICOM, NIfTI and TIFF readers; public because the tests write their inputs with them.
target_link_libraries(volvis_lib PUBLIC gdcmMSFF VolVis::nifti2 TIFF::TIFF)
target_include_directories(volvis_lib PRIVATE "${BLOSC_INCLUDE_DIR}")
target_link_libraries(volvis_lib PRIVATE PkgConfig::HDF5 PkgConfig::LIBXML2)
target_link_libraries(volvis_lib PRIVATE "${BLOSC_LIBRARY}")
# Lets the 8-bit conversion of images vectorise (see image.cpp); no result changes.
set_source_files_properties(src/volvis/render/image.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-trapping-math)
if(VOLVIS_FUZZ)
  # libFuzzer's coverage instrumentation on the code that the fuzz targets run: the
  # readers, the scene and transfer-function parsers and what they call (the targets
  # themselves in fuzz/). Elsewhere (the renderer, the apps, the tests) it would guide no
  # fuzzer and only lengthen the build.
  file(GLOB_RECURSE VOLVIS_FUZZED_SOURCES CONFIGURE_DEPENDS src/volvis/io/*.cpp
       src/volvis/scene/*.cpp src/volvis/transfer/*.cpp src/volvis/volume/*.cpp
       src/volvis/util/*.cpp)
  list(REMOVE_ITEM VOLVIS_FUZZED_SOURCES ${VOLVIS_TEST_SOURCES})
  set_property(SOURCE ${VOLVIS_FUZZED_SOURCES} APPEND PROPERTY COMPILE_OPTIONS
               -fsanitize=fuzzer-no-link)
  add_subdirectory(fuzz)
endif()

file(GLOB VOLVIS_APP_SOURCES CONFIGURE_DEPENDS apps/volvis/*.cpp)
add_executable(volvis ${VOLVIS_APP_SOURCES})
target_link_libraries(volvis PRIVATE volvis_lib CLI11::CLI11)

# The interactive viewer (`volvis view`): GLFW, OpenGL 3.3 core and Dear ImGui (Debian's
# static libimgui holds the GLFW and OpenGL 3 backends). Only the executable links them;
# the library stays free of GL.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
file(GLOB VOLVIS_VIEWER_SOURCES CONFIGURE_DEPENDS apps/volvis/viewer/*.cpp)
file(GLOB VOLVIS_VIEWER_TEST_SOURCES CONFIGURE_DEPENDS apps/volvis/viewer/*_test.cpp)
list(REMOVE_ITEM VOLVIS_VIEWER_SOURCES ${VOLVIS_VIEWER_TEST_SOURCES})
target_sources(volvis PRIVATE ${VOLVIS_VIEWER_SOURCES})
target_link_libraries(volvis PRIVATE PkgConfig::IMGUI glfw OpenGL::GL ${CMAKE_DL_LIBS})

# Tests, run under ctest: the library's (volvis_tests, from every *_test.cpp under
# src/volvis), which neither run nor wait for the volvis binary, and the command's
# (volvis_cli_tests, from apps/volvis/tests), which run it as the user runs it. Only the
# executables that run the binary link tests/run_volvis.cpp.
enable_testing()
set(VOLVIS_DATASETS "${CMAKE_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Folder of the shared test datasets")
include(GoogleTest)
# What every test executable shares. It parses GoogleTest and the standard headers most
# tests include once, from a precompiled header, instead of once per file. (Its code is
# compiled as the library's: the tests compare the library's results bit for bit with
# references built from the same headers.)
function(volvis_test_executable target)
  target_include_directories(${target} PRIVATE tests)
  target_link_libraries(${target} PRIVATE volvis_lib GTest::gtest GTest::gtest_main)
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <algorithm> <cmath>
                            <cstdint> <filesystem> <string> <vector>)
endfunction()
add_executable(volvis_tests ${VOLVIS_TEST_SOURCES} tests/test_support.cpp)
volvis_test_executable(volvis_tests)
# The HDF5 reader's tests write their files with the library.
target_link_libraries(volvis_tests PRIVATE PkgConfig::HDF5)
target_compile_definitions(volvis_tests PRIVATE
    VOLVIS_DATASETS="${VOLVIS_DATASETS}"
    VOLVIS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# NO_PRETTY_VALUES: every parameterised test is named by its generator, so ctest names need
# no " # GetParam() = ..." suffix (which would print a struct's bytes).
gtest_discover_tests(volvis_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)

file(GLOB VOLVIS_CLI_TEST_SOURCES CONFIGURE_DEPENDS apps/volvis/tests/*_test.cpp)
add_executable(volvis_cli_tests ${VOLVIS_CLI_TEST_SOURCES} tests/test_support.cpp
                                tests/run_volvis.cpp)
volvis_test_executable(volvis_cli_tests)
target_compile_definitions(volvis_cli_tests PRIVATE
    VOLVIS_DATASETS="${VOLVIS_DATASETS}"
    VOLVIS_BINARY="$<TARGET_FILE:volvis>")
add_dependencies(volvis_cli_tests volvis)
gtest_discover_tests(volvis_cli_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)

# The viewer's window tests open windows, so they run as one test under a virtual X server
# (xvfb-run -a picks a free display number), needing no display of their own.
add_executable(volvis_viewer_tests ${VOLVIS_VIEWER_TEST_SOURCES} tests/test_support.cpp
                                   tests/run_volvis.cpp)
volvis_test_executable(volvis_viewer_tests)
target_compile_definitions(volvis_viewer_tests PRIVATE
    VOLVIS_DATASETS="${VOLVIS_DATASETS}"
    VOLVIS_BINARY="$<TARGET_FILE:volvis>")
add_dependencies(volvis_viewer_tests volvis)
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME viewer_window COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24"
                                      $<TARGET_FILE:volvis_viewer_tests>)
else()
  message(WARNING "xvfb-run not found: the viewer's window tests need a display")
  add_test(NAME viewer_window COMMAND volvis_viewer_tests)
endif()
set_tests_properties(viewer_window PROPERTIES TIMEOUT 600)

# The packets' software prefetches reach the machine code: GCC once deleted every one of
# them without a warning (RayIntegrator::prefetch()).
if(CMAKE_OBJDUMP)
  add_test(NAME renderer_prefetches
           COMMAND sh -c "'${CMAKE_OBJDUMP}' -d \"$1\" | grep -q prefetch" sh
                   $<TARGET_FILE:volvis_lib>)
endif()

# Benchmarks (never run by ctest, so not in the sanitizer build): Google Benchmark kernels,
# built when the library is installed, and the phantom that bench/out_of_core.sh renders,
# written slice by slice at any size.
if(NOT VOLVIS_SANITIZE)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(volvis_benchmarks bench/kernels_benchmark.cpp)
    target_link_libraries(volvis_benchmarks PRIVATE volvis_lib benchmark::benchmark)
  endif()
  add_executable(volvis_write_phantom bench/write_phantom.cpp)
endif()

# The Python module (python/, `import volvis`): off unless asked for, as scripts/build.sh
# does. Its extension links the library, which is then position-independent.
option(VOLVIS_PYTHON "Build the Python module (pybind11 and NumPy, python/)" OFF)
if(VOLVIS_PYTHON)
  set_target_properties(volvis_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Calls within the library stay direct and inlinable, as in an executable.
  target_compile_options(volvis_lib PRIVATE -fno-semantic-interposition)
  add_subdirectory(python)
endif()

# Distributed rendering over MPI (Open MPI from Debian): the volvis_mpi library (the MPI
# glue of src/volvis/distributed/mpi; the renderer and volvis_lib never link MPI), linked
# into volvis, and the tests that run `mpirun --oversubscribe -np N build/volvis render`.
if(VOLVIS_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(volvis_mpi STATIC ${VOLVIS_MPI_SOURCES})
  target_link_libraries(volvis_mpi PUBLIC volvis_lib MPI::MPI_CXX)
  target_compile_definitions(volvis_mpi PUBLIC VOLVIS_MPI)
  target_link_libraries(volvis PRIVATE volvis_mpi)

  add_executable(volvis_mpi_tests ${VOLVIS_MPI_TEST_SOURCES} tests/test_support.cpp)
  volvis_test_executable(volvis_mpi_tests)
  target_compile_definitions(volvis_mpi_tests PRIVATE
      VOLVIS_DATASETS="${VOLVIS_DATASETS}"
      VOLVIS_BINARY="$<TARGET_FILE:volvis>"
      VOLVIS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(volvis_mpi_tests volvis)
  # One ctest test per rank count, which ctest can run side by side, and one for the
  # other cases. Open MPI refuses to run as root unless told that it is meant (CI
  # containers run as root).
  foreach(ranks 2 3 4)
    add_test(NAME mpi_render_${ranks}_ranks COMMAND volvis_mpi_tests
             --gtest_filter=Ranks/MpiRender.EqualsTheOneProcessImage/${ranks}_ranks_*)
  endforeach()
  add_test(NAME mpi_render_scatter_and_errors COMMAND volvis_mpi_tests
           --gtest_filter=-Ranks/*)
  set_tests_properties(mpi_render_2_ranks mpi_render_3_ranks mpi_render_4_ranks
                       mpi_render_scatter_and_errors PROPERTIES
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
                       TIMEOUT 900)
endif()
