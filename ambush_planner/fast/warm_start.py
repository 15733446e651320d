"""Warm starts for replanning: the previous plan's support, mapped onto a new game.

After a local map change the graph is rebuilt, so vertex, arc and site indices change. A
:class:`WarmStart` carries, *in the new game's indices*, the arcs BLUE used, the sites that were
tight or ambushed, and RED's marginals. They are mapped by coordinates (``vertex_xy``,
``site_xy``: each old point goes to the nearest new one within a matching radius), or by index
when a game has no coordinates and the sizes agree. What no longer exists (a closed corridor's
arcs) is dropped. A warm start only decides where :func:`~ambush_planner.fast.solve_fast`
starts; the oracles still certify the answer on the whole new game, so a poor mapping costs
time, never correctness.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..certificate import feasible_red
from ..errors import InvalidGameError
from ..game import AmbushGame
from ..result import GameResult

#: Flows and marginals at or below this count as zero when reading a plan's support.
SUPPORT_TOLERANCE = 1e-9
#: Default matching radius, as a fraction of the new game's median arc length / site spacing.
MATCH_FRACTION = 0.25
#: Most loaded sites carried over besides RED's support (degenerate plans have thousands of
#: tight sites; the rows that matter after a change are found again by RED's oracle).
LOADED_SITES = 50


@dataclass(frozen=True, eq=False)
class WarmStart:
    """Hints for one game: arcs and site rows to start the master with, and RED's marginals.

    ``red`` has one entry per site of the game; BLUE's first path is its best reply to it.
    """

    arcs: np.ndarray
    sites: np.ndarray
    red: np.ndarray
    num_arcs: int
    num_sites: int

    def check_fits(self, game: AmbushGame) -> None:
        """Raise InvalidGameError unless these hints were made for a game of ``game``'s sizes."""
        if (self.num_arcs, self.num_sites) != (game.num_arcs, game.num_sites):
            raise InvalidGameError(
                f'the warm start was made for a game with {self.num_arcs} arcs and '
                f'{self.num_sites} sites, not {game.num_arcs} and {game.num_sites}; '
                'build it with WarmStart.from_previous(new_game, old_game, old_result)')

    @classmethod
    def from_result(cls, game: AmbushGame, result: GameResult) -> WarmStart:
        """Hints for re-solving ``game`` itself (e.g. after changing rewards or k)."""
        arcs, sites = _support(game, result)
        return cls._make(game, arcs, sites, result.red)

    @classmethod
    def from_previous(cls, game: AmbushGame, previous_game: AmbushGame,
                      previous_result: GameResult, *,
                      match_radius: float | None = None) -> WarmStart:
        """Map ``previous_result`` (a solution of ``previous_game``) onto ``game``.

        Vertices and sites are matched by coordinates when both games have them, else by index
        (the sizes must then agree). ``match_radius`` (metres) defaults to a quarter of the new
        game's median arc length for vertices and of its median site spacing for sites.
        """
        arcs, sites = _support(previous_game, previous_result)
        vertex_map = _match(previous_game.vertex_xy, game.vertex_xy, previous_game.num_vertices,
                            game.num_vertices, 'vertex',
                            match_radius if match_radius is not None else _arc_scale(game))
        site_map = _match(previous_game.site_xy, game.site_xy, previous_game.num_sites,
                          game.num_sites, 'site',
                          match_radius if match_radius is not None else _site_scale(game))
        # Terminals may be virtual (no coordinates): they map to the new game's terminals.
        vertex_map[previous_game.source], vertex_map[previous_game.sink] = game.source, game.sink
        new_arcs = _arcs_between(game, vertex_map[previous_game.tails[arcs]],
                                 vertex_map[previous_game.heads[arcs]])
        new_sites = site_map[sites]
        red = np.zeros(game.num_sites)
        ambushed = np.flatnonzero((previous_result.red > SUPPORT_TOLERANCE) & (site_map >= 0))
        np.maximum.at(red, site_map[ambushed], previous_result.red[ambushed])
        return cls._make(game, new_arcs, new_sites[new_sites >= 0], red)

    @classmethod
    def _make(cls, game: AmbushGame, arcs: np.ndarray, sites: np.ndarray,
              red: np.ndarray) -> WarmStart:
        red = feasible_red(game, red)
        sites = np.union1d(sites, np.flatnonzero(red > SUPPORT_TOLERANCE)).astype(np.int64)
        return cls(arcs=np.unique(arcs).astype(np.int64), sites=sites, red=red,
                   num_arcs=game.num_arcs, num_sites=game.num_sites)


def _support(game: AmbushGame, result: GameResult) -> tuple[np.ndarray, np.ndarray]:
    """Arcs with flow; sites that are ambushed or among the :data:`LOADED_SITES` most loaded."""
    if result.flow.shape != (game.num_arcs,) or result.red.shape != (game.num_sites,):
        raise InvalidGameError('the previous result does not belong to the previous game '
                               f'({result.flow.size} arcs / {result.red.size} sites in the result, '
                               f'{game.num_arcs} / {game.num_sites} in the game)')
    arcs = np.flatnonzero(result.flow > SUPPORT_TOLERANCE)
    loads = game.loads(result.flow)
    loaded = np.lexsort((np.arange(loads.size), -loads))[:max(LOADED_SITES, game.num_ambushes)]
    loaded = loaded[loads[loaded] > SUPPORT_TOLERANCE]
    return arcs, np.union1d(loaded, np.flatnonzero(result.red > SUPPORT_TOLERANCE))


def _match(old_xy: np.ndarray | None, new_xy: np.ndarray | None, old_count: int,
           new_count: int, what: str, radius: float) -> np.ndarray:
    """For each old point, the index of the new one it maps to (-1: none within ``radius``)."""
    if old_xy is not None and new_xy is not None:
        old_xy, new_xy = np.asarray(old_xy, dtype=float), np.asarray(new_xy, dtype=float)
        mapping = np.full(old_count, -1, dtype=np.int64)
        placed = np.flatnonzero(np.all(np.isfinite(new_xy), axis=1))
        asked = np.flatnonzero(np.all(np.isfinite(old_xy), axis=1))
        if placed.size and asked.size:
            distance, index = cKDTree(new_xy[placed]).query(old_xy[asked],
                                                            distance_upper_bound=radius)
            found = np.isfinite(distance)
            mapping[asked[found]] = placed[index[found]]
        return mapping
    if old_count == new_count:
        return np.arange(new_count, dtype=np.int64)
    raise InvalidGameError(f'cannot map a warm start between games with {old_count} and '
                           f'{new_count} {what}s and no {what}_xy coordinates on both')


def _arcs_between(game: AmbushGame, tails: np.ndarray, heads: np.ndarray) -> np.ndarray:
    """Arcs of ``game`` joining ``tails[i] -> heads[i]`` where one exists (pairs with -1 dropped)."""
    ok = (tails >= 0) & (heads >= 0)
    keys = game.tails * game.num_vertices + game.heads
    order = np.argsort(keys, kind='stable')
    wanted = tails[ok] * game.num_vertices + heads[ok]
    position = np.minimum(np.searchsorted(keys[order], wanted), max(keys.size - 1, 0))
    found = keys[order][position] == wanted if keys.size else np.zeros(wanted.size, dtype=bool)
    return order[position[found]]


def _arc_scale(game: AmbushGame) -> float:
    if game.vertex_xy is None or game.num_arcs == 0:
        return 0.0
    xy = np.asarray(game.vertex_xy, dtype=float)
    lengths = np.linalg.norm(xy[game.heads] - xy[game.tails], axis=1)
    lengths = lengths[np.isfinite(lengths)]
    return MATCH_FRACTION * float(np.median(lengths)) if lengths.size else 0.0


def _site_scale(game: AmbushGame) -> float:
    if game.site_xy is None or game.num_sites < 2:
        return 0.0
    xy = np.asarray(game.site_xy, dtype=float)
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if xy.shape[0] < 2:
        return 0.0
    distance, _ = cKDTree(xy).query(xy, k=2)
    return MATCH_FRACTION * float(np.median(distance[:, 1]))
