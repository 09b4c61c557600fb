# arm_dh: generic serial arm from a DH table (presets wam7, panda, ur5).
# arm_dh_kinematics holds the chain, presets and configuration, shared by the driver and the
# internal tests; the driver itself links no grasp library.
add_library(arm_dh_kinematics STATIC dh_chain.cpp presets.cpp config.cpp)
target_include_directories(arm_dh_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${PROJECT_SOURCE_DIR}/plugins ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(arm_dh_kinematics PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
grasp_target_warnings(arm_dh_kinematics)

grasp_add_plugin(grasp_arm_dh arm_dh.cpp)
target_link_libraries(grasp_arm_dh PRIVATE arm_dh_kinematics)

# The same arm without its own IK: exercises the host's numeric fallback (tests, checker).
# Not installed: it lives in the build tree's plugin folder only.
add_library(grasp_arm_dh_fk_only MODULE arm_dh.cpp)
set_target_properties(grasp_arm_dh_fk_only PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${GRASP_PLUGIN_BUILD_DIR})
target_include_directories(grasp_arm_dh_fk_only PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/plugins)
target_compile_definitions(grasp_arm_dh_fk_only PRIVATE GRASP_ARM_DH_FK_ONLY)
target_link_libraries(grasp_arm_dh_fk_only PRIVATE arm_dh_kinematics)
grasp_plugin_link_options(grasp_arm_dh_fk_only)
grasp_target_warnings(grasp_arm_dh_fk_only)

# grasp-dh-to-urdf: the URDF of a DH configuration (data/arms/urdf/*.urdf are its output for
# the presets; a test regenerates and compares them).
add_executable(grasp_dh_to_urdf dh_to_urdf.cpp)
set_target_properties(grasp_dh_to_urdf PROPERTIES OUTPUT_NAME grasp-dh-to-urdf)
target_include_directories(grasp_dh_to_urdf PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
target_link_libraries(grasp_dh_to_urdf PRIVATE arm_dh_kinematics nlohmann_json::nlohmann_json)
grasp_target_warnings(grasp_dh_to_urdf)
install(TARGETS grasp_dh_to_urdf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
