# Driver plugins shipped with grasp.
add_subdirectory(arm_dh)
add_subdirectory(camera_files)
add_subdirectory(camera_sim)
