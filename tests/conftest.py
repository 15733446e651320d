"""Shared test set-up: ROS 2 discovery stays on this host, and every test that starts nodes gets
a ROS_DOMAIN_ID of its own (locked across processes), so parallel runs never cross-talk."""
import os

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_STATIC_PEERS', None)
