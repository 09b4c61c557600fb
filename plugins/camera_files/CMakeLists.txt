# camera_files: replays real captures (organized PCD files, RGB-D PNG folders).
# PCL (PCD files) and libpng (RGB-D PNGs) are linked into this driver only, never into libgrasp.
find_package(PCL 1.10 REQUIRED COMPONENTS common io)
find_package(PNG REQUIRED)

grasp_add_plugin(grasp_camera_files camera_files.cpp pcd_reader.cpp rgbd_reader.cpp png_reader.cpp)
target_include_directories(grasp_camera_files PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(grasp_camera_files SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(grasp_camera_files PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(grasp_camera_files PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
  PNG::PNG nlohmann_json::nlohmann_json)
