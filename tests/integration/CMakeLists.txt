# ThreadSanitizer check of the thread model (tsgflow.h "Thread model"): the library built
# once more with -fsanitize=thread and tests/integration/test_threads.c linked against it.
# Skipped (not registered) where the compiler cannot build and link -fsanitize=thread,
# and under TSG_SANITIZE (ASan and TSan exclude each other).
include(CheckCSourceCompiles)
option(TSG_TSAN_TEST "Build the ThreadSanitizer test of two simulations in two threads" ON)
if(TSG_TSAN_TEST AND NOT TSG_SANITIZE)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=thread)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=thread)
  check_c_source_compiles("int main(void) { return 0; }" TSG_HAVE_TSAN)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
endif()
if(TSG_TSAN_TEST AND NOT TSG_SANITIZE AND TSG_HAVE_TSAN)
  find_package(Threads REQUIRED)
  # the library's own sources, include directories, definitions and libraries, as
  # tsgflow_static has them at generation time (blocks after this one add HDF5)
  get_target_property(tsan_src tsgflow_static SOURCES)
  add_library(tsgflow_tsan STATIC ${tsan_src})
  target_include_directories(tsgflow_tsan PUBLIC $<TARGET_PROPERTY:tsgflow_static,INCLUDE_DIRECTORIES>)
  target_compile_options(tsgflow_tsan PRIVATE -fsanitize=thread -g -O1 -ffp-contract=off)
  target_compile_definitions(tsgflow_tsan PRIVATE $<TARGET_PROPERTY:tsgflow_static,COMPILE_DEFINITIONS>)
  target_link_libraries(tsgflow_tsan PUBLIC $<TARGET_PROPERTY:tsgflow_static,LINK_LIBRARIES> Threads::Threads)
  add_executable(integration_test_threads_tsan ${CMAKE_CURRENT_SOURCE_DIR}/test_threads.c)
  target_include_directories(integration_test_threads_tsan PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(integration_test_threads_tsan PRIVATE -fsanitize=thread -g)
  target_link_options(integration_test_threads_tsan PRIVATE -fsanitize=thread)
  target_compile_definitions(integration_test_threads_tsan PRIVATE _POSIX_C_SOURCE=200809L
    TSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(integration_test_threads_tsan PRIVATE tsgflow_tsan)
  add_test(NAME integration_test_threads_tsan COMMAND integration_test_threads_tsan)
  set_tests_properties(integration_test_threads_tsan PROPERTIES TIMEOUT 120 LABELS "c;slow"
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()
