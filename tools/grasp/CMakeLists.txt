# The `grasp` command-line tool: written against the public C ABI only (and two header-only
# parts of src: the paper's figures, core/paper.h, and the experiments' result types with their
# JSON form, eval/results.h, into which it reads the C ABI's documents).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Everything but cmd_demo.cpp, the one source that differs with and without the physics judge.
add_library(grasp_tool_common OBJECT main.cpp cli.cpp cmd_model.cpp cmd_eval.cpp cmd_capture.cpp cmd_simulate.cpp
  sim_objects.cpp camera_rig.cpp report.cpp cmd_record.cpp figures.cpp cmd_bench.cpp
  ${PROJECT_SOURCE_DIR}/tools/plugin_check/plugin_check.cpp)
target_link_libraries(grasp_tool_common PRIVATE grasp nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(grasp_tool_common SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_include_directories(grasp_tool_common PRIVATE ${PROJECT_SOURCE_DIR}/src)
grasp_target_warnings(grasp_tool_common)

# grasp_tool_link(TARGET): the tool's libraries.
function(grasp_tool_link target)
  target_link_libraries(${target} PRIVATE grasp_tool_common grasp nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                                          ${CMAKE_DL_LIBS})
  target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  grasp_target_warnings(${target})
endfunction()

add_executable(grasp_tool cmd_demo.cpp)
grasp_tool_link(grasp_tool)
set_target_properties(grasp_tool PROPERTIES OUTPUT_NAME grasp)
install(TARGETS grasp_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# grasp demo --judge physics: the MuJoCo judge, through libgrasp_physics's C ABI, when it is built.
if(TARGET grasp_physics)
  target_link_libraries(grasp_tool PRIVATE grasp_physics)
  target_compile_definitions(grasp_tool PRIVATE GRASP_TOOL_HAVE_PHYSICS)
  # The same tool built as it is where MuJoCo is absent (not installed): what the tests run
  # to check that path — the geometric judge alone, and the report saying why.
  if(GRASP_BUILD_TESTS)
    add_executable(grasp_tool_without_physics cmd_demo.cpp)
    grasp_tool_link(grasp_tool_without_physics)
    set_target_properties(grasp_tool_without_physics PROPERTIES OUTPUT_NAME grasp-without-physics)
  endif()
endif()
