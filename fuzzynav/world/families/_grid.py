"""Grid pieces for mazes and floor plans: a random spanning tree, walls between cells."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix  # type: ignore[import-untyped]
from scipy.sparse.csgraph import minimum_spanning_tree  # type: ignore[import-untyped]

__all__ = ["grid_edges", "random_tree"]


def grid_edges(nx: int, ny: int) -> list[tuple[int, int]]:
    """Neighbouring cell pairs (a, b), cells numbered i + nx * j, a < b."""
    edges = []
    for j in range(ny):
        for i in range(nx):
            a = i + nx * j
            if i + 1 < nx:
                edges.append((a, a + 1))
            if j + 1 < ny:
                edges.append((a, a + nx))
    return edges


def random_tree(rng: np.random.Generator, n_cells: int,
                edges: list[tuple[int, int]]) -> set[tuple[int, int]]:
    """A random spanning tree of the cells (randomised Kruskal: the minimum spanning tree
    under weights drawn uniformly, by scipy), as the set of its edges."""
    weights = rng.uniform(1.0, 2.0, size=len(edges))  # > 0: scipy drops zero weights
    a = np.array([e[0] for e in edges])
    b = np.array([e[1] for e in edges])
    tree = minimum_spanning_tree(coo_matrix((weights, (a, b)), shape=(n_cells, n_cells)))
    rows, cols = tree.nonzero()
    return {(int(min(p, q)), int(max(p, q))) for p, q in zip(rows, cols, strict=True)}
