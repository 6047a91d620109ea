"""The ground floor of the motion cueing packages (no rclpy outside ``motion_common.ros``).

constants  gravity, the perception thresholds of the paper's Table 1, actuator names
frames     the project's one rotation convention: matrices, quaternions, Euler rates,
           specific force
lti        exact first-order-hold discretisation of linear systems, and its caches
refusal    typed reasons for refusing an input sample
vestibular the otolith and canal transfer functions with their published parameter sets
           (the monitor perceives with them; the MPC can compare perceived signals)
ros        executor, node runner, message and stamp helpers, QoS, parameter descriptors,
           the BLAS guard, command-line helpers
"""
