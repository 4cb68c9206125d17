"""Kinematics, inverse kinematics, paths, collision checking and time-optimal timing."""
