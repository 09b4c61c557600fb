# Driver plugins shipped with grasp (camera_sim lives with the simulator).
add_subdirectory(arm_dh)
add_subdirectory(camera_files)
