"""Mesh checks shared by the face tests: mirror images of vertices, and flipped triangles."""

import numpy as np
from scipy.spatial import cKDTree


def mirror_map(face):
    """Index of each vertex's mirror image (x -> -x) with the same slit side and pocket ring."""
    g = face.generic
    tree = cKDTree(face.vertices)
    target = face.vertices * (-1, 1, 1)
    _, cand = tree.query(target, k=6)
    out = np.empty(face.n_vertices, int)
    for i, row in enumerate(cand):
        ok = [j for j in row if g.tag[j] == g.tag[i] and g.ring[j] == g.ring[i]
              and np.allclose(face.vertices[j], target[i], atol=1e-9)]
        assert ok, f"vertex {i} has no mirror image"
        out[i] = ok[0]
    return out


def flipped_triangles(vertices, reference, faces):
    """Triangles whose normal turned by more than 90 degrees from the reference mesh's."""
    def normals(p):
        return np.cross(p[faces[:, 1]] - p[faces[:, 0]], p[faces[:, 2]] - p[faces[:, 0]])
    return int(np.sum(np.einsum("ij,ij->i", normals(vertices), normals(reference)) <= 0))
