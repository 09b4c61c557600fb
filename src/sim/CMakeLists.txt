# grasp_sim: the simulated world (objects, stereo camera, teacher, grasp check, training
# sets), a static PIC library linked into libgrasp and the simulator tests.
find_package(assimp REQUIRED)
add_library(grasp_sim STATIC
  rng.cpp
  mesh.cpp
  object.cpp
  mesh_io.cpp
  camera.cpp
  scene.cpp
  rasterizer.cpp
  noise.cpp
  render.cpp
  hand.cpp
  grasp_check.cpp
  teacher.cpp
  training_set.cpp
  mesh_folder.cpp
)
target_include_directories(grasp_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(grasp_sim PUBLIC grasp_core PRIVATE assimp::assimp)
set_target_properties(grasp_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
grasp_target_warnings(grasp_sim)
