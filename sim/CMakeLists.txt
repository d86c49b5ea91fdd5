add_subdirectory(verilator)
add_subdirectory(synth)
# The command line, as a library so that tests drive it in-process.
add_library(lobefx_cli
  cli/run.cpp
  cli/csv_input.cpp
  cli/flag_checks.cpp
  cli/cmd_paper.cpp
  cli/cmd_coef.cpp
  cli/cmd_eval.cpp
  cli/cmd_eval_fixed.cpp
  cli/cmd_quant.cpp
  cli/cmd_emit_rtl.cpp
  cli/cmd_cosim.cpp
  cli/cmd_plan.cpp
  cli/cmd_run.cpp
  cli/cmd_synth.cpp
  cli/unit_rtl.cpp
  cli/plan_report.cpp
)
target_include_directories(lobefx_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_cli PUBLIC lobefx_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(lobefx_cli PUBLIC lobefx_cosim lobefx_synth)

add_executable(lobefx main.cpp)
target_link_libraries(lobefx PRIVATE lobefx_cli)
target_compile_definitions(lobefx_cli PRIVATE LOBEFX_HDL_DIR="${PROJECT_SOURCE_DIR}/hdl")

# The RTL emitted for each example scene's plan lints clean (lobefx emit-rtl SCENE).
foreach(scene builtin glossy mixed glossmap glossmap-mixed extreme)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/emitted/${scene})
  if(scene STREQUAL "builtin")
    set(arg "")
  else()
    set(arg ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${scene}.toml)
  endif()
  add_test(NAME rtl_lint_scene_${scene}
    COMMAND bash -c "set -e; rm -rf '${dir}'; '$<TARGET_FILE:lobefx>' emit-rtl ${arg} --out '${dir}' >/dev/null; '${VERILATOR_BIN}' --lint-only -Wall --top-module lobefx_top '${dir}'/lobefx_cfg_pkg.sv '${dir}'/lobefx_round.sv '${dir}'/lobefx_stage_*.sv '${dir}'/lobefx_top.sv")
  set_tests_properties(rtl_lint_scene_${scene} PROPERTIES LABELS rtl)
endforeach()

# Bit-exact co-simulation of specialised plans, verilated at run time into the
# build tree's cache (lobefx cosim --scene): directed corners, then random
# vectors under input gaps and back-pressure. Exit code 1 on any mismatch.
foreach(scene glossy mixed glossmap glossmap-mixed extreme)
  add_test(NAME cosim_scene_${scene}
    COMMAND lobefx cosim --scene ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${scene}.toml --directed
            --vectors 50000 --stall 0.2 --gap 0.1 --seed 7)
  set_tests_properties(cosim_scene_${scene} PROPERTIES LABELS rtl TIMEOUT 900)
endforeach()

# The main job on every scene in sim/scenes/ (a glob, re-read at build time:
# a new scene is covered without editing this file), without synthesis, with
# few co-simulation vectors. The default --samples plans the same unit as
# cosim_scene_*, so both share one verilated cache entry.
file(GLOB run_scene_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.toml)
foreach(path ${run_scene_files})
  get_filename_component(scene ${path} NAME_WLE)
  add_test(NAME run_scene_${scene}
    COMMAND lobefx run ${path} --no-synth --cosim-vectors 1000
            --out ${CMAKE_CURRENT_BINARY_DIR}/run_reports/${scene})
  set_tests_properties(run_scene_${scene} PROPERTIES LABELS rtl TIMEOUT 900)
endforeach()
