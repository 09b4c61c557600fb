find_package(GTest REQUIRED)
include(GoogleTest)

# C++ core tests: link the internal grasp_core directly.
add_executable(core_tests
  core/frame_test.cpp
  core/intervals_test.cpp
  core/centre_of_mass_test.cpp
  core/dataset_test.cpp
  core/preprocess_test.cpp
  core/feature_test.cpp
  core/view_test.cpp
  core/classifier_test.cpp
  core/rotation_test.cpp
  core/approach_test.cpp
  core/hand_fit_test.cpp
  core/kdtree_test.cpp
  core/model_test.cpp
  core/dataset_io_test.cpp
  core/synthetic_scene.cpp
)
target_link_libraries(core_tests PRIVATE grasp_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE GRASP_TEST_CORE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/core/data")
# The fixture's ray caster makes the tests' input and is not under test: sanitizer builds
# compile it plain (instrumented, it was 98% of a training test's time under ASan+UBSan).
if(GRASP_SANITIZE OR GRASP_BUILD_FUZZERS)
  set_source_files_properties(core/synthetic_scene.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all")
endif()
grasp_target_warnings(core_tests)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# C ABI tests: the public headers and the shared library only (no src/ include path).
add_executable(capi_tests
  capi/version_test.cpp
  capi/context_test.cpp
  capi/dataset_test.cpp
  capi/pipeline_test.cpp
  capi/bad_input_test.cpp
  capi/crash_safety_test.cpp
  capi/teach_test.cpp
)
target_link_libraries(capi_tests PRIVATE grasp GTest::gtest_main)
grasp_target_warnings(capi_tests)
gtest_discover_tests(capi_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS capi)

# Simulator: C++ tests on grasp_sim, and C ABI tests of sim.h (public headers and the .so only).
# Tests that use real meshes read them from the repository's data/.
add_executable(sim_tests
  sim/objects_test.cpp
  sim/render_test.cpp
  sim/grasp_check_test.cpp
  sim/teacher_test.cpp
)
target_link_libraries(sim_tests PRIVATE grasp_sim GTest::gtest_main Threads::Threads)
target_compile_definitions(sim_tests PRIVATE GRASP_REAL_DATA="${PROJECT_SOURCE_DIR}/data")
grasp_target_warnings(sim_tests)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)

add_executable(sim_capi_tests
  sim/sim_capi_test.cpp
  sim/camera_like_test.cpp
  sim/eval_capi_test.cpp
)
target_link_libraries(sim_capi_tests PRIVATE grasp nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads)
target_compile_definitions(sim_capi_tests PRIVATE GRASP_TEST_DATA="${PROJECT_SOURCE_DIR}/data")
# eval/results.h (header-only): the records the documents read into.
target_include_directories(sim_capi_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_dependencies(sim_capi_tests grasp_camera_files)
grasp_target_warnings(sim_capi_tests)
gtest_discover_tests(sim_capi_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "sim;capi")

# Every public header compiles on its own as C99 (-pedantic -Werror) and as C++17.
file(GLOB GRASP_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/grasp/*.h)
set(_hdr_sources)
foreach(header ${GRASP_PUBLIC_HEADERS})
  get_filename_component(name ${header} NAME_WE)
  foreach(lang c cpp)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/c_header/${name}_only.${lang})
    file(WRITE ${src}.in "#include <grasp/${name}.h>\nint grasp_header_${name}_${lang}(void);\nint grasp_header_${name}_${lang}(void) { return 0; }\n")
    configure_file(${src}.in ${src} COPYONLY)
    list(APPEND _hdr_sources ${src})
  endforeach()
endforeach()
add_library(c_header_tests OBJECT ${_hdr_sources} c_header/all_headers.c)
target_include_directories(c_header_tests PRIVATE ${PROJECT_SOURCE_DIR}/include)
set_target_properties(c_header_tests PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_header_tests PRIVATE
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -pedantic -Werror>
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Werror>)
# A test that fails when the header object library does not build (e.g. a stale build tree).
add_test(NAME c_header_compile
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target c_header_tests)
set_tests_properties(c_header_compile PROPERTIES LABELS capi)

# Only grasp_* symbols are exported.
add_test(NAME exported_symbols_are_grasp_only
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:grasp> -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_exports.cmake)
add_test(NAME soname_is_abi_major
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:grasp> -DEXPECT=libgrasp.so.1
          -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_soname.cmake)
set_tests_properties(exported_symbols_are_grasp_only soname_is_abi_major PROPERTIES LABELS capi)

# Install into a scratch prefix, then build consumers with find_package(grasp) and pkg-config.
add_test(NAME install_find_package_pkgconfig
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install-scratch ${CMAKE_CURRENT_SOURCE_DIR}/install)
set_tests_properties(install_find_package_pkgconfig PROPERTIES LABELS install TIMEOUT 300)
add_subdirectory(plugins)

# Real captures (the repository's data/) through the public ABI and the camera_files driver.
add_executable(real_data_tests capi/real_data_test.cpp)
target_link_libraries(real_data_tests PRIVATE grasp Eigen3::Eigen GTest::gtest_main)
target_compile_definitions(real_data_tests PRIVATE GRASP_TEST_REAL_DATA="${PROJECT_SOURCE_DIR}/data")
add_dependencies(real_data_tests grasp_camera_files)
grasp_target_warnings(real_data_tests)
gtest_discover_tests(real_data_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "capi;real")

# The `grasp` command end to end: every subcommand on small inputs with its error paths, and
# the quick demos. Label "heavy": minutes under ASan (the simulator's rendering), left out of
# make test's ASan pass; `make test-asan` runs them with an hour's timeout.
if(GRASP_SANITIZE)
  set(_grasp_heavy_timeout 3600)
else()
  set(_grasp_heavy_timeout 600)
endif()
add_test(NAME grasp_cli
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh $<TARGET_FILE:grasp_tool>
          ${CMAKE_CURRENT_BINARY_DIR}/cli-scratch ${PROJECT_SOURCE_DIR}/data commands)
set_tests_properties(grasp_cli PROPERTIES LABELS tools TIMEOUT 600)
add_test(NAME grasp_cli_demo
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh $<TARGET_FILE:grasp_tool>
          ${CMAKE_CURRENT_BINARY_DIR}/cli-demo-scratch ${PROJECT_SOURCE_DIR}/data demo)
set_tests_properties(grasp_cli_demo PROPERTIES LABELS "tools;heavy" TIMEOUT ${_grasp_heavy_timeout})
# grasp demo and grasp.eval run one protocol: the demo's experiments written by hand in Python
# over its model give its results.json's numbers (tests/tools/demo_vs_python_test.py).
if(TARGET _grasp)
  add_test(NAME grasp_demo_and_python_agree
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo_vs_python_test.py $<TARGET_FILE:grasp_tool>
            ${PROJECT_BINARY_DIR}/python ${CMAKE_CURRENT_BINARY_DIR}/demo-vs-python-scratch)
  set_tests_properties(grasp_demo_and_python_agree PROPERTIES LABELS "tools;python" TIMEOUT 600)
endif()
# MuJoCo absent: the tool built without the physics judge.
if(TARGET grasp_tool_without_physics)
  add_test(NAME grasp_cli_without_physics
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/no_physics_test.sh $<TARGET_FILE:grasp_tool_without_physics>
            ${CMAKE_CURRENT_BINARY_DIR}/no-physics-scratch)
  set_tests_properties(grasp_cli_without_physics PROPERTIES LABELS tools TIMEOUT 600)
endif()
# No heap allocation inside grasp_orient after the first call (no arm, IK, the fit check),
# counted by the benchmark binary's counting allocator.
if(TARGET grasp_bench)
  add_test(NAME orient_allocations
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/allocations_test.sh $<TARGET_FILE:grasp_bench>
            ${CMAKE_CURRENT_BINARY_DIR}/allocations-scratch)
  set_tests_properties(orient_allocations PROPERTIES LABELS "capi" TIMEOUT 600)
endif()
# `grasp bench --quick --json`: every headline field present (no timing asserted). "heavy" as
# above (165 s under ASan).
add_test(NAME grasp_bench_json
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench_test.sh $<TARGET_FILE:grasp_tool> ${CMAKE_CURRENT_BINARY_DIR}/bench-scratch)
set_tests_properties(grasp_bench_json PROPERTIES LABELS "tools;heavy" TIMEOUT ${_grasp_heavy_timeout})

# The physics judge (libgrasp_physics, MuJoCo) through its C ABI and libgrasp's.
if(TARGET grasp_physics)
  add_executable(physics_tests physics/physics_test.cpp physics/calibration_test.cpp)
  target_link_libraries(physics_tests PRIVATE grasp_physics grasp nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(physics_tests PRIVATE GRASP_PHYSICS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/physics/data")
  grasp_target_warnings(physics_tests)
  gtest_discover_tests(physics_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "physics;capi")
endif()

# grasp teach in a real browser (tests/web/teach_test.sh: Debian's chromium headless, driven by
# puppeteer-core from web/node_modules), its folder continued, trained, oriented and evaluated.
add_test(NAME web_teach_end_to_end
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only.sh sh ${CMAKE_CURRENT_SOURCE_DIR}/web/teach_test.sh $<TARGET_FILE:grasp_tool> ${PROJECT_SOURCE_DIR}/web
          ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(web_teach_end_to_end PROPERTIES LABELS "web;tools" TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# grasp_ros against a real roscore on a free loopback port (tests/ros/ros_node_test.py), with
# the real mug cloud and the UR5 of data/arms/urdf. Where ROS 1 is absent the test reports why
# and is skipped (scripts/install-deps installs ROS, so CI runs it). Each runs in a network
# namespace whose only interface is loopback (loopback_only.sh).
if(TARGET grasp_ros AND TARGET grasp_arm_urdf)
  add_test(NAME ros_node_end_to_end
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only.sh ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_node_test.py $<TARGET_FILE:grasp_tool>
            $<TARGET_FILE:grasp_ros> ${GRASP_ROS_PYTHON_DIR} ${PROJECT_SOURCE_DIR}/data
            ${GRASP_PLUGIN_BUILD_DIR})
  # The same through the shipped launch file and YAML (roslaunch, grasp_ros found as a ROS
  # package in the build tree).
  add_test(NAME ros_launch_file_end_to_end
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only.sh ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_node_test.py $<TARGET_FILE:grasp_tool>
            $<TARGET_FILE:grasp_ros> ${GRASP_ROS_PYTHON_DIR} ${PROJECT_SOURCE_DIR}/data
            ${GRASP_PLUGIN_BUILD_DIR} --launch ${GRASP_ROS_PACKAGE_DIR})
  set_tests_properties(ros_node_end_to_end ros_launch_file_end_to_end PROPERTIES LABELS "ros;tools" TIMEOUT 300
    RUN_SERIAL TRUE)
  # grasp_ros_teach: a teaching session replayed (tests/ros/ros_teach_test.py), its folders equal
  # to `grasp record --script`'s from the same bag (the camera_rosbag driver) and poses.
  if(TARGET grasp_camera_rosbag)
    add_test(NAME ros_teach_end_to_end
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only.sh ${Python3_EXECUTABLE}
              ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_teach_test.py $<TARGET_FILE:grasp_tool>
              $<TARGET_FILE:grasp_ros_teach> ${GRASP_ROS_PYTHON_DIR} ${PROJECT_SOURCE_DIR}/data
              ${GRASP_PLUGIN_BUILD_DIR})
    set_tests_properties(ros_teach_end_to_end PROPERTIES LABELS "ros;tools" TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
else()
  add_test(NAME ros_node_end_to_end
    COMMAND sh -c "echo 'skipped: grasp_ros or arm_urdf was not built (ROS 1 or urdfdom not found; scripts/install-deps installs them)'; exit 77")
  set_tests_properties(ros_node_end_to_end PROPERTIES LABELS "ros" SKIP_RETURN_CODE 77)
endif()
# camera_rosbag: the repository's bag replays through `grasp orient` as the PCD it was made from.
if(TARGET grasp_camera_rosbag)
  add_test(NAME rosbag_camera_orients_as_the_pcd
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ros/rosbag_orient_test.sh $<TARGET_FILE:grasp_tool> ${PROJECT_SOURCE_DIR}/data
            ${CMAKE_CURRENT_BINARY_DIR}/rosbag-scratch)
  add_test(NAME plugin_check_camera_rosbag
    COMMAND grasp_plugin_check --config "{\"path\": \"${PROJECT_SOURCE_DIR}/data/bags/mug_stereo.bag\"}"
            ${GRASP_PLUGIN_BUILD_DIR}/grasp_camera_rosbag.so)
  add_test(NAME plugin_check_camera_rosbag_depth
    COMMAND grasp_plugin_check --config "{\"path\": \"${PROJECT_SOURCE_DIR}/data/bags/blue_mug_depth.bag\"}"
            ${GRASP_PLUGIN_BUILD_DIR}/grasp_camera_rosbag.so)
  # Depth bags written by the test (rospy's rosbag): a 32FC1 copy reads as the 16UC1 original,
  # malformed ones are refused with their reason.
  add_test(NAME rosbag_depth_images_are_read_or_refused
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros/rosbag_depth_test.py $<TARGET_FILE:grasp_tool>
            ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/rosbag-depth-scratch)
  set_tests_properties(rosbag_camera_orients_as_the_pcd plugin_check_camera_rosbag plugin_check_camera_rosbag_depth
    rosbag_depth_images_are_read_or_refused PROPERTIES LABELS "ros;plugins")
endif()

# The sweep-file fuzzer (tests/fuzz/fuzz_sweep.py, Python: grasp.sweep.expand), on the build
# tree's package: its seeds and regression inputs replayed, then GRASP_FUZZ_SECONDS of mutations.
if(GRASP_BUILD_PYTHON)
  add_test(NAME fuzz_sweep_corpus
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_sweep.py ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/sweep
            ${CMAKE_CURRENT_BINARY_DIR}/fuzz-sweep 0)
  add_test(NAME fuzz_sweep_run
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_sweep.py ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/sweep
            ${CMAKE_CURRENT_BINARY_DIR}/fuzz-sweep 5)
  set_tests_properties(fuzz_sweep_corpus fuzz_sweep_run PROPERTIES LABELS "fuzz;python")
endif()
