"""AmbushGame validates its data; the core never imports ROS."""
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse as sp

from ambush_planner import AmbushGame, InvalidGameError


def make(**overrides):
    args = dict(num_vertices=3, tails=np.array([0, 1]), heads=np.array([1, 2]), source=0, sink=2,
                capture=sp.csr_matrix(np.array([[1.0, 0.0], [0.0, 0.0]])))
    args.update(overrides)
    return AmbushGame(**args)


def test_valid_game_properties():
    game = make()
    assert (game.num_arcs, game.num_sites) == (2, 2)
    assert game.site_rewards.tolist() == [1.0, 0.0]
    assert game.loads(np.array([1.0, 1.0])).tolist() == [1.0, 0.0]
    assert (game.flow_matrix() @ np.array([1.0, 1.0]) - game.supply()).tolist() == [0, 0, 0]


@pytest.mark.parametrize('overrides, words', [
    (dict(num_vertices=1), 'at least 2'),
    (dict(heads=np.array([1, 5])), 'endpoints'),
    (dict(source=2), 'differ'),
    (dict(sink=7), 'source and sink must lie'),
    (dict(capture=sp.csr_matrix(np.ones((2, 3)))), 'columns'),
    (dict(capture=sp.csr_matrix(np.array([[np.nan, 0.0]]))), 'finite'),
    (dict(capture=sp.csr_matrix(np.array([[-1.0, 0.0]]))), 'non-negative'),
    (dict(num_ambushes=0), 'num_ambushes'),
    (dict(num_ambushes=1.5), 'num_ambushes'),
    (dict(num_ambushes=3), 'exceeds'),
])
def test_malformed_games_are_rejected(overrides, words):
    with pytest.raises(InvalidGameError, match=words):
        make(**overrides)


def test_core_imports_no_ros():
    code = ('import sys, ambush_planner, ambush_planner.cli, pkgutil, importlib\n'
            'for m in pkgutil.walk_packages(ambush_planner.__path__, "ambush_planner."):\n'
            '    if not m.name.startswith("ambush_planner.ros") and not m.name.endswith("__main__"):\n'
            '        importlib.import_module(m.name)\n'
            'bad = [m for m in sys.modules if m.split(".")[0] in '
            '("rclpy", "rosidl_runtime_py", "nav_msgs", "geometry_msgs", "std_msgs", '
            '"ambush_planner_msgs", "visualization_msgs")]\n'
            'print(bad); sys.exit(1 if bad else 0)')
    run = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
