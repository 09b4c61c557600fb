# arm_urdf: any serial chain of a URDF file (urdfdom, no ROS). Built when urdfdom is found.
# arm_urdf_kinematics holds the chain and configuration, shared by the driver and the tests.
# TinyXML (urdfdom's own XML parser; Debian: libtinyxml-dev) checks a URDF's joint graph first.
find_library(GRASP_TINYXML tinyxml REQUIRED)
add_library(arm_urdf_kinematics STATIC serial_chain.cpp config.cpp)
target_include_directories(arm_urdf_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${PROJECT_SOURCE_DIR}/plugins ${PROJECT_SOURCE_DIR}/include ${urdfdom_INCLUDE_DIRS})
target_link_libraries(arm_urdf_kinematics PUBLIC Eigen3::Eigen
  PRIVATE arm_dh_kinematics nlohmann_json::nlohmann_json urdfdom::urdfdom_model ${urdfdom_LIBRARIES} ${GRASP_TINYXML})
grasp_target_warnings(arm_urdf_kinematics)

grasp_add_plugin(grasp_arm_urdf arm_urdf.cpp)
target_link_libraries(grasp_arm_urdf PRIVATE arm_urdf_kinematics)
# The URDFs generated from arm_dh's presets, where ros/config/grasp_ros.yaml names them.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/arms/urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/grasp/arms)
