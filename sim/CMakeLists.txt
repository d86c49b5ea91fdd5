add_subdirectory(cosim)
add_subdirectory(synth)
add_subdirectory(dpi)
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
  cli/run_steps.cpp
  cli/run_coverage.cpp
  cli/run_report.cpp
  cli/report_dir.cpp
  cli/sigint.cpp
  cli/std_streams.cpp
  cli/cosim_json.cpp
  cli/cmd_synth.cpp
  cli/synth_closure.cpp
  cli/cmd_equiv.cpp
  cli/cmd_merge.cpp
  cli/merge.cpp
  cli/merge_checks.cpp
  cli/merge_fields.cpp
  cli/json_strict.cpp
  cli/cmd_vectors.cpp
  cli/cmd_import.cpp
  cli/unit_rtl.cpp
  cli/gate_power.cpp
  cli/vectors_dir.cpp
  cli/plan_report.cpp
  cli/version.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
)
# The git revision, re-read at every build (cmake/git_revision.cmake writes
# the file only when it changes).
add_custom_target(lobefx_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
  COMMENT "git revision for lobefx --version")
add_dependencies(lobefx_cli lobefx_git_revision)
target_compile_definitions(lobefx_cli PRIVATE LOBEFX_VERSION="${PROJECT_VERSION}")
target_include_directories(lobefx_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_cli PUBLIC lobefx_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(lobefx_cli PUBLIC lobefx_cosim lobefx_synth)

add_executable(lobefx main.cpp)
target_link_libraries(lobefx PRIVATE lobefx_cli)

# Every scene in sim/scenes/ (a glob, re-read at build time: a new scene is
# covered without editing this file):
#   cosim_scene_*  its unit verilated at run time into the build tree's cache
#                  (lobefx cosim --scene), directed corners, then random
#                  vectors under input gaps and back-pressure; exit code 1 on
#                  any mismatch
#   run_scene_*    the main job, without synthesis, with few co-simulation
#                  vectors (the default --samples plans the same unit, so both
#                  share one verilated cache entry)
file(GLOB scene_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.toml)
foreach(path ${scene_files})
  get_filename_component(scene ${path} NAME_WLE)
  add_test(NAME cosim_scene_${scene}
    COMMAND lobefx cosim --scene ${path} --directed --vectors 50000 --stall 0.2 --gap 0.1 --seed 7)
  set_tests_properties(cosim_scene_${scene} PROPERTIES LABELS rtl TIMEOUT 900 FIXTURES_SETUP vl_${scene})
  add_test(NAME run_scene_${scene}
    COMMAND lobefx run ${path} --no-synth --cosim-vectors 1000
            --out ${CMAKE_CURRENT_BINARY_DIR}/run_reports/${scene})
  set_tests_properties(run_scene_${scene} PROPERTIES LABELS rtl TIMEOUT 900 FIXTURES_REQUIRED vl_${scene})
endforeach()
