# A teaching session of grasp_ros_teach: published on ~progress (latched) after every step and
# returned by each of its services. Everything listed is on disk in `dataset` (each step is
# written as it is made). Frames: header.frame_id is the base frame.
Header header
bool success                  # false: the request was refused, nothing changed; `error` says why
string error
string event                  # what the request did: started, captured, recorded,
                              # undid_demonstration, undid_view, nothing_to_undo, saved, listed;
                              # refused (success false)
string dataset                # the dataset folder (grasp train --dataset reads it)
uint32 views
uint32 demonstrations
int32 current_view            # the view demonstrations are recorded for; -1 before the first
string current_class
float64 current_alpha         # radians, [0, 2π)
geometry_msgs/Pose pose       # event "recorded": the demonstration's tool pose (grasp's tool
                              # frame: z approach, y closing), base frame
string[] view_classes         # per view, in order
float64[] view_alphas         # radians
uint32[] view_demonstrations
