# Octave/MATLAB MEX gateway (H8, H12; issue #15 §2): build/octave/tsgflow_*.mex with
# Debian's mkoctfile (liboctave-dev), linked to libtsgflow.so; off without mkoctfile.
find_program(TSG_MKOCTFILE mkoctfile)
find_program(TSG_OCTAVE_CLI octave-cli)
if(NOT TSG_MKOCTFILE)
  message(STATUS "tsgflow: Octave gateway off (needs mkoctfile, liboctave-dev)")
  return()
endif()
set(TSG_OCT_DIR ${PROJECT_BINARY_DIR}/octave)
# one MEX file per function; tsgflow_generate also compiles the generator option table
# shared with the Python module (genopts.c, a link to python/src/genopts.c)
set(TSG_OCT_MEX "")
foreach(fn tsgflow_run tsgflow_generate tsgflow_modes tsgflow_equilibrium)
  set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/${fn}.c)
  if(fn STREQUAL "tsgflow_generate")
    list(APPEND srcs ${PROJECT_SOURCE_DIR}/python/src/genopts.c)
  endif()
  add_custom_command(
    OUTPUT ${TSG_OCT_DIR}/${fn}.mex
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TSG_OCT_DIR}/obj-${fn}
    COMMAND ${CMAKE_COMMAND} -E chdir ${TSG_OCT_DIR}/obj-${fn}
            ${TSG_MKOCTFILE} --mex -o ${TSG_OCT_DIR}/${fn}.mex ${srcs}
            -I${CMAKE_CURRENT_SOURCE_DIR} -I${PROJECT_SOURCE_DIR}/include
            -L$<TARGET_FILE_DIR:tsgflow_shared> -ltsgflow -Wl,-rpath,$<TARGET_FILE_DIR:tsgflow_shared>
    DEPENDS ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/oct_common.h ${PROJECT_SOURCE_DIR}/python/src/genopts.h
            tsgflow_shared
    COMMENT "mkoctfile --mex ${fn}.c")
  list(APPEND TSG_OCT_MEX ${TSG_OCT_DIR}/${fn}.mex)
endforeach()
add_custom_target(tsgflow_octave ALL DEPENDS ${TSG_OCT_MEX})
if(TSG_BUILD_TESTS AND TSG_OCTAVE_CLI)
  add_test(NAME octave_tsgflow_run
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/octave/run.sh ${TSG_OCTAVE_CLI}
                   $<TARGET_FILE:tsgflow> ${PROJECT_SOURCE_DIR} ${TSG_OCT_DIR}
                   ${PROJECT_BINARY_DIR}/tests/octave.work)
  set_tests_properties(octave_tsgflow_run PROPERTIES TIMEOUT 300 LABELS octave)
  add_test(NAME octave_tsgflow_statics
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/octave/statics.sh ${TSG_OCTAVE_CLI}
                   $<TARGET_FILE:tsgflow> ${PROJECT_SOURCE_DIR} ${TSG_OCT_DIR}
                   ${PROJECT_BINARY_DIR}/tests/octave-statics.work)
  set_tests_properties(octave_tsgflow_statics PROPERTIES TIMEOUT 300 LABELS octave)
  # Under ASan the MEX files (linked with the instrumented library) are loaded into the
  # uninstrumented octave-cli: the ASan runtime comes first, and leak detection is off for
  # the interpreter process (the C tests check the library's own leaks).
  if(TSG_SANITIZE AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE TSG_OCT_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    set_property(TEST octave_tsgflow_run octave_tsgflow_statics APPEND PROPERTY ENVIRONMENT
                 "LD_PRELOAD=${TSG_OCT_LIBASAN}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()
