add_subdirectory(verilator)
# The command line, as a library so that tests drive it in-process.
add_library(lobefx_cli
  cli/run.cpp
  cli/csv_input.cpp
  cli/cmd_paper.cpp
  cli/cmd_coef.cpp
  cli/cmd_eval.cpp
  cli/cmd_eval_fixed.cpp
  cli/cmd_quant.cpp
  cli/cmd_emit_rtl.cpp
  cli/cmd_cosim.cpp
  cli/cmd_plan.cpp
  cli/cmd_run.cpp
  cli/plan_report.cpp
)
target_include_directories(lobefx_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_cli PUBLIC lobefx_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(lobefx_cli PUBLIC lobefx_cosim)

add_executable(lobefx main.cpp)
target_link_libraries(lobefx PRIVATE lobefx_cli)
