"""Suite-wide settings.

Ordering: unit and widget tests first, then notebooks, then the browser tests (slowest, and
their Playwright event loop stays alive until the session ends).

The run writes nothing into the repository: the files of the working tree (caches and
``.venv`` aside) are the same at the end as at the start, or the run fails and names them.

Hypothesis profiles: ``ci`` (the default) is derandomized and keeps no example database, so
one commit gives one verdict on every machine; ``explore`` (``--hypothesis-profile=explore``)
runs fifteen times as many examples from fresh seeds, for hunting bugs. A case that
``explore`` finds is fixed and kept in its test as an ``@example``.
"""

import os
from pathlib import Path

import pytest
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


# -- the suite writes nothing into the repository ------------------------------------------------
REPO = Path(__file__).resolve().parents[1]
_NOT_WATCHED = {".git", ".venv", "build", "dist", "__pycache__", ".hypothesis", ".pytest_cache",
                ".ruff_cache", ".mypy_cache",
                ".ipynb_checkpoints"}


def _repository_files() -> dict[str, tuple[int, int]]:
    """Size and modification time of every file of the working tree (caches and .venv aside)."""
    found = {}
    for folder, subfolders, files in os.walk(REPO):
        subfolders[:] = [d for d in subfolders
                         if d not in _NOT_WATCHED and not d.endswith(".egg-info")]
        for name in files:
            path = Path(folder, name)
            stat = path.stat()
            found[str(path.relative_to(REPO))] = (stat.st_size, stat.st_mtime_ns)
    return found


def pytest_sessionstart(session):
    session.config._repository_files = _repository_files()


def pytest_sessionfinish(session, exitstatus):
    before = getattr(session.config, "_repository_files", None)
    if before is None:
        return
    after = _repository_files()
    changed = sorted(name for name in before.keys() | after.keys()
                     if before.get(name) != after.get(name))
    if changed:
        reporter = session.config.pluginmanager.get_plugin("terminalreporter")
        if reporter is not None:
            reporter.write_line("The test run wrote into the repository (tests must write "
                                "only into temporary folders): " + ", ".join(changed[:20]),
                                red=True)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
