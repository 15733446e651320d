"""``ambush-planner network GRAPH.json``: the discrete game of Section II on a node-link graph."""
from __future__ import annotations

import argparse
from collections.abc import Hashable

import networkx as nx

from ..errors import InvalidGameError
from ..network import network_game, read_node_link
from ..result import GameResult
from ..solvers import solve
from ..uniform import min_vertex_cut, uniform_reward
from .output import print_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        'network', help='solve the ambush game on a network (node-link JSON)',
        description='Solve the discrete ambush game on a networkx node-link JSON graph. Node '
                    'attribute "reward" (default 1, 0 at source and sink); graph attributes '
                    '"source"/"sink" unless given here. Undirected graphs mean both directions.')
    p.add_argument('graph', metavar='GRAPH.json')
    p.add_argument('--source', help='source node (default: the graph attribute "source")')
    p.add_argument('--sink', help='sink node (default: the graph attribute "sink")')
    p.add_argument('--ambushes', type=int, default=1, metavar='K',
                   help='number of ambush teams RED places at distinct vertices (default 1)')
    p.add_argument('--method', default='auto', choices=['auto', 'lp', 'uniform'],
                   help='solver (default auto: exact 1/kappa when rewards are uniform, else LP)')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.set_defaults(run=run)


def _node(graph: nx.Graph, given: str | None, attribute: str) -> Hashable:
    if given is None:
        if attribute not in graph.graph:
            raise InvalidGameError(f'no --{attribute} given and the graph has no "{attribute}" attribute')
        return graph.graph[attribute]
    for node in graph.nodes:
        if node == given or str(node) == given:
            return node
    raise InvalidGameError(f'{attribute} {given!r} is not a node of the graph')


def summary(result: GameResult, labels: tuple, tails, heads) -> dict:
    """The JSON document of a solved network game (see the README)."""
    return {
        'value': result.value,
        'kappa': result.kappa,
        'blue': [{'source': labels[tails[e]], 'target': labels[heads[e]], 'probability': p}
                 for e, p in enumerate(result.flow) if p > 0],
        'red': [{'node': labels[j], 'probability': q} for j, q in enumerate(result.red) if q > 0],
        'routes': [{'probability': r.probability, 'nodes': [labels[v] for v in r.vertices]}
                   for r in result.routes],
        'certificate': {'upper': result.certificate.upper, 'lower': result.certificate.lower,
                        'gap': result.certificate.gap},
    }


def run(args: argparse.Namespace) -> int:
    if args.ambushes < 1:
        raise InvalidGameError(f'--ambushes must be >= 1, got {args.ambushes}')
    graph = read_node_link(args.graph)
    source = _node(graph, args.source, 'source')
    sink = _node(graph, args.sink, 'sink')
    game = network_game(graph, source, sink, num_ambushes=args.ambushes)
    result = solve(game, method=args.method)
    doc = summary(result, game.vertex_labels, game.tails, game.heads)
    if doc['kappa'] is None and uniform_reward(game) is not None:
        doc['kappa'] = min_vertex_cut(game).kappa
    if args.json:
        print_json(doc)
        return 0
    value = f'{result.exact_value} = {result.value:.6g}' if result.exact_value is not None \
        else f'{result.value:.6g}'
    print(f'{graph.number_of_nodes()} vertices, {game.num_arcs} arcs, '
          f'source {source!r}, sink {sink!r}, {args.ambushes} ambush(es)')
    print(f'game value: {value}' + (f'   (kappa = {doc["kappa"]})' if doc['kappa'] else ''))
    print(f'certificate: upper {result.certificate.upper:.9g}, lower '
          f'{result.certificate.lower:.9g}, gap {result.certificate.gap:.2e}')
    print(f'BLUE routes ({len(result.routes)}):')
    for route in doc['routes']:
        print(f'  {route["probability"]:.6f}  ' + ' -> '.join(map(str, route['nodes'])))
    print('RED ambush probabilities:')
    for site in doc['red']:
        print(f'  {site["node"]!s:>8}  {site["probability"]:.6f}')
    return 0
