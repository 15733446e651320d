"""The package builds in an ordinary ROS 2 workspace with colcon, using the documented command (docs/node.md)."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
IGNORED = shutil.ignore_patterns('.venv', '.git', 'build', 'install', 'log', '__pycache__',
                                 '.pytest_cache', '.hypothesis', 'out', '*.egg-info')
#: The workspace build command of docs/node.md (run from the workspace root).
COLCON_BUILD = ['colcon', 'build', '--base-paths', 'src', 'src/ambush_planner/msg_defs']


@pytest.fixture(scope='module')
def workspace(tmp_path_factory):
    ws = tmp_path_factory.mktemp('ws')
    shutil.copytree(ROOT, ws / 'src' / 'ambush_planner', ignore=IGNORED)
    env = dict(os.environ)
    # What `source /opt/ros/kilted/setup.bash` does for an apt install: the underlay is the venv.
    env.update(AMENT_PREFIX_PATH=sys.prefix, CMAKE_PREFIX_PATH=sys.prefix)
    env['PATH'] = f'{Path(sys.executable).parent}{os.pathsep}{env["PATH"]}'
    build = subprocess.run(COLCON_BUILD + ['--cmake-args', '-DBUILD_TESTING=OFF'], cwd=ws, env=env,
                           capture_output=True, text=True, timeout=900)
    assert build.returncode == 0, build.stdout[-4000:] + build.stderr[-4000:]
    return ws, env, build.stdout


def test_colcon_finds_and_builds_both_packages(workspace):
    ws, _, out = workspace
    assert 'Finished <<< ambush_planner_msgs' in out
    assert 'Finished <<< ambush_planner ' in out or 'Finished <<< ambush_planner [' in out
    assert (ws / 'install/ambush_planner/lib/ambush_planner/ambush_planner_node').exists()
    assert (ws / 'install/ambush_planner/share/ament_index/resource_index/packages/ambush_planner').exists()
    assert (ws / 'install/ambush_planner_msgs/share/ambush_planner_msgs/srv/PlanRoute.srv').exists()


def test_the_parameter_file_and_the_policy_are_installed(workspace):
    ws, _, _ = workspace
    share = ws / 'install/ambush_planner/share/ambush_planner'
    installed = {'config/ambush_planner.yaml': 'config/ambush_planner.yaml',
                 'sros2/ambush_planner.policy.xml': 'resource/sros2/ambush_planner.policy.xml'}
    for name, source in installed.items():
        assert (share / name).read_text() == (ROOT / source).read_text()


def test_the_install_space_is_what_python_imports_after_sourcing(workspace):
    ws, env, _ = workspace
    code = ('import ambush_planner, ambush_planner_msgs.srv as s; '
            'print(ambush_planner.__file__); print(s.__file__); print(s.PlanRoute.Response.NO_MAP)')
    run = subprocess.run(['bash', '-c', f'source install/setup.bash && python -c "{code}"'],
                         cwd=ws, env=env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.split()
    assert lines[0].startswith(str(ws / 'install' / 'ambush_planner'))
    assert lines[1].startswith(str(ws / 'install' / 'ambush_planner_msgs'))
    assert lines[2] == '220'


def test_colcon_does_not_descend_into_the_package_without_the_extra_path(workspace):
    ws, env, _ = workspace
    run = subprocess.run(['colcon', 'list', '--names-only', '--base-paths', 'src'], cwd=ws, env=env,
                         capture_output=True, text=True, timeout=120)
    assert run.stdout.split() == ['ambush_planner']
