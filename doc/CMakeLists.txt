# Generated documentation. `docs`: doc/cli.md from the built lobefx's own help
# (CTest docs_cli_current checks it). `results`: doc/results.md and its
# pictures from the commands it quotes, run on this build (minutes; not a test).
add_custom_target(docs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gen/cli.sh $<TARGET_FILE:lobefx> ${CMAKE_CURRENT_SOURCE_DIR}/cli.md
  DEPENDS lobefx
  COMMENT "doc/cli.md from lobefx --help"
  VERBATIM)
add_custom_target(results
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gen/results.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS lobefx bench_unit bench_reference
  COMMENT "doc/results.md: running the commands it quotes"
  USES_TERMINAL
  VERBATIM)
