add_executable(tdk_cli main.cpp)
set_target_properties(tdk_cli PROPERTIES OUTPUT_NAME tdk)
target_link_libraries(tdk_cli PRIVATE tdk::tdk CLI11::CLI11 tdk::options)

# The man page and the shell completions, written by the built tdk from its own command-line
# definitions (the registry and the global flags), so they never drift from the program.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/tdk.1 ${CMAKE_CURRENT_BINARY_DIR}/tdk.bash ${CMAKE_CURRENT_BINARY_DIR}/_tdk
  COMMAND sh -c "\"$0\" --man > tdk.1" $<TARGET_FILE:tdk_cli>
  COMMAND sh -c "\"$0\" --completion bash > tdk.bash" $<TARGET_FILE:tdk_cli>
  COMMAND sh -c "\"$0\" --completion zsh > _tdk" $<TARGET_FILE:tdk_cli>
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  DEPENDS tdk_cli
  COMMENT "tdk: man page and shell completions"
  VERBATIM)
add_custom_target(tdk_cli_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/tdk.1)

include(GNUInstallDirs)
install(TARGETS tdk_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tdk.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tdk.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME tdk)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_tdk DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions)
