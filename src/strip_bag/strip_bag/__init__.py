"""Recording and replay of strip stabilizer sessions (MCAP, rosbag2 layout).

ROS-free modules: msgdefs, bagwriter, bagreader, info, recover, analyze.
ROS modules (import rclpy): record, play.
"""
