# The beamlqr command line: one file per subcommand.
add_executable(beamlqr_cli
  main.cpp
  cli_support.cpp
  roots_command.cpp
  kernel_command.cpp
  fem_command.cpp
  lqr_command.cpp
  locality_command.cpp
  convergence_command.cpp)
set_target_properties(beamlqr_cli PROPERTIES OUTPUT_NAME beamlqr)
target_link_libraries(beamlqr_cli PRIVATE beamlqr::beamlqr CLI11::CLI11
                      nlohmann_json::nlohmann_json beamlqr_warnings)
install(TARGETS beamlqr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(beamlqr_cli PRIVATE BEAMLQR_VERSION="${PROJECT_VERSION}")
