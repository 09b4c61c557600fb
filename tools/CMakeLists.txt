add_subdirectory(plugin_check)
add_subdirectory(grasp)
