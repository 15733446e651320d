"""The thin ROS 2 layer over the pure core: the node, message conversion, run logging."""
