# The `grasp` command-line tool: written against the public C ABI only (and two header-only
# parts of src: the paper's figures, core/paper.h, and the experiments' result types with their
# JSON form, eval/results.h, into which it reads the C ABI's documents).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Everything but cmd_demo.cpp, the one source that differs with and without the physics judge.
add_library(grasp_tool_common OBJECT main.cpp cli.cpp cmd_model.cpp cmd_eval.cpp cmd_capture.cpp cmd_simulate.cpp
  sim_objects.cpp camera_rig.cpp report.cpp cmd_record.cpp figures.cpp cmd_bench.cpp cmd_teach.cpp
  ${PROJECT_SOURCE_DIR}/tools/plugin_check/plugin_check.cpp)
target_link_libraries(grasp_tool_common PRIVATE grasp nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads)
# grasp teach's server: cpp-httplib (Debian's libcpp-httplib-dev, header-only), and where its
# page is: the source tree's web/ (with npm's three.js in web/node_modules) in a build tree,
# share/grasp/web once installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRASP_HTTPLIB IMPORTED_TARGET cpp-httplib)
if(NOT GRASP_HTTPLIB_FOUND)
  message(FATAL_ERROR "grasp teach needs cpp-httplib (Debian: libcpp-httplib-dev; scripts/install-deps installs it)")
endif()
target_link_libraries(grasp_tool_common PRIVATE PkgConfig::GRASP_HTTPLIB)
set(GRASP_WEB_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/grasp/web)
set_property(SOURCE cmd_teach.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  GRASP_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/web" GRASP_INSTALLED_WEB_DIR="${CMAKE_INSTALL_FULL_DATADIR}/grasp/web")
install(FILES ${PROJECT_SOURCE_DIR}/web/teach/index.html ${PROJECT_SOURCE_DIR}/web/teach/teach.js
  DESTINATION ${GRASP_WEB_INSTALL_DIR}/teach)
install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.module.js
  ${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.core.js
  DESTINATION ${GRASP_WEB_INSTALL_DIR}/node_modules/three/build OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/examples/jsm/controls/OrbitControls.js
  ${PROJECT_SOURCE_DIR}/web/node_modules/three/examples/jsm/controls/TransformControls.js
  DESTINATION ${GRASP_WEB_INSTALL_DIR}/node_modules/three/examples/jsm/controls OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/LICENSE DESTINATION ${GRASP_WEB_INSTALL_DIR}/node_modules/three
  OPTIONAL)
target_include_directories(grasp_tool_common SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_include_directories(grasp_tool_common PRIVATE ${PROJECT_SOURCE_DIR}/src)
grasp_target_warnings(grasp_tool_common)

# grasp_tool_link(TARGET): the tool's libraries.
function(grasp_tool_link target)
  target_link_libraries(${target} PRIVATE grasp_tool_common grasp nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                                          ${CMAKE_DL_LIBS} PkgConfig::GRASP_HTTPLIB)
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
