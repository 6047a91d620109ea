"""OncePer: at most once a period for each kind, each kind on its own clock."""
from motion_common.throttle import OncePer


def test_each_kind_is_said_once_a_period_and_one_does_not_hide_another():
    once = OncePer(1.0)
    said = [(t, kind) for t in (0.0, 0.4, 0.99, 1.0, 1.5, 2.2)
            for kind in ('quaternion', 'too large') if once.due(kind, t)]
    assert said == [(0.0, 'quaternion'), (0.0, 'too large'), (1.0, 'quaternion'),
                    (1.0, 'too large'), (2.2, 'quaternion'), (2.2, 'too large')]
    late = OncePer(1.0)
    assert late.due('a', 0.0) and late.due('b', 0.5) and not late.due('a', 0.9)
    assert late.due('a', 1.0) and not late.due('b', 1.2) and late.due('b', 1.5)
