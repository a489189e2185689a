"""Synthetic experiments with ground truth: the robot arm and gait."""
