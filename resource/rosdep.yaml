# rosdep rules for the dependencies that only PyPI provides. Register them once:
#   echo "yaml file://$PWD/resource/rosdep.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-ambush-planner.list
#   rosdep update
python3-mcap-pip:
  debian:
    pip:
      packages: [mcap]
  ubuntu:
    pip:
      packages: [mcap]
python3-mcap-ros2-support-pip:
  debian:
    pip:
      packages: [mcap-ros2-support]
  ubuntu:
    pip:
      packages: [mcap-ros2-support]
python3-highspy-pip:
  debian:
    pip:
      packages: [highspy]
  ubuntu:
    pip:
      packages: [highspy]
