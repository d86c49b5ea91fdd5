include(GoogleTest)

# lobefx_test(NAME src...): one GoogleTest executable, each TEST registered with CTest.
function(lobefx_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lobefx_core GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

lobefx_test(test_models test_models.cpp)
