include(GoogleTest)

if(LOBEFX_FUZZ)
  add_subdirectory(fuzz)
endif()

# lobefx_test(NAME src...): one GoogleTest executable, each TEST registered with CTest.
function(lobefx_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lobefx_core GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

lobefx_test(test_models test_models.cpp)

lobefx_test(test_fixed_point test_fixed_point.cpp)
target_link_libraries(test_fixed_point PRIVATE systemc)
# Debian's libsystemc is built as C++17; its API-version symbol must match.
target_compile_definitions(test_fixed_point PRIVATE SC_CPLUSPLUS=201703L)
lobefx_test(test_tables test_tables.cpp)
lobefx_test(test_unit_model test_unit_model.cpp)
# test_quant: the *Slow* tests (large samples) are registered apart, label `slow`.
add_executable(test_quant test_quant.cpp)
target_link_libraries(test_quant PRIVATE lobefx_core GTest::gtest_main)
gtest_discover_tests(test_quant DISCOVERY_TIMEOUT 60 TEST_FILTER "-QuantSlow.*")
gtest_discover_tests(test_quant DISCOVERY_TIMEOUT 60 TEST_FILTER "QuantSlow.*" PROPERTIES LABELS slow)

lobefx_test(test_normalisation test_normalisation.cpp)
lobefx_test(test_paper test_paper.cpp)
lobefx_test(test_reference_mpfr test_reference_mpfr.cpp)
target_link_libraries(test_reference_mpfr PRIVATE PkgConfig::MPFR gmp)
lobefx_test(test_cli_reference test_cli_reference.cpp)
target_link_libraries(test_cli_reference PRIVATE lobefx_cli)
lobefx_test(test_cli_quant test_cli_quant.cpp)
target_link_libraries(test_cli_quant PRIVATE lobefx_cli)

lobefx_test(test_scene test_scene.cpp)
target_compile_definitions(test_scene PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")

lobefx_test(test_plan test_plan.cpp)
target_compile_definitions(test_plan PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
lobefx_test(test_cli_plan test_cli_plan.cpp)
target_link_libraries(test_cli_plan PRIVATE lobefx_cli)
target_compile_definitions(test_cli_plan PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
lobefx_test(test_stability test_stability.cpp)
lobefx_test(test_sphere_render test_sphere_render.cpp)
target_link_libraries(test_sphere_render PRIVATE PNG::PNG)
# Co-simulation of the verilated RTL (sim/verilator). The *Slow* tests (the
# narrow sweep with every material) are registered apart, label `slow`.
add_executable(test_cosim test_cosim.cpp)
target_link_libraries(test_cosim PRIVATE lobefx_cosim GTest::gtest_main)
target_compile_definitions(test_cosim PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
gtest_discover_tests(test_cosim DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow*" PROPERTIES LABELS rtl)
gtest_discover_tests(test_cosim DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow*" PROPERTIES LABELS slow)
lobefx_test(test_cli_cosim test_cli_cosim.cpp)
target_link_libraries(test_cli_cosim PRIVATE lobefx_cli)
target_compile_definitions(test_cli_cosim PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
lobefx_test(test_run test_run.cpp)
target_link_libraries(test_run PRIVATE lobefx_cli)
target_compile_definitions(test_run PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes"
  LOBEFX_BIN="$<TARGET_FILE:lobefx>")  # run as a process, to be sent SIGINT
add_dependencies(test_run lobefx)
# Units verilated at run time (the first run of a plan builds it: label rtl).
add_executable(test_runtime_verilate test_runtime_verilate.cpp)
target_link_libraries(test_runtime_verilate PRIVATE lobefx_cosim GTest::gtest_main)
target_compile_definitions(test_runtime_verilate PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
gtest_discover_tests(test_runtime_verilate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 900)
# Synthesis cross-check (Yosys; nextpnr-ice40 on narrow, about 20 s). The
# synth_ice40 of minimal (about 40 s on the shared machine) is labelled `slow`.
add_executable(test_synth test_synth.cpp)
target_link_libraries(test_synth PRIVATE lobefx_cli GTest::gtest_main)
target_compile_definitions(test_synth PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
gtest_discover_tests(test_synth DISCOVERY_TIMEOUT 60 TEST_FILTER "-SynthPnr.Minimal*"
  PROPERTIES LABELS rtl TIMEOUT 600)
# (one label only: gtest_discover_tests passes a list on unquoted)
gtest_discover_tests(test_synth DISCOVERY_TIMEOUT 60 TEST_FILTER "SynthPnr.Minimal*"
  PROPERTIES LABELS slow TIMEOUT 600)
