#!/usr/bin/env bash
# test_graph_faults.sh with mpc_cueing in the washout's place: the player killed mid-bag
# (the return to neutral below the thresholds), garbage on the input (warnings, no crash,
# no NaN, no jump), inverse_kinematics restarted mid-run.
CUEING=mpc_cueing
# shellcheck disable=SC1091
source "$(dirname "$0")/test_graph_faults.sh"
