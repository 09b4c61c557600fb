# camera_sim: a camera driver over the simulator (static grasp_sim inside; never libgrasp).
grasp_add_plugin(grasp_camera_sim camera_sim.cpp)
target_include_directories(grasp_camera_sim PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(grasp_camera_sim PRIVATE grasp_sim grasp_core nlohmann_json::nlohmann_json)
