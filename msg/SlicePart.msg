# One part of a /slice job with several parts (Slice.srv's parts): a mesh and where it goes.
string mesh_path                 # file path or package:// URI; used when set
shape_msgs/Mesh mesh             # metres; used when mesh_path is empty
geometry_msgs/Pose pose          # pose of the part in print_bed; identity: arranged with the others
