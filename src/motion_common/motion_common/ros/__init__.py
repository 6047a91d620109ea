"""The ROS glue every node package shares; only here does the project import rclpy
(``cli``, ``messages`` and ``blas`` do not, so the offline tools may use them)."""
