#!/usr/bin/python3
"""Seeds for fuzz_rosbag (scripts/fuzz.sh --ros): small ROS 1 bags with the topics
read_flight_bag reads by default, from the first rows of the authors' command.txt
(ux,uy,uz,x,y,z,wx,wy,wz,wp_index,t), written with rosbag's Python API.
    make_rosbag_seeds.py COMMAND_TXT OUT_DIR
"""
import os
import sys

import rosbag
import rospy
from geometry_msgs.msg import PointStamped, PoseStamped, Twist
from std_msgs.msg import Int32, Time


def rows(path, n):
    with open(path) as f:
        for line in f.readlines()[:n]:
            yield [float(v) for v in line.strip().split(",")]


def write(path, data, pose_topic, extras, compression="none"):
    origin = 1000000000
    with rosbag.Bag(path, "w", compression=compression) as bag:
        if extras:
            bag.write("/tubewatch/time_origin", Time(rospy.Time(origin)), rospy.Time(origin))
        for seq, r in enumerate(data):
            stamp = rospy.Time(origin) + rospy.Duration.from_sec(r[10])
            pose = PoseStamped()
            pose.header.seq = seq
            pose.header.stamp = stamp
            pose.header.frame_id = "world"
            pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = r[3], r[4], r[5]
            pose.pose.orientation.w = 1.0
            bag.write(pose_topic, pose, stamp)
            cmd = Twist()
            cmd.linear.x, cmd.linear.y, cmd.linear.z = r[0], r[1], r[2]
            bag.write("/tello/cmd_vel", cmd, stamp)
            if extras:
                wp = PointStamped()
                wp.header.stamp = stamp
                wp.point.x, wp.point.y, wp.point.z = r[6], r[7], r[8]
                bag.write("/tubewatch/waypoint", wp, stamp)
                bag.write("/tubewatch/waypoint_index", Int32(int(r[9])), stamp)


def main():
    src, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    data = list(rows(src, 8))
    write(os.path.join(out, "vrpn-all-topics.bag"), data, "/vrpn_client_node/tello/pose", True)
    write(os.path.join(out, "mocap-minimal.bag"), data[:3], "/mocap_node/tello/pose", False)
    write(os.path.join(out, "vrpn-bz2.bag"), data[:4], "/vrpn_client_node/tello/pose", True, "bz2")


if __name__ == "__main__":
    main()
