<!-- grasp_ros with its parameters from a YAML file, and the camera-to-base transform as a
     static transform (replace with your hand-eye calibration; docs/ros.md).
       roslaunch grasp_ros grasp_ros.launch model:=/abs/path/model.grasp
     static_transform_publisher is Debian's tf2-tools package (scripts/install-deps). -->
<launch>
  <arg name="config" default="$(dirname)/../config/grasp_ros.yaml"/>
  <arg name="model"/>
  <arg name="camera_frame" default="camera_depth_optical_frame"/>
  <arg name="base_frame" default="base_link"/>
  <!-- x y z qx qy qz qw of the camera in the base frame -->
  <arg name="camera_pose" default="0 0 0.7 -0.6533 0.6533 -0.2706 0.2706"/>
  <!-- The arm driver's JSON configuration; empty: the YAML's arm_config -->
  <arg name="arm_config" default=""/>
  <node pkg="tf2_ros" type="static_transform_publisher" name="camera_in_base"
        args="$(arg camera_pose) $(arg base_frame) $(arg camera_frame)"/>
  <node pkg="grasp_ros" type="grasp_ros" name="grasp_ros" output="screen">
    <rosparam file="$(arg config)" command="load"/>
    <param name="model" value="$(arg model)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="arm_config" type="str" value="$(arg arm_config)" if="$(eval arg('arm_config') != '')"/>
  </node>
</launch>
