# Synthesis of emitted RTL with Yosys and nextpnr-ice40 (lobefx synth).
add_library(lobefx_synth synth_report.cpp tool.cpp)
target_include_directories(lobefx_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_synth PUBLIC nlohmann_json::nlohmann_json)
