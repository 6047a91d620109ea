"""No sample lost in the graph: every /vehicle/accel sample the probe saw has a pose
command and a platform answer (head_accel) with its stamp, but for a leading run the
listener connected to too late for (common.late_listener_prefix: the platform answered
them, so the graph commanded them).

  check_samples.py PLAYED.json N_SAMPLES
"""
import json
import sys

from common import LATE_LISTENER_MAX, late_listener_prefix


def main() -> int:
    g = json.load(open(sys.argv[1]))
    n_samples = int(sys.argv[2])
    sent, cmd, head = g['accel'], set(g['pose_cmd']), set(g['head_accel'])
    late = late_listener_prefix(sent, cmd, head)
    lost_cmd = sum(s not in cmd for s in sent[late:])
    lost_head = sum(s not in head for s in sent)
    print(f'{len(sent)} samples at 100 Hz: {lost_cmd} without a pose command, {lost_head} '
          f'without a platform answer' + (f' (the first {late} commanded before the '
                                          'listener was connected)' if late else ''))
    return 0 if (len(sent) == n_samples and lost_cmd == 0 and lost_head == 0
                 and late <= LATE_LISTENER_MAX) else 1


if __name__ == '__main__':
    sys.exit(main())
