# The C++ snippets of the documentation are programs that the build compiles and ctest runs.
#
# cgakin_doc_snippets(<markdown files...>): every fenced ```cpp block of the pages is a
# whole program (its own main) written to <build>/doc_snippets/<page>_<n>.cpp, built as
# the executable doc_<page>_<n> against cgakin::cgakin, and run by the ctest
# docs.cpp.<page>_<n>.  When the block is followed (after blank lines only) by a
# ```text block, that block is the program's expected standard output, compared exactly
# (tests/docs/run_snippet.cmake); otherwise the program must exit with 0.  The pages are
# configure dependencies, so editing a snippet re-extracts it.
function(cgakin_doc_snippets)
  set(_dir ${CMAKE_CURRENT_BINARY_DIR}/doc_snippets)
  file(MAKE_DIRECTORY ${_dir})
  set(_open "```cpp\n")
  set(_text_open "```text\n")
  set(_fence "\n```")
  foreach(_md ${ARGN})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_md})
    get_filename_component(_page ${_md} NAME_WE)
    string(MAKE_C_IDENTIFIER "${_page}" _page)
    file(READ ${_md} _rest)
    set(_n 0)
    while(TRUE)
      string(FIND "${_rest}" "${_open}" _at)
      if(_at EQUAL -1)
        break()
      endif()
      math(EXPR _at "${_at} + 7")
      string(SUBSTRING "${_rest}" ${_at} -1 _rest)
      string(FIND "${_rest}" "${_fence}" _end)
      if(_end EQUAL -1)
        message(FATAL_ERROR "${_md}: a ```cpp block without its closing fence")
      endif()
      string(SUBSTRING "${_rest}" 0 ${_end} _code)
      math(EXPR _end "${_end} + 4")
      string(SUBSTRING "${_rest}" ${_end} -1 _rest)
      math(EXPR _n "${_n} + 1")
      set(_name ${_page}_${_n})
      file(CONFIGURE OUTPUT ${_dir}/${_name}.cpp CONTENT "// generated from ${_md}, C++ snippet ${_n}\n${_code}\n" @ONLY)
      # The expected output: a ```text block right after this one.
      set(_expect "")
      string(REGEX MATCH "^[\n]*```text\n" _lead "${_rest}")
      if(_lead)
        string(LENGTH "${_lead}" _l)
        string(SUBSTRING "${_rest}" ${_l} -1 _after)
        string(FIND "${_after}" "${_fence}" _tend)
        string(SUBSTRING "${_after}" 0 ${_tend} _out)
        file(CONFIGURE OUTPUT ${_dir}/${_name}.expected CONTENT "${_out}\n" @ONLY)
        set(_expect ${_dir}/${_name}.expected)
      endif()
      add_executable(doc_${_name} ${_dir}/${_name}.cpp)
      target_link_libraries(doc_${_name} PRIVATE cgakin)
      set_target_properties(doc_${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_dir})
      add_test(NAME docs.cpp.${_name}
               COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:doc_${_name}> -DEXPECTED=${_expect}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/docs/run_snippet.cmake)
    endwhile()
  endforeach()
endfunction()
