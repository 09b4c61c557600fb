# libFuzzer targets (GRASP_BUILD_FUZZERS=ON, clang; see tests/fuzz/README.md). Each fuzzer links
# libgrasp.so built in this tree with the same instrumentation, and drives the public C ABI.
#
# ctest, label "fuzz":
#   fuzz_<name>_corpus  replays the seed corpus and every regression input in corpus/<name>
#                       (with run.sh's memory limits: more than 1 GB resident or one
#                       allocation over 256 MB fails)
#   fuzz_<name>_run     fuzzes for GRASP_FUZZ_SECONDS seconds (environment; default below),
#                       new inputs kept in the build tree, crashes in <build>/fuzz/artifacts
set(GRASP_FUZZ_SECONDS 5 CACHE STRING "Default seconds of each fuzz_<name>_run test")
set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(_work ${PROJECT_BINARY_DIR}/fuzz)

# grasp_add_fuzzer(<name> [DEPENDS targets...]): fuzz_<name> from fuzz_<name>.cpp.
function(grasp_add_fuzzer name)
  cmake_parse_arguments(F "" "" "DEPENDS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE grasp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  grasp_target_warnings(${target})
  if(F_DEPENDS)
    add_dependencies(${target} ${F_DEPENDS})
  endif()
  add_test(NAME ${target}_corpus COMMAND ${target} -runs=0 -timeout=60 -rss_limit_mb=1024 -malloc_limit_mb=256
           ${_corpus}/${name})
  add_test(NAME ${target}_run
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:${target}> ${_corpus}/${name} ${_work}/${name}
            ${GRASP_FUZZ_SECONDS})
  set_tests_properties(${target}_corpus ${target}_run PROPERTIES LABELS fuzz)
endfunction()

grasp_add_fuzzer(model_file)
grasp_add_fuzzer(dataset_folder)
grasp_add_fuzzer(camera_pcd DEPENDS grasp_camera_files)
grasp_add_fuzzer(camera_rgbd DEPENDS grasp_camera_files)
grasp_add_fuzzer(plugin_config DEPENDS grasp_arm_dh grasp_camera_files grasp_camera_sim)
grasp_add_fuzzer(orient)
grasp_add_fuzzer(capture_labels)
if(TARGET grasp_arm_urdf)
  grasp_add_fuzzer(arm_urdf DEPENDS grasp_arm_urdf)
endif()
if(TARGET grasp_camera_rosbag)
  grasp_add_fuzzer(camera_bag DEPENDS grasp_camera_rosbag)
endif()
grasp_add_fuzzer(mesh_folder)

# Regenerates the seeds that need the library (corpus/model_file); not a test.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE grasp)
grasp_target_warnings(fuzz_make_seeds)
