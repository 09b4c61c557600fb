# grasp_core: the C++ pipeline (namespace grasp), a static PIC library shared by libgrasp, the
# C++ tests and the Python module. grasp: libgrasp.so.1, the C ABI over it.
add_library(grasp_core STATIC
  core/error.cpp
  core/angles.cpp
  core/frame.cpp
  core/dataset.cpp
  core/context.cpp
  core/preprocess.cpp
  core/camera_geometry.cpp
  core/view.cpp
  core/feature.cpp
  core/classifier.cpp
  core/rotation.cpp
  core/kdtree.cpp
  core/approach.cpp
  core/hand_fit.cpp
  core/centre_of_mass.cpp
  core/model.cpp
  core/model_io.cpp
  core/file_io.cpp
  core/dataset_io.cpp
  core/evaluation.cpp
  core/captures.cpp
)
target_include_directories(grasp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
# plugins/common: header-only helpers shared with the drivers (strict JSON).
target_include_directories(grasp_core PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
target_link_libraries(grasp_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(grasp_core PUBLIC GRASP_BUILDING_LIBRARY)
grasp_target_warnings(grasp_core)

# grasp_plugins: the driver plugin host (dlopen, handshake, checked calls), static PIC.
add_library(grasp_plugins STATIC
  plugins/library.cpp
  plugins/driver_call.cpp
  plugins/arm.cpp
  plugins/camera.cpp
  plugins/host.cpp
  plugins/isolated.cpp
)
target_include_directories(grasp_plugins PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
target_link_libraries(grasp_plugins PUBLIC grasp_core ${CMAKE_DL_LIBS})
target_compile_definitions(grasp_plugins PRIVATE
  GRASP_PLUGIN_INSTALL_PATH="${GRASP_PLUGIN_INSTALL_FULL_DIR}"
  GRASP_PLUGIN_BUILD_PATH="${GRASP_PLUGIN_BUILD_DIR}")
grasp_target_warnings(grasp_plugins)

# grasp-driver-host: the child process of isolated mode (plugins/isolated.h), beside the drivers
# in the build tree and installed with them, where the plugin host looks for it.
add_executable(grasp_driver_host plugins/driver_host_main.cpp)
set_target_properties(grasp_driver_host PROPERTIES OUTPUT_NAME grasp-driver-host
  RUNTIME_OUTPUT_DIRECTORY ${GRASP_PLUGIN_BUILD_DIR})
target_link_libraries(grasp_driver_host PRIVATE grasp_plugins)
grasp_target_warnings(grasp_driver_host)
install(TARGETS grasp_driver_host RUNTIME DESTINATION ${GRASP_PLUGIN_INSTALL_DIR})

add_subdirectory(sim)

# grasp_eval: the paper's experiments in the simulator (the trial, its rules, the experiments
# and their results documents), static PIC, linked into libgrasp (include/grasp/eval.h) and the
# Python module (grasp.eval).
add_library(grasp_eval STATIC eval/trial.cpp eval/experiments.cpp eval/real_captures.cpp)
target_include_directories(grasp_eval PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(grasp_eval PUBLIC grasp_sim grasp_plugins grasp_core nlohmann_json::nlohmann_json)
set_target_properties(grasp_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)
grasp_target_warnings(grasp_eval)

add_library(grasp SHARED
  capi/capi.cpp
  capi/drivers.cpp
  capi/version.cpp
  capi/context.cpp
  capi/dataset.cpp
  capi/pipeline.cpp
  capi/sim.cpp
  capi/eval.cpp
)
target_include_directories(grasp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(grasp PRIVATE $<BUILD_INTERFACE:grasp_plugins> $<BUILD_INTERFACE:grasp_core>
  $<BUILD_INTERFACE:grasp_sim> $<BUILD_INTERFACE:grasp_eval>)
target_link_options(grasp PRIVATE
  "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/grasp.map"
  ${GRASP_NO_UNDEFINED} "LINKER:--exclude-libs,ALL")
set_target_properties(grasp PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION 1
  LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/grasp.map)
grasp_target_warnings(grasp)
add_library(grasp::grasp ALIAS grasp)

# libgrasp_physics (MuJoCo), beside libgrasp and over its C ABI.
grasp_find_optional(GRASP_BUILD_PHYSICS mujoco)
if(mujoco_FOUND)
  add_subdirectory(physics)
  message(STATUS "grasp: the physics judge (MuJoCo ${mujoco_VERSION}) is built")
elseif(NOT GRASP_BUILD_PHYSICS STREQUAL "OFF")
  message(STATUS "grasp: MuJoCo not found: no physics judge (grasp demo judges grasps geometrically)")
endif()
