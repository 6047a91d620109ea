"""Parameter table, validation and ROS parameter files."""
import math

import pytest

from motion_cueing.params import (SPEC_BY_NAME, WashoutParams, load_params_and_settings,
                                  load_params_file, validate, write_params_file)


def test_defaults_are_within_their_ranges_and_rate_limit_is_table_1():
    p = WashoutParams()
    for name, spec in SPEC_BY_NAME.items():
        assert spec.low <= p.get(name) <= spec.high, name
    assert p.get('tilt.rate_limit') == pytest.approx(math.radians(3.0))


def test_out_of_range_and_unknown_values_are_refused_with_the_name():
    with pytest.raises(ValueError, match='translation.x.omega_hp'):
        WashoutParams().with_values({'translation.x.omega_hp': -1.0})
    with pytest.raises(ValueError, match='tilt.y.omega'):
        WashoutParams().with_values({'tilt.y.omega': float('nan')})
    with pytest.raises(KeyError, match='nope'):
        WashoutParams().with_values({'nope': 1.0})


def test_params_file_round_trip(tmp_path):
    p = WashoutParams().with_values({'translation.y.a_max': 2.5, 'tilt.x.omega': 1.25})
    path = tmp_path / 'w.yaml'
    write_params_file(str(path), p, header='tuned')
    q = load_params_file(str(path))
    assert q.as_dict() == p.as_dict()


def test_a_ros2_param_dump_file_is_taken_and_its_own_keys_ignored(tmp_path):
    """What `ros2 param dump /washout` writes: every parameter, integers where a user
    wrote them, and ROS's own use_sim_time and start_type_description_service."""
    path = tmp_path / 'dump.yaml'
    path.write_text('/washout:\n  ros__parameters:\n    frame_id: platform_neutral\n'
                    '    input_timeout: 1\n    max_dt: 0.05\n    neutral_rate: 100\n'
                    '    start_type_description_service: true\n    use_sim_time: false\n'
                    '    qos_overrides:\n      /parameter_events:\n        publisher:\n'
                    '          depth: 1000\n'
                    '    translation:\n      x:\n        a_max: 3\n')
    params, settings = load_params_and_settings(str(path))
    assert params.get('translation.x.a_max') == 3.0 and settings['input_timeout'] == 1.0


@pytest.mark.parametrize('text, match', [
    ('washout:\n  ros__parameters:\n    translation:\n      x:\n        a_mx: 2.0\n',
     r'translation.x.a_mx \(did you mean translation.x.a_max\?\)'),
    ('other:\n  ros__parameters: {}\n', 'no "washout: ros__parameters:"'),
    ('washout:\n  ros__parameters:\n    input_timeout: 0.02\n    max_dt: 0.05\n',
     'max_dt must not exceed input_timeout'),
    ('washout:\n  ros__parameters:\n    tilt:\n      x:\n        omega: fast\n',
     'tilt.x.omega must be a number'),
    ('washout:\n  ros__parameters:\n    input_timout: 1.0\n', r'did you mean input_timeout\?'),
    ('washout: {ros__parameters: [\n', 'not valid YAML')])
def test_tools_refuse_what_the_node_refuses(tmp_path, text, match):
    """Unknown keys (with the closest known one), a missing section, inconsistent settings,
    text for a number, bad YAML: the same reasons the node gives."""
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_params_file(str(path))


def test_one_validation_for_node_and_tools():
    params, settings = validate({'translation.y.a_max': 2, 'return_omega': 0.5})
    assert params.get('translation.y.a_max') == 2.0 and settings['return_omega'] == 0.5
    assert settings['input_timeout'] == 0.2                 # defaults where not given
    with pytest.raises(ValueError, match='outside'):
        validate({'return_omega': 50.0})
