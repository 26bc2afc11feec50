"""Shared fixtures. Tests refuse the network: nothing here needs it. Helpers live in support.py."""

import os

import numpy as np
import pytest
from hypothesis import settings

os.environ.setdefault("MPLBACKEND", "Agg")

# Hypothesis runs derandomized: the examples are a function of each test alone, so a random
# example cannot fail CI once in a while. "ci" is the default and what `make test` asks for
# (--hypothesis-profile=ci); "explore" draws fresh random examples, to hunt for new failures.
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, max_examples=500)
settings.load_profile(os.environ.get("DHLAB_HYPOTHESIS_PROFILE", "ci"))


def pytest_report_header(config):
    current = settings()
    how = (
        "derandomized: examples fixed by each test's source"
        if current.derandomize
        else "random examples (seed printed on failure)"
    )
    return f"hypothesis profile: {settings.get_current_profile_name()} ({how}; database {current.database!r})"


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


# Notebooks under tests/ are fixtures (e.g. for the browser test), not nbval tests.
collect_ignore_glob = ["**/*.ipynb", "*.ipynb"]


def pytest_terminal_summary(terminalreporter):
    terminalreporter.write_line(pytest_report_header(terminalreporter.config))
