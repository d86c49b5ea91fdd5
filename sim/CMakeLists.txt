add_executable(lobefx
  main.cpp
)
target_link_libraries(lobefx PRIVATE lobefx_cli)
