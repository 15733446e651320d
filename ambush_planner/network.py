"""The discrete ambush game on a network (Section II): ambush sites are the vertices.

An undirected graph means both directions. Every vertex has a reward ``alpha`` (node attribute
``reward``, default 1); the source and the sink default to 0 (the paper's "green areas").
BLUE's load on vertex ``j`` is ``alpha_j`` times the probability of entering ``j``.
"""
from __future__ import annotations

import math
from collections.abc import Hashable, Mapping
from pathlib import Path

import networkx as nx
import numpy as np
import scipy.sparse as sp

from .checks import read_json
from .errors import InvalidGameError, NoPathError
from .game import AmbushGame

REWARD = 'reward'


def network_game(graph: nx.Graph, source: Hashable, sink: Hashable, *,
                 rewards: Mapping[Hashable, float] | None = None,
                 num_ambushes: int = 1) -> AmbushGame:
    """The Section II game on ``graph``: BLUE from ``source`` to ``sink``, RED on the vertices.

    Rewards come from ``rewards`` if given, else from the node attribute ``reward``; missing ones
    are 1 inside and 0 at the source and the sink.
    """
    if source not in graph:
        raise InvalidGameError(f'source {source!r} is not a node of the graph')
    if sink not in graph:
        raise InvalidGameError(f'sink {sink!r} is not a node of the graph')
    if source == sink:
        raise InvalidGameError('source and sink must differ')
    directed = graph.to_directed() if not graph.is_directed() else graph
    if not nx.has_path(directed, source, sink):
        raise NoPathError(f'there is no path from {source!r} to {sink!r}')
    labels = tuple(graph.nodes)
    index = {node: i for i, node in enumerate(labels)}
    alpha = np.empty(len(labels))
    for i, node in enumerate(labels):
        default = 0.0 if node in (source, sink) else 1.0
        given = rewards.get(node) if rewards is not None else graph.nodes[node].get(REWARD)
        alpha[i] = _reward(node, default if given is None else given)
    edges = [(index[u], index[v]) for u, v in directed.edges() if u != v]
    tails = np.array([u for u, _ in edges], dtype=np.int64)
    heads = np.array([v for _, v in edges], dtype=np.int64)
    return vertex_game(len(labels), tails, heads, index[source], index[sink], alpha,
                       num_ambushes=num_ambushes, vertex_labels=labels)


def vertex_game(num_vertices: int, tails: np.ndarray, heads: np.ndarray, source: int, sink: int,
                rewards: np.ndarray, *, num_ambushes: int = 1,
                vertex_labels: tuple | None = None,
                vertex_xy: np.ndarray | None = None) -> AmbushGame:
    """A game whose site ``j`` is vertex ``j``, capturing every arc that enters it (reward ``alpha_j``)."""
    rewards = np.asarray(rewards, dtype=float)
    if rewards.shape != (num_vertices,):
        raise InvalidGameError(f'need one reward per vertex ({num_vertices}), got {rewards.shape}')
    capture = sp.csr_matrix((rewards[heads], (heads, np.arange(heads.size))),
                            shape=(num_vertices, heads.size))
    return AmbushGame(num_vertices=num_vertices, tails=tails, heads=heads, source=source,
                      sink=sink, capture=capture, num_ambushes=num_ambushes, vertex_sites=True,
                      vertex_xy=vertex_xy, vertex_labels=vertex_labels, site_labels=vertex_labels,
                      site_xy=vertex_xy)


def _reward(node: Hashable, value: object) -> float:
    try:
        alpha = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidGameError(f'reward of node {node!r} is not a number: {value!r}') from None
    if not math.isfinite(alpha) or alpha < 0:
        raise InvalidGameError(f'reward of node {node!r} must be finite and >= 0, got {value!r}')
    return alpha


def read_node_link(path: str | Path) -> nx.Graph:
    """Read a networkx node-link JSON file (``"edges"`` or ``"links"``)."""
    data = read_json(path, InvalidGameError)
    if not isinstance(data, dict) or 'nodes' not in data:
        raise InvalidGameError(f'{path} is not networkx node-link JSON (no "nodes")')
    edges_key = 'edges' if 'edges' in data else 'links'
    try:
        return nx.node_link_graph(data, edges=edges_key)
    except (KeyError, TypeError, nx.NetworkXError) as exc:
        raise InvalidGameError(f'{path} is not valid node-link JSON: {exc}') from None
