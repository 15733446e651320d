"""The node's parameters: declared with descriptors (ranges, read-only), validated on set.

Lengths are metres. ``0`` for a spacing means "derived from the ambush radius R" (R / 3);
``-1`` for ``safe_radius`` means 2 R; ``-1`` for ``seed`` means OS entropy.

:data:`SPECS` is the one source of the parameters: the node declares them from it, and
``python -m ambush_planner.ros.parameters`` writes the installed parameter file
``config/ambush_planner.yaml`` and the parameter table of ``docs/node.md`` from it.

A parameter whose default is a float also takes an integer (``ambush_radius: 4`` in a YAML
file, ``-p ambush_radius:=4``, ``ros2 param set ... 4``): it is declared with dynamic typing
and checked here, where rclpy would refuse the node's start-up.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node
from rclpy.parameter import Parameter

from ..sampled.settings import (CAPTURE_RULES, DEFAULT_TIME_LIMIT, GRAPH_TYPES, MAX_SITE_ROUNDS,
                                SampledGameSettings)

BIG = 1e9
#: Values of the on/off/auto parameters, and the settings they give (None: the map decides).
SWITCH_SETTING = {'auto': None, 'on': True, 'off': False}
SWITCH = tuple(SWITCH_SETTING)
#: Upper bound on num_ambushes accepted from parameters and requests.
MAX_AMBUSHES = 64


@dataclass(frozen=True)
class Spec:
    default: Any
    description: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    #: Values strictly between these two are refused although inside ``[low, high]``.
    excluded: tuple[float, float] | None = None


SPECS: dict[str, Spec] = {
    'ambush_radius': Spec(5.0, 'RED reach R (m): BLUE is caught passing within R of an ambush',
                          1e-6, BIG),
    'num_ambushes': Spec(1, 'k: ambushes RED sets at distinct sites', 1, MAX_AMBUSHES),
    'graph_type': Spec('grid', 'graph builder: grid (8-connected), prm (PRM*), rrg (RRG) or '
                               'lattice (forward maneuvers of turning radius >= '
                               'min_turning_radius)', choices=GRAPH_TYPES),
    'graph_spacing': Spec(0.0, 'grid step (m); 0 = R / 3', 0.0, BIG),
    'min_turning_radius': Spec(0.0, 'lattice graph: the vehicle\'s minimum turning radius M (m); '
                                    'every route has curvature <= 1/M; 0 = R', 0.0, BIG),
    'num_samples': Spec(1000, 'PRM*/RRG samples', 2, 10_000_000),
    'ambush_spacing': Spec(0.0, 'ambush-site lattice step (m); 0 = R / 3', 0.0, BIG),
    'capture': Spec('segment', 'capture rule: segment (faithful) or nodes (the paper\'s rule)',
                    choices=CAPTURE_RULES),
    'safe_radius': Spec(-1.0, 'no reward within this distance (m) of start and goal; -1 = 2 R',
                        -1.0, BIG),
    'gap_sites': Spec('auto', "RED's sites C_ik on the gaps between obstacles; auto = on for "
                              'polygon maps, off for occupancy grids', choices=SWITCH),
    'offset_vertices': Spec('auto', "graph vertices on the obstacles' offset curves at 2R "
                                    'multiples; auto = on for polygon maps, off for grids',
                            choices=SWITCH),
    'site_rounds': Spec(-1, 'rounds of RED site generation where the routes are exposed; '
                            '-1 = 16 for polygon maps, 0 for grids', -1, MAX_SITE_ROUNDS),
    'robust': Spec('auto', 'grow reach zones by the site spacing / sqrt(2), so that the LP value '
                           'bounds an ambush anywhere on the map (k = 1); auto = on for '
                           'occupancy grids, off for polygon maps', choices=SWITCH),
    'max_length_ratio': Spec(0.0, 'keep BLUE\'s expected route length within this multiple of '
                                  'the shortest path (>= 1); 0 = no budget', 0.0, BIG,
                             excluded=(0.0, 1.0)),
    'smoothing': Spec(True, 'shortcut and chamfer every route inside the free space without '
                            'entering any ambush zone more often; kept when the value against an '
                            'ambush anywhere does not rise'),
    'exact_routes': Spec(True, "hand out the continuous game's routes where they apply (a polygon "
                               'map at its segments; between poses, grids up to 4M cells) and '
                               "their guarantee is no higher than the LP's: no LP when they are "
                               'proven optimal'),
    'vehicle_radius': Spec(0.0, 'obstacles are inflated by this radius (m)', 0.0, BIG),
    'occupied_threshold': Spec(65, 'occupancy value (0..100) from which a cell is an obstacle',
                               1, 100),
    'unknown_is_occupied': Spec(True, 'treat unknown (-1) cells as obstacles'),
    'seed': Spec(-1, 'seed of graph sampling and route draws; -1 = OS entropy', -1, 2**31 - 1),
    'replan_on_map_update': Spec(True, 'replan the running mission from the vehicle\'s pose when '
                                       'the map or the reward map changes'),
    'goal_tolerance': Spec(1.0, 'a mission ends when the vehicle is this close (m) to its goal',
                           1e-6, BIG),
    'vehicle_pose_topic': Spec('vehicle_pose', 'topic of the vehicle\'s pose '
                               '(geometry_msgs/PoseWithCovarianceStamped, map_frame)',
                               read_only=True),
    'log_dir': Spec('~/.ros/ambush_planner/logs', 'directory of the MCAP run logs; empty = off',
                    read_only=True),
    'solver_time_limit': Spec(DEFAULT_TIME_LIMIT, 'seconds a plan may take: the solve stops at '
                              '3/4 of it with the best routes found and their guarantee '
                              '(certificate_gap > 0); TIMEOUT if no solver round ends',
                              1e-3, BIG),
    'map_frame': Spec('map', 'frame of maps, poses and paths', read_only=True),
    'max_map_cells': Spec(16_000_000, 'maps with more cells are rejected', 1, 2**31 - 1),
    'autostart': Spec(True, 'configure and activate at start-up (false: wait for a lifecycle '
                            'manager)', read_only=True),
}


def _is_float(spec: Spec) -> bool:
    return isinstance(spec.default, float)


def _descriptor(name: str, spec: Spec) -> ParameterDescriptor:
    description = spec.description
    if spec.choices:
        description += f' (one of: {", ".join(spec.choices)})'
    d = ParameterDescriptor(name=name, description=description, read_only=spec.read_only,
                            dynamic_typing=_is_float(spec))
    if spec.low is not None:
        if isinstance(spec.default, int) and not isinstance(spec.default, bool):
            d.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=0)]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(spec.low),
                                                         to_value=float(spec.high), step=0.0)]
    if spec.choices:
        d.additional_constraints = f'one of: {", ".join(spec.choices)}'
    return d


class NodeParameters:
    """Declares the parameters on ``node`` and checks every change before it is accepted.

    A start-up value rclpy itself refuses (out of its declared range, of the wrong type) is not
    fatal here: the parameter keeps its default and :meth:`problems` reports the value, so that
    the node's *configure* fails with the reason instead of the process with a traceback.
    """

    def __init__(self, node: Node) -> None:
        self._node = node
        self._refused: list[str] = []
        for name, spec in SPECS.items():
            try:
                node.declare_parameter(name, spec.default, _descriptor(name, spec))
            except (InvalidParameterTypeException, InvalidParameterValueException) as exc:
                self._refused.append(f'parameter {name}: {exc}')
                node.declare_parameter(name, spec.default, _descriptor(name, spec),
                                       ignore_override=True)
        node.add_on_set_parameters_callback(self._on_set)

    def problems(self) -> list[str]:
        """Why the parameters cannot be used, if they cannot (start-up values refused or out
        of range)."""
        out = list(self._refused)
        for name in SPECS:
            problem = check(name, self._node.get_parameter(name).value)
            if problem:
                out.append(f'parameter {name}: {problem}')
        return out

    def __getitem__(self, name: str) -> Any:
        value = self._node.get_parameter(name).value
        return float(value) if _is_float(SPECS[name]) else value

    def _on_set(self, parameters: list[Parameter]) -> SetParametersResult:
        for p in parameters:
            problem = check(p.name, p.value)
            if problem:
                return SetParametersResult(successful=False, reason=f'{p.name}: {problem}')
        return SetParametersResult(successful=True)

    def snapshot(self) -> dict[str, Any]:
        return {name: self[name] for name in SPECS}

    def settings(self, *, ambush_radius: float, num_ambushes: int, seed: int | None,
                 max_length_ratio: float | None = None) -> SampledGameSettings:
        """The core settings for one plan (radius, k and the length budget from the request,
        or the parameters)."""
        return settings_from(self, ambush_radius=ambush_radius, num_ambushes=num_ambushes,
                             seed=seed, max_length_ratio=max_length_ratio)


def settings_from(values: Any, *, ambush_radius: float, num_ambushes: int,
                  seed: int | None, max_length_ratio: float | None = None) -> SampledGameSettings:
    """The core settings from parameter ``values`` (anything indexed by parameter name: the
    node's parameters, or ``{name: spec.default}``), with radius, k and seed given, and the
    length budget if given (else the parameter's)."""
    return SampledGameSettings(
        ambush_radius=ambush_radius, num_ambushes=num_ambushes,
        graph_type=values['graph_type'], graph_spacing=values['graph_spacing'] or None,
        min_turning_radius=values['min_turning_radius'] or None,
        num_samples=values['num_samples'], ambush_spacing=values['ambush_spacing'] or None,
        capture=values['capture'], gap_sites=SWITCH_SETTING[values['gap_sites']],
        offset_vertices=SWITCH_SETTING[values['offset_vertices']],
        site_rounds=None if values['site_rounds'] < 0 else values['site_rounds'],
        safe_radius=None if values['safe_radius'] < 0 else values['safe_radius'],
        vehicle_radius=values['vehicle_radius'], occupied_threshold=values['occupied_threshold'],
        unknown_is_occupied=values['unknown_is_occupied'],
        robust=SWITCH_SETTING[values['robust']], smoothing=values['smoothing'],
        exact_routes=values['exact_routes'], seed=seed,
        max_length_ratio=values['max_length_ratio'] if max_length_ratio is None
        else max_length_ratio)


def check(name: str, value: Any) -> str | None:
    """Why ``value`` is not acceptable for parameter ``name``, or None (ranges and choices)."""
    spec = SPECS.get(name)
    if spec is None:
        return None
    kind = type(spec.default)
    if _is_float(spec):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f'{value!r} is not a number'
    elif type(value) is not kind:
        return f'{value!r} is not of type {kind.__name__}'
    if spec.choices and value not in spec.choices:
        return f'{value!r} is not one of {", ".join(spec.choices)}'
    if isinstance(value, float) and not math.isfinite(value):
        return f'{value!r} is not finite'
    if spec.low is not None and not (spec.low <= value <= spec.high):
        return f'{value!r} is outside [{spec.low:g}, {spec.high:g}]'
    if spec.excluded is not None and spec.excluded[0] < value < spec.excluded[1]:
        return f'{value!r} lies in ({spec.excluded[0]:g}, {spec.excluded[1]:g}), which is refused'
    return None


# --- the parameter file and the documentation, from SPECS -----------------------------------
#: Where the generated files live, relative to the repository root.
PARAMETER_FILE = 'config/ambush_planner.yaml'
PARAMETER_DOC = 'docs/node.md'
DOC_BEGIN = '<!-- parameter table: generated from ambush_planner/ros/parameters.py -->'
DOC_END = '<!-- end of the parameter table -->'


def parameter_file() -> str:
    """``config/ambush_planner.yaml``: every parameter with its default, for ``--params-file``
    (``/**`` matches the node under any name and namespace)."""
    lines = ['# ambush_planner_node parameters, with their defaults (generated from',
             '# ambush_planner/ros/parameters.py). Start the node with them:',
             '#   ros2 run ambush_planner ambush_planner_node --ros-args --params-file \\',
             '#     $(ros2 pkg prefix ambush_planner)/share/ambush_planner/config/ambush_planner.yaml',
             '/**:', '  ros__parameters:']
    for name, spec in SPECS.items():
        lines.append(f'    # {spec.description}' + (' (read-only)' if spec.read_only else ''))
        lines.append(f'    {name}: {_yaml_value(spec.default)}')
    return '\n'.join(lines) + '\n'


def _yaml_value(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):
        return "'" + value.replace("'", "''") + "'"
    return repr(value)


def parameter_table() -> str:
    """The Markdown table of ``docs/node.md`` (between :data:`DOC_BEGIN` and :data:`DOC_END`)."""
    rows = ['| parameter | default | range / choices | read-only | meaning |',
            '|---|---|---|---|---|']
    for name, spec in SPECS.items():
        if spec.choices:
            allowed = ' \\| '.join(spec.choices)
        elif spec.excluded is not None:
            allowed = f'{spec.low:g} or ≥ {spec.excluded[1]:g}'
        elif spec.low is not None and spec.high is not None and spec.high < BIG:
            allowed = f'{spec.low:g} … {spec.high:g}'
        elif spec.low is not None:
            allowed = f'≥ {spec.low:g}'
        else:
            allowed = ''
        rows.append(f'| `{name}` | `{spec.default!r}` | {allowed} | '
                    f'{"yes" if spec.read_only else ""} | {spec.description} |')
    return '\n'.join(rows) + '\n'


def with_table(document: str) -> str:
    """``document`` (docs/node.md) with its parameter table replaced by :func:`parameter_table`."""
    head, rest = document.split(DOC_BEGIN, 1)
    _, tail = rest.split(DOC_END, 1)
    return f'{head}{DOC_BEGIN}\n{parameter_table()}{DOC_END}{tail}'


def main() -> None:
    """Write ``config/ambush_planner.yaml`` and the table of ``docs/node.md`` (run from the
    repository root)."""
    Path(PARAMETER_FILE).write_text(parameter_file())
    doc = Path(PARAMETER_DOC)
    doc.write_text(with_table(doc.read_text()))
    print(f'wrote {PARAMETER_FILE} and the table of {PARAMETER_DOC}')


if __name__ == '__main__':
    main()
