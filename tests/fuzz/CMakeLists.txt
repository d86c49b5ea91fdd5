# Fuzz targets: need clang's libFuzzer (configure with CXX=clang++ -DLOBEFX_FUZZ=ON).
add_executable(fuzz_scene fuzz_scene.cpp)
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_scene PRIVATE lobefx_core)
