# Driver plugins shipped with grasp.
add_subdirectory(arm_dh)
add_subdirectory(camera_files)
add_subdirectory(camera_sim)

# arm_urdf needs urdfdom (Debian: liburdfdom-dev).
grasp_find_optional(GRASP_BUILD_URDF urdfdom)
if(urdfdom_FOUND)
  add_subdirectory(arm_urdf)
  message(STATUS "grasp: the arm_urdf driver (urdfdom) is built")
elseif(NOT GRASP_BUILD_URDF STREQUAL "OFF")
  message(STATUS "grasp: urdfdom not found: no arm_urdf driver")
endif()
