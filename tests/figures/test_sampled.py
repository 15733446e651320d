"""The sampled game's study figures: the variant comparison (value and exposure vs density)."""
from __future__ import annotations

from ambush_planner.figures.sampled import save_variant_figure


def rows(ratio: float, attained: float) -> list[dict]:
    out = []
    for builder, densities in (('grid', (1, 2, 4)), ('rrg', (250, 500))):
        for d in densities:
            for e in range(3):
                out.append({'part': 'random', 'environment': e, 'builder': builder,
                            'density': d, 'num_vertices': 100, 'l_R': 4, 'ratio': ratio,
                            'guaranteed_ratio': 2.0, 'attained_value': attained / 4,
                            'build_seconds': 0.1, 'solve_seconds': 0.1})
    return out


def test_variant_figure_is_written(tmp_path):
    path = save_variant_figure({'lattice': rows(1.33, 2.0), 'offsets': rows(1.0, 1.0)},
                               tmp_path / 'variants.png')
    assert path.read_bytes()[:4] == b'\x89PNG' and path.stat().st_size > 10_000
