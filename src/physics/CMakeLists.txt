# libgrasp_physics.so.1: end-to-end grasp trials in MuJoCo (include/grasp/physics.h). A separate
# library so that libgrasp and its C ABI stay free of MuJoCo; it reads scenes through libgrasp's
# public C ABI only. Built when MuJoCo is found (Debian: libmujoco-dev), GRASP_BUILD_PHYSICS.
add_library(grasp_physics SHARED
  model.cpp
  trial.cpp
)
target_include_directories(grasp_physics
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(grasp_physics PUBLIC grasp PRIVATE mujoco::mujoco Eigen3::Eigen)
target_compile_definitions(grasp_physics PRIVATE GRASP_BUILDING_LIBRARY)
target_link_options(grasp_physics PRIVATE
  "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/grasp_physics.map" ${GRASP_NO_UNDEFINED})
set_target_properties(grasp_physics PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION 1
  LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/grasp_physics.map)
grasp_target_warnings(grasp_physics)
add_library(grasp::physics ALIAS grasp_physics)
install(TARGETS grasp_physics LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
