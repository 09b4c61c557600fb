# grasp_ros: the ROS 1 node (docs/ros.md), against Debian's ROS 1 packages through pkg-config
# (no catkin). Its message and service types (msg/, srv/, built from standard messages) are
# generated here with ROS's own generators, gencpp and genpy, as catkin would.
# PkgConfig::GRASP_ROS_DEPS comes from the top-level CMakeLists.txt, which found ROS.

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(GRASP_ROS_PYTHON_DIR ${_gen}/py CACHE INTERNAL "generated grasp_ros Python messages")
set(_inc -I std_msgs:/usr/share/std_msgs/msg -I sensor_msgs:/usr/share/sensor_msgs/msg
         -I geometry_msgs:/usr/share/geometry_msgs/msg -I grasp_ros:${CMAKE_CURRENT_SOURCE_DIR}/msg)
set(_msgs Result TeachStatus)
set(_srvs Orient TeachCapture TeachCommand)
set(_outputs ${_gen}/py/grasp_ros/__init__.py)
set(_commands)
set(_sources)
foreach(_m ${_msgs})
  list(APPEND _sources ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_m}.msg)
  list(APPEND _outputs ${_gen}/cpp/grasp_ros/${_m}.h ${_gen}/py/grasp_ros/msg/_${_m}.py)
  list(APPEND _commands
    COMMAND ${Python3_EXECUTABLE} /usr/lib/gencpp/gen_cpp.py ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_m}.msg -p grasp_ros
            -o ${_gen}/cpp/grasp_ros -e /usr/share/gencpp ${_inc}
    COMMAND ${Python3_EXECUTABLE} /usr/lib/genpy/genmsg_py.py -p grasp_ros -o ${_gen}/py/grasp_ros/msg ${_inc}
            ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_m}.msg)
endforeach()
foreach(_s ${_srvs})
  list(APPEND _sources ${CMAKE_CURRENT_SOURCE_DIR}/srv/${_s}.srv)
  list(APPEND _outputs ${_gen}/cpp/grasp_ros/${_s}.h ${_gen}/py/grasp_ros/srv/_${_s}.py)
  list(APPEND _commands
    COMMAND ${Python3_EXECUTABLE} /usr/lib/gencpp/gen_cpp.py ${CMAKE_CURRENT_SOURCE_DIR}/srv/${_s}.srv -p grasp_ros
            -o ${_gen}/cpp/grasp_ros -e /usr/share/gencpp ${_inc}
    COMMAND ${Python3_EXECUTABLE} /usr/lib/genpy/gensrv_py.py -p grasp_ros -o ${_gen}/py/grasp_ros/srv ${_inc}
            ${CMAKE_CURRENT_SOURCE_DIR}/srv/${_s}.srv)
endforeach()
add_custom_command(
  OUTPUT ${_outputs}
  ${_commands}
  COMMAND ${Python3_EXECUTABLE} /usr/lib/genpy/genmsg_py.py --initpy -p grasp_ros -o ${_gen}/py/grasp_ros/msg
  COMMAND ${Python3_EXECUTABLE} /usr/lib/genpy/gensrv_py.py --initpy -p grasp_ros -o ${_gen}/py/grasp_ros/srv
  COMMAND ${CMAKE_COMMAND} -E touch ${_gen}/py/grasp_ros/__init__.py
  DEPENDS ${_sources}
  COMMENT "grasp_ros: generating its messages and services (gencpp, genpy)")
add_custom_target(grasp_ros_messages DEPENDS ${_outputs})


# The cloud conversion (no libgrasp: the camera_rosbag driver links it too), the core, the node.
add_library(grasp_ros_cloud STATIC src/cloud.cpp src/wire.cpp)
target_include_directories(grasp_ros_cloud PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
target_link_libraries(grasp_ros_cloud PUBLIC Eigen3::Eigen)
grasp_target_warnings(grasp_ros_cloud)
add_library(grasp_ros_core STATIC src/orienter.cpp src/teacher.cpp)
target_include_directories(grasp_ros_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(grasp_ros_core PUBLIC grasp grasp_ros_cloud Eigen3::Eigen)
grasp_target_warnings(grasp_ros_core)

add_executable(grasp_ros src/node.cpp)
add_dependencies(grasp_ros grasp_ros_messages)
target_include_directories(grasp_ros PRIVATE ${_gen}/cpp)
# ROS's headers are not warning-clean under -Wshadow -Wpedantic: include them as system headers.
target_include_directories(grasp_ros SYSTEM PRIVATE ${GRASP_ROS_DEPS_INCLUDE_DIRS})
target_link_libraries(grasp_ros PRIVATE grasp_ros_core PkgConfig::GRASP_ROS_DEPS)
grasp_target_warnings(grasp_ros)
# grasp_ros_teach: people teaching on a ROS robot in its freedrive mode (docs/ros.md).
add_executable(grasp_ros_teach src/teach_node.cpp)
add_dependencies(grasp_ros_teach grasp_ros_messages)
target_include_directories(grasp_ros_teach PRIVATE ${_gen}/cpp)
target_include_directories(grasp_ros_teach SYSTEM PRIVATE ${GRASP_ROS_DEPS_INCLUDE_DIRS})
target_link_libraries(grasp_ros_teach PRIVATE grasp_ros_core PkgConfig::GRASP_ROS_DEPS)
grasp_target_warnings(grasp_ros_teach)
# The ROS package grasp_ros, laid out as Debian's ROS packages are: the manifest, launch/ and
# config/ in share/grasp_ros (the launch file finds the YAML as ../config), the node in
# lib/grasp_ros (where roslaunch and rosrun look for a package's nodes), and on PATH.
configure_file(package.xml.in ${CMAKE_CURRENT_BINARY_DIR}/package.xml @ONLY)
install(TARGETS grasp_ros grasp_ros_teach RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS grasp_ros grasp_ros_teach RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/grasp_ros)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/grasp_ros)
install(FILES launch/grasp_ros.launch DESTINATION ${CMAKE_INSTALL_DATADIR}/grasp_ros/launch)
install(FILES config/grasp_ros.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/grasp_ros/config)
# The same package in the build tree (ROS_PACKAGE_PATH=build/ros/package: the tests' roslaunch):
# the manifest, links to the sources' launch/ and config/, and a link to the node.
set(GRASP_ROS_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/package CACHE INTERNAL "grasp_ros in the build tree")
file(MAKE_DIRECTORY ${GRASP_ROS_PACKAGE_DIR}/grasp_ros)
configure_file(package.xml.in ${GRASP_ROS_PACKAGE_DIR}/grasp_ros/package.xml @ONLY)
foreach(_dir launch config)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${_dir} ${GRASP_ROS_PACKAGE_DIR}/grasp_ros/${_dir} SYMBOLIC)
endforeach()
add_custom_command(TARGET grasp_ros POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:grasp_ros> ${GRASP_ROS_PACKAGE_DIR}/grasp_ros/grasp_ros)
add_custom_command(TARGET grasp_ros_teach POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:grasp_ros_teach> ${GRASP_ROS_PACKAGE_DIR}/grasp_ros/grasp_ros_teach)

# camera_rosbag: a camera driver that plays PointCloud2 messages from a bag file (no master).
# The bag is read by its own reader (plugins/camera_rosbag/bag_reader.h: every length checked
# against the file), not rosbag_storage; chunks are decompressed with libbz2 and liblz4's frame
# API; messages are deserialized with roscpp_serialization after wire.h's checks.
find_library(GRASP_BZ2 bz2)
find_library(GRASP_LZ4 lz4)
if(GRASP_BZ2 AND GRASP_LZ4 AND EXISTS /usr/include/bzlib.h AND EXISTS /usr/include/lz4frame.h
   AND EXISTS /usr/include/tf2_msgs/TFMessage.h)
  pkg_check_modules(GRASP_ROSBAG_DEPS REQUIRED IMPORTED_TARGET roscpp_serialization rostime cpp_common tf2_msgs sensor_msgs)
  grasp_add_plugin(grasp_camera_rosbag ${PROJECT_SOURCE_DIR}/plugins/camera_rosbag/camera_rosbag.cpp
    ${PROJECT_SOURCE_DIR}/plugins/camera_rosbag/bag_reader.cpp)
  target_include_directories(grasp_camera_rosbag SYSTEM PRIVATE ${GRASP_ROSBAG_DEPS_INCLUDE_DIRS})
  target_link_libraries(grasp_camera_rosbag PRIVATE grasp_ros_cloud ${GRASP_BZ2} ${GRASP_LZ4}
    PkgConfig::GRASP_ROSBAG_DEPS nlohmann_json::nlohmann_json)
  message(STATUS "grasp: the camera_rosbag driver is built")
endif()
