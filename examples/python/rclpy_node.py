#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""A ROS 2 node: sensor_msgs/LaserScan in, landmarks out (as JSON on a std_msgs/String topic).

Untested here: ROS 2 is not installed on the machines that build scanfeat. Run it where it is:

    source /opt/ros/humble/setup.bash
    PYTHONPATH=/path/to/scanfeat/build/python:$PYTHONPATH python3 rclpy_node.py --ros-args \
        -r scan:=/scan -p sigma_range:=0.01

LaserScan semantics: ranges outside [range_min, range_max], NaN and inf are no returns; a
negative angle_increment (a scanner mounted upside down) is turned into a positive one by
reversing the ranges, and the beam indices of the output then count from angle_max.
"""
import json

import numpy as np
import rclpy
from rclpy.node import Node
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

import scanfeat


class LandmarkNode(Node):
    def __init__(self):
        super().__init__("scanfeat_landmarks")
        sigma = self.declare_parameter("sigma_range", 0.01).value
        self.extractor = scanfeat.Extractor(scanfeat.Params({"noise": {"sigma_range": sigma}}))
        self.pub = self.create_publisher(String, "landmarks", 10)
        self.create_subscription(LaserScan, "scan", self.on_scan, 10)

    def on_scan(self, msg):
        r = np.asarray(msg.ranges, dtype=np.float64)
        r[(r < msg.range_min) | (r > msg.range_max)] = np.nan
        angle_min, inc = msg.angle_min, msg.angle_increment
        if inc < 0:
            r, angle_min, inc = r[::-1].copy(), msg.angle_min + inc * (len(r) - 1), -inc
        times = np.arange(len(r)) * msg.time_increment if msg.time_increment > 0 else None
        try:
            lm = self.extractor.extract(r, angle_min, inc, times=times)
        except ValueError as e:
            self.get_logger().warn("scan skipped: %s" % e)
            return
        d = lm.to_dict()
        d["frame_id"] = msg.header.frame_id
        d["stamp"] = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        self.pub.publish(String(data=json.dumps(d)))


def main():
    rclpy.init()
    rclpy.spin(LandmarkNode())


if __name__ == "__main__":
    main()
