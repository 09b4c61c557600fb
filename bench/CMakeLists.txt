# Google Benchmark targets: `make bench` runs grasp_bench (then grasp_orient_rss on the model it
# saved). Figures are medians of repetitions. grasp_bench links libgrasp.so (the C ABI, as a
# user would) and grasp_core (the stages on their own).
find_package(benchmark REQUIRED)
add_executable(grasp_bench
  bench_main.cpp
  fixture.cpp
  alloc_hook.cpp
  memory_pass_bench.cpp
  pipeline_bench.cpp
  scaling_bench.cpp
  drivers_bench.cpp
)
target_link_libraries(grasp_bench PRIVATE grasp grasp_core benchmark::benchmark)
target_compile_definitions(grasp_bench PRIVATE
  GRASP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRASP_BENCH_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
grasp_target_warnings(grasp_bench)
add_dependencies(grasp_bench grasp_driver_host grasp_camera_files grasp_arm_dh grasp_arm_dh_fk_only)
if(TARGET grasp_arm_urdf)
  add_dependencies(grasp_bench grasp_arm_urdf)
  target_compile_definitions(grasp_bench PRIVATE GRASP_BENCH_ARM_URDF)
endif()

# Hashes of what the pipeline computes (model file, dataset index, preprocess and orient results
# over fixed frames), to compare two builds bit for bit.
add_executable(grasp_orient_fingerprint orient_fingerprint.cpp fixture.cpp)
target_link_libraries(grasp_orient_fingerprint PRIVATE grasp grasp_core)
target_compile_definitions(grasp_orient_fingerprint PRIVATE
  GRASP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRASP_BENCH_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
grasp_target_warnings(grasp_orient_fingerprint)
add_dependencies(grasp_orient_fingerprint grasp_camera_files grasp_arm_dh)

# Peak memory of an orienting process: loads a model, orients, prints ru_maxrss.
add_executable(grasp_orient_rss orient_rss.c)
target_link_libraries(grasp_orient_rss PRIVATE grasp)
grasp_target_warnings(grasp_orient_rss)

# Side by side with scikit-learn: exports the model's view features (and a fixed stratified
# 5-fold split), and times our SVM's training and prediction on the same folds
# (bench/svm_vs_sklearn.py runs SVC(kernel="poly") on the export).
add_executable(grasp_svm_export svm_export.cpp)
target_link_libraries(grasp_svm_export PRIVATE grasp_core)
grasp_target_warnings(grasp_svm_export)

# Side by side with PCL (optional: built when PCL is installed). PCL stays out of libgrasp.
find_package(PCL QUIET COMPONENTS common io filters sample_consensus segmentation octree search kdtree features)
if(PCL_FOUND)
  add_executable(grasp_pcl_compare pcl_compare.cpp)
  target_include_directories(grasp_pcl_compare SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(grasp_pcl_compare PRIVATE grasp ${PCL_LIBRARIES})
  target_compile_definitions(grasp_pcl_compare PRIVATE GRASP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  grasp_target_warnings(grasp_pcl_compare)
  # Isolation in clutter on labelled real scenes (mOSD), beside PCL's LCCP: `make segment-scenes`.
  add_executable(grasp_segment_scenes segment_scenes.cpp)
  target_include_directories(grasp_segment_scenes SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(grasp_segment_scenes PRIVATE grasp ${PCL_LIBRARIES})
  target_compile_definitions(grasp_segment_scenes PRIVATE GRASP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  grasp_target_warnings(grasp_segment_scenes)
  add_dependencies(grasp_segment_scenes grasp_camera_files)
endif()

# grasp_physics_bench: the MuJoCo grasp trial (libgrasp_physics), when it is built.
if(TARGET grasp_physics)
  add_executable(grasp_physics_bench physics_bench.cpp)
  target_link_libraries(grasp_physics_bench PRIVATE grasp_physics grasp benchmark::benchmark)
  target_compile_definitions(grasp_physics_bench PRIVATE GRASP_BENCH_YCB_DIR="${PROJECT_SOURCE_DIR}/data/meshes/ycb")
  grasp_target_warnings(grasp_physics_bench)
endif()
