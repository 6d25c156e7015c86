file(GLOB AXZB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(axzb_cli ${AXZB_CLI_SOURCES})
set_target_properties(axzb_cli PROPERTIES OUTPUT_NAME axzb
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(axzb_cli PRIVATE axzb axzb_simulation axzb_app CLI11::CLI11)
install(TARGETS axzb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# axzb study draws its plots with scripts/plot_study.py: installed to
# share/axzb/, found there relative to the binary, else in this source tree
# (cli_study.cc; defined for the whole target so that it joins a unity batch).
target_compile_definitions(axzb_cli PRIVATE AXZB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
axzb_unity_sources(axzb_cli)
target_compile_options(axzb_cli PRIVATE ${AXZB_CLI_CXX_FLAGS_LIST})
axzb_link_library_code_first(axzb_cli "${AXZB_CLI_CXX_FLAGS}" axzb axzb_simulation axzb_app)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_study.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/axzb)
