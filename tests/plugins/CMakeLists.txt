# Plugin tests. host_capi_tests and camera_files_tests use the public headers and libgrasp.so
# only (plus nlohmann_json / OpenCV to read reference data); plugin_internal_tests link the
# internal host and arm_dh code.
set(GRASP_TEST_REAL_DATA "${PROJECT_SOURCE_DIR}/data")
set(BROKEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken)

# Deliberately broken drivers, one defect each ("none": the correct baseline).
set(_broken_targets)
foreach(defect none no_symbol null_table abi_major small_table null_fk no_name open_fails
               null_handle bad_dof nan_limits nan_fk null_error bad_ik_limits wrong_ik nan_joints flaky_fk
               crash abort exit hang duplicate_joint_names space_in_joint_name null_joint_name api_minor_1)
  string(TOUPPER ${defect} DEFECT)
  add_library(broken_arm_${defect} MODULE broken/broken_arm.c)
  target_compile_definitions(broken_arm_${defect} PRIVATE DEFECT_${DEFECT})
  target_link_libraries(broken_arm_${defect} PRIVATE m)
  list(APPEND _broken_targets broken_arm_${defect})
endforeach()
foreach(defect none null_capture bad_describe null_xyz wrong_size small_stride inf_point capture_io
               huge_size nan_extrinsics fail_midway unaligned_xyz small_rgb_stride changes_struct_size
               crash abort exit hang crash_on_load)
  string(TOUPPER ${defect} DEFECT)
  add_library(broken_camera_${defect} MODULE broken/broken_camera.c)
  target_compile_definitions(broken_camera_${defect} PRIVATE DEFECT_${DEFECT})
  target_link_libraries(broken_camera_${defect} PRIVATE m)
  list(APPEND _broken_targets broken_camera_${defect})
endforeach()
foreach(t ${_broken_targets})
  set_target_properties(${t} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${BROKEN_DIR}
    C_STANDARD 99 C_EXTENSIONS OFF)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  grasp_target_warnings(${t})
  # Each defect variant leaves some of the shared functions unused.
  target_compile_options(${t} PRIVATE -Wno-unused-function -Wno-unused-variable)
endforeach()

set(_plugin_test_defs
  GRASP_TEST_BROKEN_DIR="${BROKEN_DIR}"
  GRASP_TEST_PLUGIN_DIR="${GRASP_PLUGIN_BUILD_DIR}"
  GRASP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GRASP_TEST_REAL_DATA="${GRASP_TEST_REAL_DATA}")

add_executable(host_capi_tests host_capi_test.cpp)
target_link_libraries(host_capi_tests PRIVATE grasp nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads)
target_compile_definitions(host_capi_tests PRIVATE ${_plugin_test_defs})
add_dependencies(host_capi_tests ${_broken_targets} grasp_arm_dh grasp_arm_dh_fk_only grasp_camera_files
  grasp_driver_host)
grasp_target_warnings(host_capi_tests)
gtest_discover_tests(host_capi_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS plugins)

# Isolated drivers (child processes): the misbehaving broken drivers, and good drivers in both modes.
add_executable(isolation_tests isolation_test.cpp)
target_link_libraries(isolation_tests PRIVATE grasp GTest::gtest_main)
target_compile_definitions(isolation_tests PRIVATE ${_plugin_test_defs})
add_dependencies(isolation_tests ${_broken_targets} grasp_arm_dh grasp_arm_dh_fk_only grasp_camera_files
  grasp_camera_sim grasp_driver_host)
grasp_target_warnings(isolation_tests)
gtest_discover_tests(isolation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS plugins)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
add_executable(camera_files_tests camera_files_test.cpp)
target_link_libraries(camera_files_tests PRIVATE grasp opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(camera_files_tests PRIVATE ${_plugin_test_defs})
add_dependencies(camera_files_tests grasp_camera_files)
grasp_target_warnings(camera_files_tests)
gtest_discover_tests(camera_files_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS plugins)

set(_check $<TARGET_FILE:grasp_plugin_check>)
set(_pdir ${GRASP_PLUGIN_BUILD_DIR})

# arm_urdf (built when urdfdom is found): the generated URDFs of data/arms/urdf against arm_dh,
# bad URDFs refused; the committed URDFs are what grasp-dh-to-urdf writes today.
if(TARGET grasp_arm_urdf)
  add_executable(arm_urdf_tests arm_urdf_test.cpp)
  target_link_libraries(arm_urdf_tests PRIVATE grasp nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(arm_urdf_tests PRIVATE ${_plugin_test_defs})
  add_dependencies(arm_urdf_tests grasp_arm_dh grasp_arm_urdf)
  grasp_target_warnings(arm_urdf_tests)
  gtest_discover_tests(arm_urdf_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS plugins)
  foreach(preset wam7 panda ur5)
    add_test(NAME arm_urdf_${preset}_is_generated_from_the_dh_preset
      COMMAND sh -c "\"$0\" \"{\\\"preset\\\": \\\"$1\\\"}\" | cmp - \"$2\""
              $<TARGET_FILE:grasp_dh_to_urdf> ${preset} ${GRASP_TEST_REAL_DATA}/arms/urdf/${preset}.urdf)
    add_test(NAME plugin_check_arm_urdf_${preset}
      COMMAND ${_check} --config "{\"urdf\": \"${GRASP_TEST_REAL_DATA}/arms/urdf/${preset}.urdf\"}"
              ${_pdir}/grasp_arm_urdf.so)
    set_tests_properties(arm_urdf_${preset}_is_generated_from_the_dh_preset plugin_check_arm_urdf_${preset}
      PROPERTIES LABELS plugins)
  endforeach()
endif()

# Internal code: the host (grasp_plugins) and arm_dh's kinematics, linked statically.
add_executable(plugin_internal_tests internal_test.cpp alloc_counter.cpp)
target_link_libraries(plugin_internal_tests PRIVATE grasp_plugins arm_dh_kinematics GTest::gtest_main)
target_compile_definitions(plugin_internal_tests PRIVATE ${_plugin_test_defs})
add_dependencies(plugin_internal_tests grasp_arm_dh grasp_arm_dh_fk_only)
grasp_target_warnings(plugin_internal_tests)
gtest_discover_tests(plugin_internal_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS plugins)

# Every shipped driver and the template pass the conformance checker.
foreach(preset wam7 panda ur5)
  add_test(NAME plugin_check_arm_dh_${preset}
    COMMAND ${_check} --config "{\"preset\": \"${preset}\"}" ${_pdir}/grasp_arm_dh.so)
  add_test(NAME plugin_check_arm_dh_fk_only_${preset}
    COMMAND ${_check} --samples 20 --config "{\"preset\": \"${preset}\"}" ${_pdir}/grasp_arm_dh_fk_only.so)
endforeach()
add_test(NAME plugin_check_camera_files_pcd
  COMMAND ${_check} --config "{\"path\": \"${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_organized.pcd\"}"
          ${_pdir}/grasp_camera_files.so)
# Real captures: the repository's folder of RGB-D captures.
add_test(NAME plugin_check_camera_files_rgbd_folder
  COMMAND ${_check} --config "{\"path\": \"${GRASP_TEST_REAL_DATA}/captures/realsense_tabletop\"}"
          ${_pdir}/grasp_camera_files.so)
set_tests_properties(plugin_check_camera_files_rgbd_folder PROPERTIES LABELS plugins)
add_test(NAME plugin_check_camera_sim
  COMMAND ${_check} --config "{\"object\": \"mug\", \"turntable_step\": 0.5}" ${_pdir}/grasp_camera_sim.so)
set_tests_properties(plugin_check_camera_sim PROPERTIES LABELS "plugins;sim")
add_test(NAME plugin_check_template_arm COMMAND ${_check} ${_pdir}/libgrasp_template_arm.so)
add_test(NAME plugin_check_template_camera COMMAND ${_check} ${_pdir}/libgrasp_template_camera.so)
# A driver with a defect fails the checker (the checker can fail).
add_test(NAME plugin_check_detects_a_broken_driver COMMAND ${_check} ${BROKEN_DIR}/broken_arm_wrong_ik.so)
set_tests_properties(plugin_check_detects_a_broken_driver PROPERTIES WILL_FAIL TRUE)
# A driver that crashes, exits or hangs, or whose last_error returns NULL, is reported by FAIL
# lines and a FAILED summary: the checker itself survives (each phase runs in a child process).
add_test(NAME plugin_check_survives_a_crashing_camera
  COMMAND ${_check} ${BROKEN_DIR}/broken_camera_crash.so)
add_test(NAME plugin_check_survives_an_exiting_camera
  COMMAND ${_check} ${BROKEN_DIR}/broken_camera_exit.so)
add_test(NAME plugin_check_survives_a_hanging_arm
  COMMAND ${_check} --timeout 2 ${BROKEN_DIR}/broken_arm_hang.so)
add_test(NAME plugin_check_survives_a_driver_crashing_on_load
  COMMAND ${_check} ${BROKEN_DIR}/broken_camera_crash_on_load.so)
add_test(NAME plugin_check_survives_a_null_last_error
  COMMAND ${_check} ${BROKEN_DIR}/broken_arm_null_error.so)
set_tests_properties(plugin_check_survives_a_crashing_camera PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL  driver process \\(camera checks\\): was killed by signal 11 \\(SIGSEGV\\).*FAILED: [0-9]+ check")
set_tests_properties(plugin_check_survives_an_exiting_camera PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL  driver process \\(camera checks\\): exited with status 3.*FAILED: [0-9]+ check")
set_tests_properties(plugin_check_survives_a_hanging_arm PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL  driver process \\(arm checks\\): printed nothing for 2 s.*FAILED: [0-9]+ check")
set_tests_properties(plugin_check_survives_a_driver_crashing_on_load PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL  driver process \\(load\\): was killed by signal 11.*FAILED: 1 check")
set_tests_properties(plugin_check_survives_a_null_last_error PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL  arm NULL handling: last_error\\(NULL\\) is not NULL.*FAILED: [0-9]+ check")
set_tests_properties(plugin_check_survives_a_crashing_camera plugin_check_survives_an_exiting_camera
  plugin_check_survives_a_hanging_arm plugin_check_survives_a_driver_crashing_on_load
  plugin_check_survives_a_null_last_error PROPERTIES LABELS plugins)
# `grasp segment --isolate` with a camera driver that crashes: exit 1 and a message naming the
# signal (in process, the same driver kills the command).
add_test(NAME grasp_cli_isolates_a_crashing_camera
  COMMAND sh -c "\"$0\" segment --isolate --camera \"$1\"; echo \"exit=$?\"" $<TARGET_FILE:grasp_tool>
          ${BROKEN_DIR}/broken_camera_crash.so)
set_tests_properties(grasp_cli_isolates_a_crashing_camera PROPERTIES LABELS "plugins;tools"
  PASS_REGULAR_EXPRESSION "killed by signal 11 \\(SIGSEGV.*exit=1")
# The template builds on its own with its five-line CMakeLists.txt, and passes the checker.
add_test(NAME driver_template_builds_standalone
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/template_standalone.sh ${PROJECT_SOURCE_DIR}/examples/driver_template
          ${CMAKE_CURRENT_BINARY_DIR}/template-standalone ${_check})
set_tests_properties(
  plugin_check_arm_dh_wam7 plugin_check_arm_dh_panda plugin_check_arm_dh_ur5
  plugin_check_arm_dh_fk_only_wam7 plugin_check_arm_dh_fk_only_panda plugin_check_arm_dh_fk_only_ur5
  plugin_check_camera_files_pcd plugin_check_template_arm plugin_check_template_camera
  plugin_check_detects_a_broken_driver driver_template_builds_standalone
  PROPERTIES LABELS plugins)

# camera_rosbag (built with the ROS message headers): bags written byte by byte, hostile lengths.
if(TARGET grasp_camera_rosbag)
  add_executable(camera_rosbag_tests camera_rosbag_test.cpp)
  target_link_libraries(camera_rosbag_tests PRIVATE grasp nlohmann_json::nlohmann_json GTest::gtest_main
    ${GRASP_BZ2} ${GRASP_LZ4})
  target_compile_definitions(camera_rosbag_tests PRIVATE ${_plugin_test_defs})
  add_dependencies(camera_rosbag_tests grasp_camera_rosbag)
  grasp_target_warnings(camera_rosbag_tests)
  gtest_discover_tests(camera_rosbag_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "plugins;ros")
endif()
