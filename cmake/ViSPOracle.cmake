# ViSP, the oracle of the visual-servoing tests (tests/visp) and of the benchmark against
# vpServo (cpp/bench/bench_visual_servo.cpp).  Debian's libvisp-*-dev 3.5 packages ship
# headers and libraries but no VISPConfig.cmake, so the pieces are found by name and put
# into one imported target, visp_oracle.  No library target (cgakin_*) may link it:
# cgakin_assert_no_visp() at the end of CMakeLists.txt stops the configure if one does.
#
#   cgakin_find_visp()   sets CGAKIN_VISP_FOUND and, when found, the target visp_oracle.
function(cgakin_find_visp)
  # The headers sit in the multiarch include folder (visp3/... below
  # /usr/include/x86_64-linux-gnu); ViSP's own headers include OpenCV 4's.
  find_path(VISP_INCLUDE_DIR visp3/vs/vpServo.h
            PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE} x86_64-linux-gnu aarch64-linux-gnu)
  set(_missing "")
  if(NOT VISP_INCLUDE_DIR)
    list(APPEND _missing "visp3/vs/vpServo.h")
  endif()
  set(_libs "")
  # vs: vpServo; robot: vpSimulatorCamera; visual_features: vpFeaturePoint...;
  # vision: vpPose; core: matrices, vpExponentialMap.
  foreach(_m vs robot visual_features vision core)
    find_library(VISP_${_m}_LIBRARY NAMES visp_${_m})
    if(VISP_${_m}_LIBRARY)
      list(APPEND _libs ${VISP_${_m}_LIBRARY})
    else()
      list(APPEND _missing "libvisp_${_m}")
    endif()
  endforeach()
  if(_missing)
    set(CGAKIN_VISP_FOUND OFF PARENT_SCOPE)
    string(REPLACE ";" ", " _missing "${_missing}")
    message(WARNING "cgakin: ViSP NOT found (missing: ${_missing}).  The ViSP oracle tests cannot be built: "
                    "ctest will FAIL (test visp.found) until you install libvisp-vs-dev libvisp-robot-dev "
                    "libvisp-vision-dev (`make apt` does).")
    return()
  endif()
  if(NOT TARGET visp_oracle)
    add_library(visp_oracle INTERFACE IMPORTED GLOBAL)
    # An imported target's include folders are SYSTEM ones: ViSP's headers are not ours to warn about.
    set_target_properties(visp_oracle PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${VISP_INCLUDE_DIR};${OpenCVModules_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${_libs}")
  endif()
  set(CGAKIN_VISP_FOUND ON PARENT_SCOPE)
  message(STATUS "cgakin: ViSP oracle: ${VISP_INCLUDE_DIR}/visp3, ${VISP_vs_LIBRARY}")
endfunction()

# The ViSP oracle tests: cgakin_visp_tests from tests/visp/*.cpp when ViSP is found; else
# one test that fails with the reason (never a silent skip).
function(cgakin_visp_tests)
  if(CGAKIN_VISP_FOUND)
    file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/visp/*.cpp)
    add_executable(cgakin_visp_tests ${_src} ${CMAKE_CURRENT_BINARY_DIR}/generated/test_source_dir.cpp)
    target_include_directories(cgakin_visp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    target_link_libraries(cgakin_visp_tests PRIVATE cgakin visp_oracle GTest::gtest GTest::gtest_main)
    gtest_discover_tests(cgakin_visp_tests TEST_PREFIX visp. DISCOVERY_TIMEOUT 60)
  else()
    add_test(NAME visp.found COMMAND ${CMAKE_COMMAND} -E echo
             "ViSP missing: install libvisp-vs-dev libvisp-robot-dev libvisp-vision-dev (make apt), then reconfigure")
    set_tests_properties(visp.found PROPERTIES FAIL_REGULAR_EXPRESSION "ViSP missing")
  endif()
endfunction()

# Stop the configure if a library target links ViSP (the oracle is for tests and
# benchmarks only): the layers, their options and the umbrella.
function(cgakin_assert_no_visp)
  foreach(_t cgakin cgakin_options cgakin_numeric cgakin_algebra cgakin_geometry cgakin_kinematics cgakin_ik
             cgakin_vision cgakin_control _core cgakin_cli)
    if(NOT TARGET ${_t})
      continue()
    endif()
    foreach(_p LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(_l ${_t} ${_p})
      if(_l AND "${_l}" MATCHES "visp")
        message(FATAL_ERROR "cgakin: the target ${_t} links ViSP (${_p}: ${_l}); ViSP is an oracle of the "
                            "tests and benchmarks only")
      endif()
    endforeach()
  endforeach()
endfunction()
