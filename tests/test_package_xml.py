"""``package.xml`` declares what the package imports, with a rosdep key and a version floor, and
``requirements.txt`` pins versions that satisfy every floor."""
from __future__ import annotations

import ast
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / 'ambush_planner'

#: Python modules that are not ROS packages: the rosdep key that provides each, and the PyPI
#: distribution that requirements.txt pins. A new third-party import fails
#: test_every_import_is_declared until it is added here and to package.xml.
PYTHON_KEYS = {
    'numpy': ('python3-numpy', 'numpy'),
    'scipy': ('python3-scipy', 'scipy'),
    'networkx': ('python3-networkx', 'networkx'),
    'shapely': ('python3-shapely', 'shapely'),
    'matplotlib': ('python3-matplotlib', 'matplotlib'),
    'contourpy': ('python3-contourpy', 'contourpy'),
    'yaml': ('python3-yaml', 'PyYAML'),
    'PIL': ('python3-pil', 'pillow'),
    'mcap': ('python3-mcap-pip', 'mcap'),
    'mcap_ros2': ('python3-mcap-ros2-support-pip', 'mcap-ros2-support'),
    'highspy': ('python3-highspy-pip', 'highspy'),
    'zstandard': ('python3-zstandard', 'zstandard'),
}
#: Needed at run time without an import of ours: mcap compresses chunks with zstandard.
INDIRECT = {'zstandard'}
#: rosdep keys this repository defines itself (no public rosdep rule), in resource/rosdep.yaml.
LOCAL_KEYS_FILE = ROOT / 'resource' / 'rosdep.yaml'


def imported_modules() -> set[str]:
    """Top-level names of every absolute import in the package's sources."""
    names: set[str] = set()
    for path in PACKAGE.rglob('*.py'):
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names.update(alias.name.split('.')[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split('.')[0])
    return names - set(sys.stdlib_module_names) - {'__future__', 'ambush_planner'}


def declared() -> dict[str, dict[str, str]]:
    """Every dependency of package.xml: key -> {'tag': ..., version attributes}."""
    root = ET.parse(ROOT / 'package.xml').getroot()
    out = {}
    for element in root:
        if element.tag.endswith('depend'):
            out[element.text.strip()] = {'tag': element.tag, **element.attrib}
    return out


def pins() -> dict[str, str]:
    out = {}
    for line in (ROOT / 'requirements.txt').read_text().splitlines():
        match = re.match(r'^([A-Za-z0-9_.\-]+)==([^\s;#]+)', line.strip())
        if match:
            out[match.group(1).lower()] = match.group(2)
    return out


def version(text: str) -> tuple[int, ...]:
    return tuple(int(part) for part in re.findall(r'\d+', text)[:3])


def test_every_import_is_declared():
    deps = declared()
    missing = []
    for module in sorted(imported_modules()):
        key = PYTHON_KEYS.get(module, (module, None))[0]
        if key not in deps:
            missing.append(f'{module} (rosdep key {key})')
    assert not missing, f'imported but not in package.xml: {", ".join(missing)}'
    for module in INDIRECT:
        assert PYTHON_KEYS[module][0] in deps


def test_every_python_dependency_has_a_floor_that_the_pins_satisfy():
    deps, pinned = declared(), pins()
    for module, (key, distribution) in PYTHON_KEYS.items():
        if key not in deps:
            continue
        floor = deps[key].get('version_gte')
        assert floor, f'{key} has no version_gte in package.xml'
        assert deps[key]['tag'] in ('depend', 'exec_depend'), f'{key} is needed at run time'
        pin = pinned.get(distribution.lower())
        assert pin is not None, f'{distribution} is not pinned in requirements.txt'
        assert version(pin) >= version(floor), f'{distribution} {pin} is below the floor {floor}'


def test_pip_keys_are_defined_in_the_local_rosdep_file():
    rules = yaml.safe_load(LOCAL_KEYS_FILE.read_text())
    pip_keys = {key for key in declared() if key.endswith('-pip')}
    assert pip_keys <= set(rules), f'pip keys without a rule: {pip_keys - set(rules)}'
    for key in pip_keys:
        distribution = next(d for k, d in PYTHON_KEYS.values() if k == key)
        for os_rules in rules[key].values():
            assert os_rules['pip']['packages'] == [distribution]
