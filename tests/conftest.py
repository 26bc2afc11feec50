"""Shared fixtures. Tests refuse the network: nothing here needs it. Helpers live in support.py."""

import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


# Notebooks under tests/ are fixtures (e.g. for the browser test), not nbval tests.
collect_ignore_glob = ["**/*.ipynb", "*.ipynb"]
