cmake_minimum_required(VERSION 3.18)
project(cgakin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# A wheel build (scikit-build-core sets SKBUILD) needs only the library and the
# extension; a plain CMake build also makes the C++ tests, benchmarks and demo.
if(DEFINED SKBUILD)
  set(_cgakin_dev OFF)
else()
  set(_cgakin_dev ON)
endif()
option(CGAKIN_BUILD_PYTHON "Build the Python extension cgakin._core" ON)
option(CGAKIN_BUILD_TESTS "Build the GoogleTest suite" ${_cgakin_dev})
option(CGAKIN_BUILD_BENCH "Build the Google Benchmark programs" ${_cgakin_dev})
option(CGAKIN_BUILD_APPS "Build the programs of cpp/apps (tests of the command-line tool)" ${_cgakin_dev})
option(CGAKIN_BUILD_CLI "Build the command-line tool cgakin (cpp/apps/cli)" ON)
# Tune for the building machine (AVX2/FMA where present): the dense 32x32
# product runs about 2x faster.  Builders of redistributable wheels turn it off:
#   pip wheel . -Ccmake.define.CGAKIN_NATIVE=OFF
option(CGAKIN_NATIVE "Compile with -march=native" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenCV 4 from Debian's per-module packages (vision layer).
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc calib3d features2d imgcodecs videoio video)
# TinyXML-2 (Debian's libtinyxml2-dev) for the URDF parser.
find_package(tinyxml2 REQUIRED CONFIG)
# ViSP (Debian's libvisp-*-dev): the oracle of the visual-servoing tests and benchmark only,
# never linked by a library target (cmake/ViSPOracle.cmake).
include(ViSPOracle)
if(CGAKIN_BUILD_TESTS OR CGAKIN_BUILD_BENCH)
  cgakin_find_visp()
endif()

# ---------------------------------------------------------------- library
# One static library per layer (docs/design.md section 1).  Each links only
# the layers below it: algebra -> geometry -> kinematics -> ik -> vision ->
# control.  numeric (Eigen only) is a leaf that the ik layer links.
# Each layer's sources are compiled with CGAKIN_LAYER_LEVEL=<its level>; every
# public header states its level with CGAKIN_LAYER (cgakin/algebra/layer.hpp),
# so a source that includes a header of a higher layer does not compile.
# `cgakin` (cgakin::cgakin) is the umbrella over all layers.
add_library(cgakin_options INTERFACE)
target_include_directories(cgakin_options INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cgakin_options INTERFACE Eigen3::Eigen)
if(CGAKIN_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native CGAKIN_HAS_MARCH_NATIVE)
  if(CGAKIN_HAS_MARCH_NATIVE)
    target_compile_options(cgakin_options INTERFACE -march=native)
    # The extension is linked with -flto: the link-time recompile needs the flag too.
    target_link_options(cgakin_options INTERFACE -march=native)
  endif()
endif()

# cgakin_layer(<name> <level> [deps...]): the target cgakin_<name> from
# cpp/src/<name>/*.cpp, or an INTERFACE target while the folder has no sources.
function(cgakin_layer name level)
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/${name}/*.cpp)
  set(_t cgakin_${name})
  if(_src)
    add_library(${_t} STATIC ${_src})
    target_link_libraries(${_t} PUBLIC cgakin_options ${ARGN})
    target_compile_definitions(${_t} PRIVATE CGAKIN_LAYER_LEVEL=${level})
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      target_compile_options(${_t} PRIVATE -Wall -Wextra -Wpedantic)
    endif()
  else()
    add_library(${_t} INTERFACE)
    target_link_libraries(${_t} INTERFACE cgakin_options ${ARGN})
  endif()
  add_library(cgakin::${name} ALIAS ${_t})
endfunction()

# Levels: keep in step with cgakin/algebra/layer.hpp.
cgakin_layer(numeric    0)
cgakin_layer(algebra    1)
cgakin_layer(geometry   2 cgakin_algebra)
cgakin_layer(kinematics 3 cgakin_geometry)
cgakin_layer(ik         4 cgakin_kinematics cgakin_geometry cgakin_numeric)
# numeric::atan2_batch (numeric/angles.hpp) is written branch-free for the vector units, but GCC
# keeps its selects as branches while a division may trap: the sources that call it compile
# with -fno-trapping-math (no FP-exception flags are read anywhere; the results are unchanged).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" OR CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set_source_files_properties(cpp/src/ik/arm5_wrist.cpp cpp/src/ik/opw_arm.cpp cpp/src/ik/srs_arm.cpp cpp/src/ik/ur_arm.cpp
                              TARGET_DIRECTORY cgakin_ik PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
cgakin_layer(vision     5 cgakin_ik ${OpenCVModules_LIBRARIES})
cgakin_layer(control    6 cgakin_vision)
# TinyXML-2 only for the URDF parser of the kinematics layer.
target_link_libraries(cgakin_kinematics PRIVATE tinyxml2::tinyxml2)

add_library(cgakin INTERFACE)
add_library(cgakin::cgakin ALIAS cgakin)
target_link_libraries(cgakin INTERFACE cgakin_control cgakin_vision cgakin_ik cgakin_numeric
  cgakin_kinematics cgakin_geometry cgakin_algebra)

# ---------------------------------------------------------------- python
# A wheel build needs pybind11; a plain CMake build makes the extension when it finds
# pybind11 (e.g. -Dpybind11_DIR=$(python -m pybind11 --cmakedir)) and says so when not.
if(CGAKIN_BUILD_PYTHON)
  if(DEFINED SKBUILD)
    find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
    find_package(pybind11 CONFIG REQUIRED)
  else()
    find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
    if(Python_FOUND)
      find_package(pybind11 CONFIG)
    endif()
    if(NOT pybind11_FOUND)
      message(STATUS "cgakin: pybind11 (or Python's headers) not found: SKIPPING the Python extension "
                     "cgakin._core; the C++ library, tests and the cgakin tool are built.  To build it, pass "
                     "-Dpybind11_DIR=$(python3 -m pybind11 --cmakedir) or -DCGAKIN_BUILD_PYTHON=OFF to silence this.")
      set(CGAKIN_BUILD_PYTHON OFF)
    endif()
  endif()
endif()
if(CGAKIN_BUILD_PYTHON)
  file(GLOB CGAKIN_BIND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/src/*.cpp)
  pybind11_add_module(_core MODULE ${CGAKIN_BIND_SOURCES})
  target_link_libraries(_core PRIVATE cgakin)
  target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/python/src)
  if(DEFINED SKBUILD)
    install(TARGETS _core DESTINATION cgakin)
  else()
    # A plain build drops the extension next to the package sources so that
    # PYTHONPATH=python works without installing.
    # A plain build lays out an importable package in <build>/python/cgakin:
    # the extension plus links to the pure-Python sources, so that
    # PYTHONPATH=<build>/python pytest tests/python runs without installing.
    set(_pkg ${CMAKE_CURRENT_BINARY_DIR}/python/cgakin)
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_pkg})
    file(MAKE_DIRECTORY ${_pkg})
    file(GLOB _pyfiles CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/python/cgakin
         ${CMAKE_CURRENT_SOURCE_DIR}/python/cgakin/*)
    foreach(f ${_pyfiles})
      if(NOT f MATCHES "^_core\\..*\\.so$" AND NOT f STREQUAL "__pycache__")
        file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/python/cgakin/${f} ${_pkg}/${f} SYMBOLIC)
      endif()
    endforeach()
  endif()
endif()

# ---------------------------------------------------------------- tests
if(CGAKIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB CGAKIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/*.cpp)
  add_executable(cgakin_tests ${CGAKIN_TEST_SOURCES})
  target_link_libraries(cgakin_tests PRIVATE cgakin GTest::gtest GTest::gtest_main)
  # The source tree's path in one generated translation unit (not a -D on every source), so
  # that the test sources compile alike in every clone and a compiler cache reuses them.
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/test_source_dir.cpp
       CONTENT "namespace cgakin::test { const char* source_dir() noexcept { return \"${CMAKE_CURRENT_SOURCE_DIR}\"; } }\n")
  target_sources(cgakin_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/test_source_dir.cpp)
  include(GoogleTest)
  # OpenCV's sample pairs (data/fetch_opencv_samples.sh, from Debian's opencv-doc): a
  # fixture, so a plain `cmake --build build && ctest --test-dir build` has them too.
  add_test(NAME data.opencv_samples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/data/fetch_opencv_samples.sh)
  set_tests_properties(data.opencv_samples PROPERTIES FIXTURES_SETUP opencv_samples TIMEOUT 900)
  gtest_discover_tests(cgakin_tests DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED opencv_samples)
  # The ViSP oracle's tests (tests/visp, their own program), or a failing test saying ViSP is missing.
  cgakin_visp_tests()

  # The C++ snippets of the documentation: each a program, built here and run by ctest
  # docs.cpp.* (cmake/DocSnippets.cmake).
  include(DocSnippets)
  file(GLOB _doc_pages CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/docs/*.md)
  cgakin_doc_snippets(${CMAKE_CURRENT_SOURCE_DIR}/README.md ${_doc_pages})

  # The layer check (docs/design.md section 1): a translation unit that
  # includes a header of layer X builds as a source of X and stops with the
  # check's message as a source of the layer below X.  The tests build these
  # targets (excluded from `all`) one at a time in this build tree.
  set(_levels numeric 0 algebra 1 geometry 2 kinematics 3 ik 4 vision 5 control 6)
  # Each pair "<upper>;<lower>": a source of <upper> including an <upper> header
  # builds, a source of <lower> including it stops (control;ik: an ik source
  # reaching two layers up).
  foreach(_pair "algebra;numeric" "geometry;algebra" "kinematics;geometry" "ik;kinematics"
                "vision;ik" "control;vision" "control;ik")
    list(GET _pair 0 _upper)
    list(GET _pair 1 _lower)
    foreach(_src ${_upper} ${_lower})
      if(TEST layers.${_src}_source_includes_${_upper}_header)
        continue()
      endif()
      list(FIND _levels ${_src} _i)
      math(EXPR _i "${_i} + 1")
      list(GET _levels ${_i} _level)
      set(_t cgakin_layercheck_${_src}_uses_${_upper})
      add_library(${_t} OBJECT EXCLUDE_FROM_ALL tests/layers/uses_${_upper}.cpp)
      target_link_libraries(${_t} PRIVATE cgakin)
      target_compile_definitions(${_t} PRIVATE CGAKIN_LAYER_LEVEL=${_level})
      add_test(NAME layers.${_src}_source_includes_${_upper}_header
               COMMAND ${CMAKE_COMMAND} --build ${CMAKE_CURRENT_BINARY_DIR} --target ${_t})
      set_tests_properties(layers.${_src}_source_includes_${_upper}_header PROPERTIES
        RESOURCE_LOCK cgakin_build_tree TIMEOUT 300)
      if(_src STREQUAL _lower)
        set_tests_properties(layers.${_src}_source_includes_${_upper}_header PROPERTIES
          PASS_REGULAR_EXPRESSION "cgakin layer check: a header of the ${_upper} layer")
      endif()
    endforeach()
  endforeach()
endif()

# ---------------------------------------------------------------- benchmarks
if(CGAKIN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB CGAKIN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bench/*.cpp)
  foreach(src ${CGAKIN_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE cgakin benchmark::benchmark benchmark::benchmark_main)
  endforeach()
  # The visual-servoing benchmark times vpServo in the same process when ViSP is there.
  if(TARGET bench_visual_servo AND CGAKIN_VISP_FOUND)
    target_link_libraries(bench_visual_servo PRIVATE visp_oracle)
    target_compile_definitions(bench_visual_servo PRIVATE CGAKIN_BENCH_VISP=1)
  endif()
endif()

# ---------------------------------------------------------------- apps
if(CGAKIN_BUILD_APPS)
  file(GLOB CGAKIN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/apps/*.cpp)
  if(CGAKIN_BUILD_CLI AND CGAKIN_BUILD_TESTS)
    # `cgakin demo` checks its own results (exit code 1 on a failed check).
    add_test(NAME app.cgakin_demo COMMAND cgakin_cli demo)
    set_tests_properties(app.cgakin_demo PROPERTIES FIXTURES_REQUIRED opencv_samples)
  endif()
  foreach(src ${CGAKIN_APP_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE cgakin)
    if(CGAKIN_BUILD_TESTS)
      # The demo checks its own results (exit code 1 on a failed check): run it under ctest too.
      add_test(NAME app.${name} COMMAND ${name})
      set_tests_properties(app.${name} PROPERTIES FIXTURES_REQUIRED opencv_samples)
    endif()
  endforeach()
endif()

# ---------------------------------------------------------------- command-line tool
# `cgakin` (target cgakin_cli: the name cgakin is the library umbrella), one source per
# subcommand in cpp/apps/cli.  The demo's default data folder is this source tree's
# data/opencv-samples (or --data DIR, or $CGAKIN_DATA).
if(CGAKIN_BUILD_CLI)
  file(GLOB CGAKIN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/apps/cli/*.cpp)
  add_executable(cgakin_cli ${CGAKIN_CLI_SOURCES})
  set_target_properties(cgakin_cli PROPERTIES OUTPUT_NAME cgakin)
  target_link_libraries(cgakin_cli PRIVATE cgakin)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/cli_source_dir.cpp
       CONTENT "namespace cli { const char* source_dir() noexcept { return \"${CMAKE_CURRENT_SOURCE_DIR}\"; } }\n")
  target_sources(cgakin_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/cli_source_dir.cpp)
  if(DEFINED SKBUILD)
    # pip install . puts the tool into the environment's bin/ beside the module.
    install(TARGETS cgakin_cli DESTINATION ${SKBUILD_SCRIPTS_DIR})
  endif()
endif()

# ---------------------------------------------------------------- install / export
# cmake --install <build> [--prefix P]: the layer libraries, the headers, the tool, the
# committed calibration, and <P>/lib/cmake/cgakin/cgakinConfig.cmake with the targets
# cgakin::cgakin (umbrella) and cgakin::<layer>.  The static layers carry their link
# dependencies, so the config finds Eigen3, the OpenCV modules and tinyxml2 again.
if(NOT DEFINED SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(_cgakin_layers numeric algebra geometry kinematics ik vision control)
  set_target_properties(cgakin_options PROPERTIES EXPORT_NAME options)
  foreach(_l ${_cgakin_layers})
    set_target_properties(cgakin_${_l} PROPERTIES EXPORT_NAME ${_l})
    list(APPEND _cgakin_export cgakin_${_l})
  endforeach()
  install(TARGETS cgakin_options ${_cgakin_export} cgakin EXPORT cgakinTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY cpp/include/cgakin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(CGAKIN_BUILD_CLI)
    install(TARGETS cgakin_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(FILES data/stereo_opencv_samples.yml data/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/cgakin)
  set(_cgakin_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/cgakin)
  install(EXPORT cgakinTargets NAMESPACE cgakin:: DESTINATION ${_cgakin_cmakedir})
  set(CGAKIN_OPENCV_COMPONENTS core imgproc calib3d features2d imgcodecs videoio video)
  configure_package_config_file(cmake/cgakinConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cgakinConfig.cmake
                                INSTALL_DESTINATION ${_cgakin_cmakedir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cgakinConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cgakinConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cgakinConfigVersion.cmake
                cmake/FindOpenCVModules.cmake DESTINATION ${_cgakin_cmakedir})
  if(CGAKIN_BUILD_TESTS)
    # Install into a scratch prefix, then configure, build and run tests/consumer against it.
    add_test(NAME install.find_package_consumer
             COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_CURRENT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                     -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                     -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer/run.cmake)
    set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 300
                         PASS_REGULAR_EXPRESSION "consumer: ok")
  endif()
endif()

# ---------------------------------------------------------------- sanitizers and fuzzing
# CGAKIN_SANITIZE: every target (library layers, C++ tests, the Python extension)
# with AddressSanitizer + UndefinedBehaviorSanitizer (`make sanitize`, build/sanitize).
# CGAKIN_FUZZ (clang only): the libFuzzer targets of tests/fuzz (`make fuzz`,
# build/fuzz).  Without either, the fuzz inputs are replayed by ctest through
# cgakin_fuzz_replay, built by the normal compiler.
option(CGAKIN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(CGAKIN_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(CGAKIN_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(cgakin_options INTERFACE ${_san})
  target_link_options(cgakin_options INTERFACE ${_san})
endif()
set(_fuzz_targets urdf calibration camera_info)
if(CGAKIN_FUZZ)
  target_compile_options(cgakin_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(cgakin_options INTERFACE -fsanitize=address,undefined)
  foreach(_t ${_fuzz_targets})
    add_executable(fuzz_${_t} tests/fuzz/fuzz_${_t}.cpp)
    # only the layer of the loader (the URDF target needs no vision build)
    target_link_libraries(fuzz_${_t} PRIVATE $<IF:$<STREQUAL:${_t},urdf>,cgakin_kinematics,cgakin_vision>)
    target_compile_definitions(fuzz_${_t} PRIVATE CGAKIN_LIBFUZZER)
    target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
  endforeach()
elseif(CGAKIN_BUILD_TESTS)
  set(_fuzz_src tests/fuzz/replay.cpp)
  foreach(_t ${_fuzz_targets})
    list(APPEND _fuzz_src tests/fuzz/fuzz_${_t}.cpp)
  endforeach()
  add_executable(cgakin_fuzz_replay ${_fuzz_src})
  target_link_libraries(cgakin_fuzz_replay PRIVATE cgakin)
  foreach(_t ${_fuzz_targets})
    add_test(NAME fuzz.replay.${_t} COMMAND cgakin_fuzz_replay ${_t}
             ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/corpus/${_t} ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/regressions/${_t})
  endforeach()
endif()

# ---------------------------------------------------------------- the oracle stays out
# ViSP is linked by the tests and benchmarks only: stop here if a library target links it.
cgakin_assert_no_visp()
