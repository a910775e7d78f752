# libFuzzer targets (TSG_BUILD_FUZZ=ON, clang only): fuzz_loader and fuzz_builder.
#
# The library sources are compiled once more into tsgflow_fuzzlib, a static library
# instrumented for coverage (fuzzer-no-link) and checked by ASan + UBSan; the two fuzz
# targets link it with -fsanitize=fuzzer. UBSan does not recover: undefined behaviour is
# a crash that libFuzzer records with its reproducer. Run them with fuzz/run.sh.
# fuzz_loader_replay and fuzz_builder_replay are the same targets with a plain main()
# (replay_main.c) against the uninstrumented library, for replaying a corpus under
# valgrind (uninitialised reads, which the sanitizers do not see).
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TSG_BUILD_FUZZ needs clang (libFuzzer): configure with CC=clang, "
                      "got ${CMAKE_C_COMPILER_ID} (${CMAKE_C_COMPILER})")
endif()
if(TSG_SANITIZE)
  message(FATAL_ERROR "TSG_BUILD_FUZZ brings its own sanitizers: configure without TSG_SANITIZE")
endif()

set(TSG_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=all
                 -fno-omit-frame-pointer -g)

add_library(tsgflow_fuzzlib STATIC ${TSG_SOURCES})
target_include_directories(tsgflow_fuzzlib
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${KLU_INCLUDE})
# the library's own warnings, but never -Werror here: a warning of a newer clang in a
# library file must not stop the fuzzing (the main build is the warnings gate)
target_compile_options(tsgflow_fuzzlib PRIVATE -Wall -Wextra -ffp-contract=off
                       -fsanitize=fuzzer-no-link ${TSG_FUZZ_SAN})
target_compile_definitions(tsgflow_fuzzlib PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(tsgflow_fuzzlib PUBLIC ${TSG_PRIVATE_LIBS})

foreach(name fuzz_loader fuzz_builder)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(${name} PRIVATE ${TSG_WARN} -Werror -fsanitize=fuzzer ${TSG_FUZZ_SAN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${TSG_FUZZ_SAN})
  target_link_libraries(${name} PRIVATE tsgflow_fuzzlib)
endforeach()

# the uninstrumented library, with DWARF 4 debug information (valgrind 3.19 cannot read
# clang 14's DWARF 5)
add_library(tsgflow_replaylib STATIC ${TSG_SOURCES})
target_include_directories(tsgflow_replaylib
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${KLU_INCLUDE})
target_compile_options(tsgflow_replaylib PRIVATE -Wall -Wextra -ffp-contract=off -gdwarf-4)
target_compile_definitions(tsgflow_replaylib PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(tsgflow_replaylib PUBLIC ${TSG_PRIVATE_LIBS})
foreach(name fuzz_loader fuzz_builder)
  add_executable(${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c
                 ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.c)
  target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(${name}_replay PRIVATE ${TSG_WARN} -Werror -gdwarf-4)
  target_compile_definitions(${name}_replay PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${name}_replay PRIVATE tsgflow_replaylib)
endforeach()
