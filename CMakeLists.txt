cmake_minimum_required(VERSION 3.20)
project(vantage VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VANTAGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VANTAGE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(VANTAGE_WERROR "Treat warnings as errors" OFF)
option(VANTAGE_FUZZ "Build the libFuzzer targets (clang only; make fuzz)" OFF)
option(VANTAGE_CCACHE "Compile through ccache when the machine has it" ON)

# CI builds a clean clone twice (Release, then the sanitizer build); with ccache present an
# unchanged source is not compiled again. The base dir makes the cache independent of where the
# clone lives, NOHASHDIR lets -g objects of two clones share entries.
find_program(VANTAGE_CCACHE_PROGRAM ccache)
if(VANTAGE_CCACHE AND VANTAGE_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${VANTAGE_CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCVParts REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# fmt formats numbers in files and messages (GCC 12 has no std::format).
find_package(fmt REQUIRED)
find_package(GDAL REQUIRED)
find_package(PROJ REQUIRED CONFIG)
find_package(pugixml REQUIRED)
# exiv2 (Debian libexiv2-dev): the photos' EXIF/XMP for audit --photos (src/io/photo_exif.cpp only).
find_package(exiv2 REQUIRED CONFIG)
# libzip's CMake package insists on its command-line tools (zipcmp …), which Debian ships
# separately; pkg-config needs only the library.
# CGAL (header-only, constrained Delaunay) is used by src/geometry/triangulation.cpp alone.
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# Warnings for everything the project compiles.
add_library(vantage_warnings INTERFACE)
target_compile_options(vantage_warnings INTERFACE -Wall -Wextra -Wshadow)
if(VANTAGE_WERROR)
  target_compile_options(vantage_warnings INTERFACE -Werror)
endif()

if(VANTAGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VANTAGE_FUZZ)
  # Coverage instrumentation for the library; the targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The report's pan/zoom viewer is a .js file in the repository, embedded in the library at build
# time (a raw string literal), so that every report carries it inline and works offline.
set(VANTAGE_VIEWER_JS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/assets/viewer.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VANTAGE_VIEWER_JS})
file(READ ${VANTAGE_VIEWER_JS} VANTAGE_VIEWER_JS_TEXT)
configure_file(src/report/assets/viewer_js.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_js.cpp @ONLY)
# The 3D view's page template and script (view3d.html), embedded the same way. three.js itself is
# not: it is read from Debian's libjs-three when a page is written (report/view3d.hpp).
set(VANTAGE_VIEW3D_HTML ${CMAKE_CURRENT_SOURCE_DIR}/src/report/assets/view3d.html)
set(VANTAGE_VIEW3D_JS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/assets/view3d.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VANTAGE_VIEW3D_HTML} ${VANTAGE_VIEW3D_JS})
file(READ ${VANTAGE_VIEW3D_HTML} VANTAGE_VIEW3D_HTML_TEXT)
file(READ ${VANTAGE_VIEW3D_JS} VANTAGE_VIEW3D_JS_TEXT)
configure_file(src/report/assets/view3d_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/view3d_assets.cpp @ONLY)
include(cmake/Sources.cmake)

add_library(vantage ${VANTAGE_SOURCES})
# The culling loop is compiled for several ISAs (target_clones); without contraction every clone
# rounds the cone and range tests the same way, so a sample on a cone edge is seen or not
# whatever the CPU. The kernel's loops must vectorise: GCC keeps std::sqrt a scalar call when a
# math call may set errno (it never does here: no negative inputs) or when the rounding mode
# may change (-frounding-math comes from CGAL's target, for its interval arithmetic; nothing in
# this file changes the mode), and then gives up the whole loop around it: cull16's slope test
# made the city kernel a third slower that way (issue 35). A vector square root rounds exactly
# as the scalar one, so results are unchanged.
set_source_files_properties(src/coverage/visibility.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-math-errno;-fno-rounding-math")
add_library(vantage::vantage ALIAS vantage)
# MPI (optional, Debian libopenmpi-dev): `mpirun -n K vantage audit` shares a tiled audit's tiles
# among K ranks (coverage/mpi_world). Without it the same binary runs in one process only.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  message(STATUS "MPI found (${MPI_CXX_VERSION}): vantage audit runs on MPI ranks")
  # Its headers and flags for the one file that uses it, so that the other sources compile as without MPI.
  set_source_files_properties(src/coverage/mpi_world.cpp PROPERTIES COMPILE_DEFINITIONS VANTAGE_HAVE_MPI
                              INCLUDE_DIRECTORIES "${MPI_CXX_INCLUDE_DIRS}" COMPILE_OPTIONS "${MPI_CXX_COMPILE_OPTIONS}")
  target_link_libraries(vantage PRIVATE ${MPI_CXX_LIBRARIES})
  find_program(VANTAGE_MPIEXEC NAMES mpirun mpiexec)
else()
  message(STATUS "MPI not found: vantage runs in one process (install libopenmpi-dev for MPI ranks)")
endif()
target_include_directories(vantage
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage
  PUBLIC Eigen3::Eigen
  PRIVATE vantage_warnings embree assimp::assimp TBB::tbb OpenCVParts::OpenCVParts NLopt::nlopt
          nlohmann_json::nlohmann_json fmt::fmt GDAL::GDAL PROJ::proj pugixml::pugixml
          PkgConfig::LIBZIP CGAL::CGAL exiv2lib)

add_executable(vantage_cli ${VANTAGE_CLI_SOURCES})
set_target_properties(vantage_cli PROPERTIES OUTPUT_NAME vantage RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# apps/ too, so that the CLI includes the benchmarks as "bench/bench.hpp".
target_include_directories(vantage_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/apps/vantage ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_link_libraries(vantage_cli PRIVATE vantage vantage_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
                                          fmt::fmt TBB::tbb)
target_compile_definitions(vantage_cli PRIVATE VANTAGE_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(vantage_tests ${VANTAGE_TEST_SOURCES})
  target_include_directories(vantage_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(vantage_tests PRIVATE vantage vantage_warnings GTest::gtest_main
                                              nlohmann_json::nlohmann_json
                                              OpenCVParts::OpenCVParts
                                              # dem_cli_test writes GeoTIFFs and reads coverage.tif back
                                              GDAL::GDAL
                                              # plan_dialects_test zips WPML packages in other dialects
                                              PkgConfig::LIBZIP
                                              # photos_test writes the EXIF/XMP of its photos with its own exiv2 calls
                                              exiv2lib
                                              # mesh_formats_test writes its files with assimp's exporter
                                              assimp::assimp fmt::fmt)
  target_compile_definitions(vantage_tests PRIVATE
    VANTAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    VANTAGE_MPIEXEC="$<$<BOOL:${VANTAGE_MPIEXEC}>:${VANTAGE_MPIEXEC}>"
    VANTAGE_CLI_PATH="$<TARGET_FILE:vantage_cli>"
    VANTAGE_TEST_HOOKS_PATH="$<TARGET_FILE:vantage_test_hooks>"
    VANTAGE_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")
  add_dependencies(vantage_tests vantage_cli vantage_test_hooks)
  # The commit's kill/pause hook for the CLI tests, preloaded into the real binary: the shipped
  # library and CLI hold only a weak reference to it (src/io/staged_directory.cpp).
  add_library(vantage_test_hooks MODULE tests/support/commit_hook.cpp)
  target_link_libraries(vantage_test_hooks PRIVATE vantage_warnings)
  # OMPL (optional, Debian libompl-dev): tests/plan/dubins_test.cpp compares our Dubins lengths
  # with its DubinsStateSpace. The library itself does not use it.
  # Only libompl itself is linked: Debian's omplConfig.cmake also lists the Boost .so links of
  # libboost-*-dev, which libompl-dev does not install; libompl.so names its own Boost libraries.
  find_package(ompl QUIET)
  if(ompl_FOUND)
    find_library(VANTAGE_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS})
  endif()
  if(ompl_FOUND AND VANTAGE_OMPL_LIBRARY)
    message(STATUS "OMPL found: the Dubins test compares with its DubinsStateSpace")
    target_include_directories(vantage_tests SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
    target_link_libraries(vantage_tests PRIVATE ${VANTAGE_OMPL_LIBRARY})
    target_compile_definitions(vantage_tests PRIVATE VANTAGE_HAVE_OMPL)
  endif()
  gtest_discover_tests(vantage_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # The QGIS Processing provider (qgis/vantage) run headless by qgis_process (docs/qgis.md);
  # skipped, with a message, where QGIS is not installed (scripts/install-deps.sh qgis).
  add_test(NAME QgisProvider
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/qgis/provider_test.py $<TARGET_FILE:vantage_cli>
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/qgis_provider_test)
  set_tests_properties(QgisProvider PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

if(VANTAGE_FUZZ)
  include(tests/fuzz/CMakeLists.txt)
endif()

# The Python package (python/, docs/python.md): Debian's pybind11 and numpy for Debian's
# interpreter (/usr/bin/python3, whose dist-packages hold them; a pyenv or venv python3 on PATH
# would not see them). Not in the sanitizer and fuzz builds: an ASan-instrumented extension
# cannot be loaded into an uninstrumented python3.
if(VANTAGE_SANITIZE OR VANTAGE_FUZZ)
  set(VANTAGE_PYTHON_DEFAULT OFF)
else()
  set(VANTAGE_PYTHON_DEFAULT ON)
endif()
option(VANTAGE_PYTHON "Build the Python package vantage (pybind11) into build/python" ${VANTAGE_PYTHON_DEFAULT})
if(VANTAGE_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  # The static library is linked into the extension (a shared object): position-independent code.
  set_target_properties(vantage PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # -fPIC inlines differently, and GCC 12 then reports a false -Wmaybe-uninitialized inside
  # nlohmann's to_json of a key table's std::visit (the record is a const local, fully built).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(src/report/optimize_json.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  endif()
  add_subdirectory(python)
endif()

include(GNUInstallDirs)
install(TARGETS vantage vantage_warnings EXPORT vantageTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS vantage_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vantage DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vantageConfig.cmake.in ${CMAKE_BINARY_DIR}/vantageConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
install(FILES ${CMAKE_BINARY_DIR}/vantageConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)

# GCC 12 reports a false -Wmaybe-uninitialized inside <regex> (std::function in _State) at -O2
# with the sanitizers; the test files that use std::regex.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND VANTAGE_BUILD_TESTS)
  set_source_files_properties(tests/cli/hostile_catalogue_test.cpp tests/report/html_report_test.cpp tests/report/svg_plot_test.cpp
                              tests/cli/report_cli_test.cpp tests/core/header_pairing_test.cpp tests/cli/docs_cli_test.cpp
                              tests/core/budget_scan_test.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
