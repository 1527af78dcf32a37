"""Shared fixtures: small procedural meshes in Blender's array layout."""

import numpy as np
import pytest


def grid(nx, ny, h=1.0, quads=False, dtype=np.float64):
    """(nx+1) x (ny+1) vertices in z = 0; vertex (i, j) at index j*(nx+1)+i."""
    xs, ys = np.meshgrid(np.arange(nx + 1) * h, np.arange(ny + 1) * h)
    positions = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1).astype(dtype)
    w = nx + 1
    faces = []
    for j in range(ny):
        for i in range(nx):
            a = j * w + i
            if quads:
                faces.append([a, a + 1, a + w + 1, a + w])
            else:
                faces += [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    sizes = np.array([len(f) for f in faces])
    offsets = np.concatenate(([0], np.cumsum(sizes))).astype(np.int32)
    return positions, offsets, np.concatenate(faces).astype(np.int32)


@pytest.fixture
def tri_grid():
    return grid(8, 8, 0.25)


@pytest.fixture
def quad_grid():
    return grid(6, 6, 0.5, quads=True)
