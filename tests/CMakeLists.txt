# Every tests/<module>/test_*.c is one ctest executable (named module_file), linked with
# the static library and allowed to include private headers from src/.
# Every tests/cli/*.sh is a ctest script run with the tsgflow binary and the source dir.
# Labels: "c" or "cli"; C tests are "quick" (run by `make memcheck` under valgrind, so
# seconds natively) except those listed in TSG_SLOW_TESTS, which are "slow".
# (more than ~1 s natively, so minutes under valgrind: `make memcheck` must stay a few
# minutes of .ci/run; the sanitizer stage runs them all)
set(TSG_SLOW_TESTS dynamics_test_analytic dynamics_test_invariants plots_test_plots
    io_test_load model_test_generators fluid_test_added_mass integration_test_events)
file(GLOB_RECURSE TSG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.c)
foreach(src ${TSG_TEST_SOURCES})
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(mod ${dir} NAME)
  get_filename_component(base ${src} NAME_WE)
  set(name ${mod}_${base})
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TSG_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TSG_BINARY_DIR="${PROJECT_BINARY_DIR}"
    TSG_PROJECT_VERSION="${PROJECT_VERSION}")
  if(mod STREQUAL "plots" OR name STREQUAL "io_test_locale")
    target_link_libraries(${name} PRIVATE tsgflow_plot_static)
  endif()
  target_link_libraries(${name} PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS})
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # exit status 77: the test could not check anything here; ctest says "Skipped"
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  if(name IN_LIST TSG_SLOW_TESTS)
    set_tests_properties(${name} PROPERTIES LABELS "c;slow")
  else()
    set_tests_properties(${name} PROPERTIES LABELS "c;quick")
  endif()
endforeach()

string(REPLACE ";" " " TSG_SAN_FLAGS_STR "${TSG_SAN_FLAGS}")
file(GLOB TSG_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${TSG_CLI_TESTS})
  get_filename_component(base ${script} NAME_WE)
  add_test(NAME cli_${base}
           COMMAND bash ${script} $<TARGET_FILE:tsgflow> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${base}.work)
  set_tests_properties(cli_${base} PROPERTIES TIMEOUT 300 LABELS cli)
  if(TSG_SANITIZE)
    # scripts that compile against the library (install_consumer) need the same flags
    set_tests_properties(cli_${base} PROPERTIES ENVIRONMENT "TSG_SANITIZE_FLAGS=${TSG_SAN_FLAGS_STR}")
  endif()
endforeach()
if(TSG_SANITIZE AND TEST cli_sweep_mpi)
  # OpenMPI unloads its components at MPI_Finalize and leaves their allocations behind
  # (stacks in "<unknown module>" that no suppression can name): leak detection is off for
  # the MPI sweep only; ASan and UBSan stay on, and cli_sweep checks the same code serially.
  set_property(TEST cli_sweep_mpi APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
