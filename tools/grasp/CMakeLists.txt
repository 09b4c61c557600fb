# The `grasp` command-line tool: written against the public C ABI only (and the table of the
# paper's figures, src/core/paper.h, header-only constants).
add_executable(grasp_tool main.cpp cli.cpp cmd_model.cpp cmd_eval.cpp cmd_capture.cpp cmd_simulate.cpp sim_objects.cpp camera_rig.cpp cmd_demo.cpp report.cpp cmd_record.cpp figures.cpp cmd_bench.cpp
  ${PROJECT_SOURCE_DIR}/tools/plugin_check/plugin_check.cpp)
target_link_libraries(grasp_tool PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(grasp_tool PROPERTIES OUTPUT_NAME grasp)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(grasp_tool PRIVATE grasp nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(grasp_tool SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_include_directories(grasp_tool PRIVATE ${PROJECT_SOURCE_DIR}/src)
grasp_target_warnings(grasp_tool)
install(TARGETS grasp_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# grasp demo --judge physics: the MuJoCo judge, through libgrasp_physics's C ABI, when it is built.
if(TARGET grasp_physics)
  target_link_libraries(grasp_tool PRIVATE grasp_physics)
  target_compile_definitions(grasp_tool PRIVATE GRASP_TOOL_HAVE_PHYSICS)
endif()
