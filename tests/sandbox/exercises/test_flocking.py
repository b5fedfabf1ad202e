"""The flocking checkers accept correct answers and explain wrong ones."""

import numpy as np

from sandbox.exercises.flocking import check_allocation, check_separation


def separate(p, v, rs, speed):
    d = p[:, None, :] - p[None, :, :]          # from mate j to boid i
    r = np.linalg.norm(d, axis=-1)
    np.fill_diagonal(r, np.inf)
    w = np.clip(1 - r / rs, 0, None) / r
    return v + speed * np.einsum("ij,ijk->ik", w, d)


def allocate(requests, budget):
    out = np.zeros(requests.shape[1:])
    left = np.full(requests.shape[1], float(budget))
    for a in requests:
        m = np.linalg.norm(a, axis=1)
        f = np.where(m > 0, np.clip(np.divide(left, m, out=np.ones_like(m), where=m > 0), 0, 1),
                     0.0)
        out += f[:, None] * a
        left = np.maximum(left - m, 0)
    return out


def test_correct_separation_passes_and_mistakes_get_hints():
    assert check_separation(separate).passed
    result = check_separation(lambda p, v, rs, s: 2 * v - separate(p, v, rs, s))
    assert not result.passed and "wrong way" in result.message
    result = check_separation(lambda p, v, rs, s: separate(p, v, rs, s) - v)
    assert not result.passed and "only the push" in result.message
    assert "shape" in check_separation(lambda p, v, rs, s: np.zeros(3)).message
    assert "ZeroDivisionError" in check_separation(lambda *a: 1 / 0).message


def test_correct_allocation_passes_and_averaging_is_named():
    assert check_allocation(allocate).passed
    result = check_allocation(lambda r, b: r.mean(axis=0))
    assert not result.passed and "plain averaging" in result.message
    result = check_allocation(lambda r, b: r.sum(axis=0))  # no budget at all
    assert not result.passed and "over the budget" in result.message
    assert "shape" in check_allocation(lambda r, b: np.zeros(7)).message
