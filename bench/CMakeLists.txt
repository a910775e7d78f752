# Benchmarks (option TSG_BUILD_BENCH; `make bench` builds build-bench in Release and runs
# bench/run.sh). They link the static library and may include private headers from src/.
set(TSG_BENCH_PROGRAMS bench_scale bench_ex1 bench_fixed_step bench_stiff)
# The programs (and headers) that measure internals on purpose: they alone may include
# private headers of src/ (tests/cli/public_headers.sh checks every other bench file).
set(TSG_BENCH_INTERNAL bench_scale bench_ex1 bench_common mujoco_compare bench_stiff)
foreach(name ${TSG_BENCH_PROGRAMS})
  add_executable(${name} ${name}.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TSG_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS})
endforeach()

# Whole-process timing (paired rounds of several commands): needs nothing of tsgflow.
add_executable(proc_time proc_time.c)
target_include_directories(proc_time PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(proc_time PRIVATE ${TSG_WARN})
target_compile_definitions(proc_time PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(proc_time PRIVATE m)

# Side by side with MuJoCo, only where Debian's libmujoco-dev (or another MuJoCo) is found.
find_package(mujoco QUIET)
if(mujoco_FOUND)
  add_executable(mujoco_compare mujoco_compare.c)
  target_include_directories(mujoco_compare PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(mujoco_compare PRIVATE ${TSG_WARN})
  target_compile_definitions(mujoco_compare PRIVATE _POSIX_C_SOURCE=200809L
    TSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mujoco_compare PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS} mujoco::mujoco)
  add_executable(mujoco_run mujoco_run.c) # a MuJoCo user's program, for process timing
  target_compile_options(mujoco_run PRIVATE ${TSG_WARN})
  target_link_libraries(mujoco_run PRIVATE mujoco::mujoco)
  message(STATUS "bench: MuJoCo ${mujoco_VERSION} found, building mujoco_compare and mujoco_run")
else()
  message(STATUS "bench: MuJoCo not found, mujoco_compare not built")
endif()
