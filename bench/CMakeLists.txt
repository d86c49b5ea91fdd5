# lobefx_bench(NAME src...): one Google Benchmark program (not run by CTest).
function(lobefx_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lobefx_core benchmark::benchmark)
endfunction()

lobefx_bench(bench_reference bench_reference.cpp)
lobefx_bench(bench_unit bench_unit.cpp)
lobefx_bench(bench_cosim bench_cosim.cpp)
target_link_libraries(bench_cosim PRIVATE lobefx_cosim)
# bench_unit times example scenes' plans.
target_compile_definitions(bench_unit PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
# bench_frame: the asset frame (Embree's primary rays; import + render + batch evaluation).
lobefx_bench(bench_frame bench_frame.cpp)
target_compile_definitions(bench_frame PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
