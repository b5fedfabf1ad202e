"""Suite-wide settings.

Ordering: unit and widget tests first, then notebooks, then the browser tests (slowest, and
their Playwright event loop stays alive until the session ends).

Hypothesis profiles: ``ci`` (the default) is derandomized and keeps no example database, so
one commit gives one verdict on every machine; ``explore`` (``--hypothesis-profile=explore``)
runs fifteen times as many examples from fresh seeds, for hunting bugs. A case that
``explore`` finds is fixed and kept in its test as an ``@example``.
"""

from pathlib import Path

from hypothesis import HealthCheck, settings

CI_EXAMPLES = 100
settings.register_profile(
    "ci",
    max_examples=CI_EXAMPLES,
    derandomize=True,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "explore",
    max_examples=15 * CI_EXAMPLES,
    derandomize=False,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("ci")  # --hypothesis-profile=NAME selects another

BROWSER_DIR = Path(__file__).resolve().parent / "browser"


def _rank(item) -> int:
    path = Path(str(item.fspath)).resolve()
    if BROWSER_DIR in path.parents:
        return 2
    if path.suffix == ".ipynb":
        return 1
    return 0


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=_rank)  # stable: keeps the file order within each group
