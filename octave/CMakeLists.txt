# Octave/MATLAB MEX gateway (H8, issue #15 §2): build/octave/tsgflow_run.mex with
# Debian's mkoctfile (liboctave-dev), linked to libtsgflow.so; off without mkoctfile.
find_program(TSG_MKOCTFILE mkoctfile)
find_program(TSG_OCTAVE_CLI octave-cli)
if(NOT TSG_MKOCTFILE)
  message(STATUS "tsgflow: Octave gateway off (needs mkoctfile, liboctave-dev)")
  return()
endif()
set(TSG_OCT_DIR ${PROJECT_BINARY_DIR}/octave)
add_custom_command(
  OUTPUT ${TSG_OCT_DIR}/tsgflow_run.mex
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TSG_OCT_DIR}
  COMMAND ${TSG_MKOCTFILE} --mex -o ${TSG_OCT_DIR}/tsgflow_run.mex
          ${CMAKE_CURRENT_SOURCE_DIR}/tsgflow_run.c -I${PROJECT_SOURCE_DIR}/include
          -L$<TARGET_FILE_DIR:tsgflow_shared> -ltsgflow -Wl,-rpath,$<TARGET_FILE_DIR:tsgflow_shared>
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tsgflow_run.c tsgflow_shared
  COMMENT "mkoctfile --mex tsgflow_run.c")
add_custom_target(tsgflow_octave ALL DEPENDS ${TSG_OCT_DIR}/tsgflow_run.mex)
if(TSG_BUILD_TESTS AND TSG_OCTAVE_CLI)
  add_test(NAME octave_tsgflow_run
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/octave/run.sh ${TSG_OCTAVE_CLI}
                   $<TARGET_FILE:tsgflow> ${PROJECT_SOURCE_DIR} ${TSG_OCT_DIR}
                   ${PROJECT_BINARY_DIR}/tests/octave.work)
  set_tests_properties(octave_tsgflow_run PROPERTIES TIMEOUT 300 LABELS octave)
endif()
