# grasp-plugin-check: conformance run for driver plugins, against the public API only.
add_executable(grasp_plugin_check main.cpp plugin_check.cpp)
set_target_properties(grasp_plugin_check PROPERTIES OUTPUT_NAME grasp-plugin-check)
target_link_libraries(grasp_plugin_check PRIVATE grasp ${CMAKE_DL_LIBS})
grasp_target_warnings(grasp_plugin_check)
install(TARGETS grasp_plugin_check RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
