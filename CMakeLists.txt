cmake_minimum_required(VERSION 3.22)
project(Granula VERSION 0.1 LANGUAGES CXX)

# Release by default: DEM is useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRANULA_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(GRANULA_WERROR "Treat warnings as errors" OFF)
# Sanitizers, as -fsanitize takes them: e.g. address,undefined (ON means address,undefined).
set(GRANULA_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(GRANULA_USE_LIBDEFLATE "Look for libdeflate (dump vtk's faster zlib compressor)" ON)
option(GRANULA_TESTS "Build the test suite" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED) # dump vtk's background writer
# dump vtk's `compression zlib`: libdeflate writes the same zlib format ~2x faster than zlib.
# Optional: without it (not found, or GRANULA_USE_LIBDEFLATE=OFF) zlib writes those blocks.
set(GRANULA_LIBDEFLATE OFF)
if(GRANULA_USE_LIBDEFLATE)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(LIBDEFLATE IMPORTED_TARGET libdeflate)
  endif()
  if(LIBDEFLATE_FOUND)
    set(GRANULA_LIBDEFLATE ON)
  endif()
endif()
if(GRANULA_LIBDEFLATE)
  message(STATUS "dump vtk: compression zlib by libdeflate ${LIBDEFLATE_VERSION}")
else()
  message(STATUS "dump vtk: libdeflate not used, compression zlib by zlib "
                 "(install libdeflate-dev for a compressor ~2x faster)")
endif()
# IOCore: dump vtk's compressor derives from its vtkZLibDataCompressor.
# compute s2's Delaunay triangulation (exact predicates). Header-only; Debian's config links GMP
# and MPFR, the exact number types behind the predicates.
find_package(CGAL 5 REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel IOCore
             IOXML FiltersCore FiltersGeometry)

# Warnings for our own targets only; third-party headers come in as SYSTEM includes.
add_library(granula_flags INTERFACE)
# -Wno-psabi: GCC's note that a 32-byte vector is passed differently by code built with and
# without AVX. The kernels compiled for AVX (gnu::target) pass such vectors (core/Lanes.h's
# Lanes4) only to inline functions of their own file, so no call crosses the two conventions.
target_compile_options(granula_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                               -Wno-sign-conversion -Wno-psabi)
if(GRANULA_WERROR)
  target_compile_options(granula_flags INTERFACE -Werror)
endif()
if(GRANULA_NATIVE)
  target_compile_options(granula_flags INTERFACE -march=native)
endif()
if(GRANULA_SANITIZE STREQUAL "ON" OR GRANULA_SANITIZE STREQUAL "TRUE")
  set(GRANULA_SANITIZE address,undefined)
elseif(GRANULA_SANITIZE STREQUAL "OFF" OR GRANULA_SANITIZE STREQUAL "FALSE")
  set(GRANULA_SANITIZE "")
endif()
if(GRANULA_SANITIZE)
  message(STATUS "Sanitizers: ${GRANULA_SANITIZE}")
  # The instrumentation defeats GCC's flow analysis: with -Werror, GCC 12 reports
  # maybe-uninitialized inside libstdc++'s own std::regex/std::function under -fsanitize=address
  # (GCC's manual warns of such false positives). The Release build keeps the warning as an error.
  target_compile_options(granula_flags INTERFACE -fsanitize=${GRANULA_SANITIZE}
                                                 -fno-omit-frame-pointer -fno-sanitize-recover=all
                                                 -Wno-maybe-uninitialized)
  target_link_options(granula_flags INTERFACE -fsanitize=${GRANULA_SANITIZE})
endif()

# The engine and interpreter.
file(GLOB_RECURSE GRANULA_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM GRANULA_CORE_SOURCES ${PROJECT_SOURCE_DIR}/src/main.cpp)
# src/output/vtk/ needs VTK (and libdeflate, when used): its own library, so the engine links
# neither.
set(GRANULA_VTK_SOURCES ${GRANULA_CORE_SOURCES})
list(FILTER GRANULA_CORE_SOURCES EXCLUDE REGEX "/src/output/vtk/")
list(FILTER GRANULA_VTK_SOURCES INCLUDE REGEX "/src/output/vtk/")
add_library(granula_core STATIC ${GRANULA_CORE_SOURCES})
target_include_directories(granula_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(granula_core PUBLIC granula_flags fmt::fmt Eigen3::Eigen ZLIB::ZLIB)
target_compile_definitions(granula_core PUBLIC GRANULA_VERSION="${PROJECT_VERSION}")

# VTK helpers of dump vtk (the libdeflate compressor). The executables take the styles as objects,
# so they link this library themselves. GRANULA_HAVE_LIBDEFLATE (public: the styles and tests see
# it) says whether DeflateCompressor is built.
if(NOT GRANULA_LIBDEFLATE)
  list(FILTER GRANULA_VTK_SOURCES EXCLUDE REGEX "/DeflateCompressor\\.cpp$")
endif()
if(GRANULA_VTK_SOURCES)
  add_library(granula_vtk STATIC ${GRANULA_VTK_SOURCES})
  set(GRANULA_VTK_SCOPE PUBLIC)
else() # nothing to compile: only the usage requirements
  add_library(granula_vtk INTERFACE)
  set(GRANULA_VTK_SCOPE INTERFACE)
endif()
target_link_libraries(granula_vtk ${GRANULA_VTK_SCOPE} granula_core ${VTK_LIBRARIES})
if(GRANULA_LIBDEFLATE)
  target_link_libraries(granula_vtk ${GRANULA_VTK_SCOPE} PkgConfig::LIBDEFLATE)
  target_compile_definitions(granula_vtk ${GRANULA_VTK_SCOPE} GRANULA_HAVE_LIBDEFLATE=1)
endif()
set_target_properties(granula_vtk PROPERTIES NO_SYSTEM_FROM_IMPORTED OFF)

# Styles register themselves from their own files. They are an OBJECT library so that the linker
# never drops a registration: every object goes into every executable that links it (linked
# directly, an OBJECT library's objects are part of the executable, and its usage requirements,
# CGAL's libraries among them, come along).
file(GLOB_RECURSE GRANULA_STYLE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/styles/*.cpp)
add_library(granula_styles OBJECT ${GRANULA_STYLE_SOURCES})
target_link_libraries(granula_styles PUBLIC granula_core granula_vtk ${VTK_LIBRARIES} Threads::Threads
                                            CGAL::CGAL)
set_target_properties(granula_styles PROPERTIES NO_SYSTEM_FROM_IMPORTED OFF)
# The list of style files, so a test can check that each one registered a name.
string(REPLACE ";" "\n" GRANULA_STYLE_LIST "${GRANULA_STYLE_SOURCES}")
file(WRITE ${PROJECT_BINARY_DIR}/style_files.txt "${GRANULA_STYLE_LIST}\n")

add_executable(granula ${PROJECT_SOURCE_DIR}/src/main.cpp)
target_link_libraries(granula PRIVATE granula_styles granula_core granula_vtk ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS granula_styles granula MODULES ${VTK_LIBRARIES})

if(GRANULA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Benchmark driver (tools/bench): not a test; see doc/validation/benchmark.md.
add_executable(granula_bench tools/bench/granula_bench.cpp)
target_link_libraries(granula_bench PRIVATE granula_styles granula_core granula_vtk ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS granula_bench MODULES ${VTK_LIBRARIES})
