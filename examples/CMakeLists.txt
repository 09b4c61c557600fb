# A plain C program that dlopens libgrasp.so.1 (no link-time dependency on it).
add_executable(dlopen_client dlopen_client.c)
target_include_directories(dlopen_client PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(dlopen_client PRIVATE ${CMAKE_DL_LIBS} m)
set_target_properties(dlopen_client PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_definitions(dlopen_client PRIVATE _POSIX_C_SOURCE=200809L)
grasp_target_warnings(dlopen_client)
add_dependencies(dlopen_client grasp)
if(GRASP_BUILD_TESTS)
  add_test(NAME dlopen_client COMMAND dlopen_client $<TARGET_SONAME_FILE:grasp>)
  set_tests_properties(dlopen_client PROPERTIES LABELS capi)
endif()

# A C program that dlopens libgrasp and drives the camera_files and arm_dh plugins.
add_executable(drivers_client drivers_client.c)
target_include_directories(drivers_client PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(drivers_client PRIVATE ${CMAKE_DL_LIBS} m)
set_target_properties(drivers_client PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_definitions(drivers_client PRIVATE _POSIX_C_SOURCE=200809L)
grasp_target_warnings(drivers_client)
add_dependencies(drivers_client grasp grasp_camera_files grasp_arm_dh)
set(_capture ${PROJECT_SOURCE_DIR}/data/captures/realsense_tabletop/blue_mug)
if(GRASP_BUILD_TESTS)
  add_test(NAME drivers_client_real_capture_wam
    COMMAND drivers_client $<TARGET_SONAME_FILE:grasp> ${_capture})
  set_tests_properties(drivers_client_real_capture_wam PROPERTIES LABELS plugins)
endif()

# The driver template, built in this tree with the project's warnings (it also builds on its
# own with its five-line CMakeLists.txt; a test checks that too).
add_subdirectory(driver_template)
foreach(t grasp_template_arm grasp_template_camera)
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRASP_PLUGIN_BUILD_DIR}
    C_STANDARD 99 C_EXTENSIONS OFF)
  target_link_libraries(${t} PRIVATE m)
  grasp_plugin_link_options(${t})
  grasp_target_warnings(${t})
endforeach()

# The simulator from C: training-set generation, rendering and grasp checks, with timings.
add_executable(sim_training_set sim_training_set.c)
target_link_libraries(sim_training_set PRIVATE grasp)
set_target_properties(sim_training_set PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_definitions(sim_training_set PRIVATE _POSIX_C_SOURCE=200809L)
grasp_target_warnings(sim_training_set)

# One simulated depth frame for scripts/sim_vs_real.py (docs/SIMULATOR.md).
add_executable(sim_render_frame sim_render_frame.c)
target_link_libraries(sim_render_frame PRIVATE grasp)
set_target_properties(sim_render_frame PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
grasp_target_warnings(sim_render_frame)
