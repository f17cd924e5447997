"""Getting a written trajectory out: a uniform-grid CSV, ROS 2 JointTrajectory, URScript, PNG and SVG plots.

Every export re-evaluates the exact trajectory rebuilt from `segments*.parquet`, so what it holds is the
motion that was planned and verified, at any rate.
"""
