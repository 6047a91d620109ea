#!/usr/bin/env bash
# test_graph_time_base.sh with mpc_cueing in the washout's place: a bag played twice and
# looped, a bag after live input, the node restarted alone (config/mpc_sustained.yaml),
# a 0.4 s stall while the cab is rolled — the graph follows each time, without a jump.
CUEING=mpc_cueing
# shellcheck disable=SC1091
source "$(dirname "$0")/test_graph_time_base.sh"
