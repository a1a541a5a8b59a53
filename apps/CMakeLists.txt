# The beamlqr command line: one file per subcommand. Everything but main() is a library, so
# that the parser's fuzz target (tests/fuzz) links the same parser.
add_library(beamlqr_cli_commands STATIC
  command_line.cpp
  cli_support.cpp
  memory_estimate.cpp
  progress.cpp
  time_estimate.cpp
  roots_command.cpp
  kernel_command.cpp
  fem_command.cpp
  lqr_command.cpp
  locality_command.cpp
  convergence_command.cpp
  law_command.cpp)
target_include_directories(beamlqr_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(beamlqr_cli_commands
  PUBLIC beamlqr::beamlqr CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE beamlqr_warnings)
target_compile_definitions(beamlqr_cli_commands PRIVATE BEAMLQR_VERSION="${PROJECT_VERSION}")

add_executable(beamlqr_cli main.cpp)
set_target_properties(beamlqr_cli PROPERTIES OUTPUT_NAME beamlqr)
target_link_libraries(beamlqr_cli PRIVATE beamlqr_cli_commands beamlqr_warnings)
install(TARGETS beamlqr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
