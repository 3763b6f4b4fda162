"""Tests name the bundled rotor files relative to the repository root
(``verification/cases/...``); run them from there whatever the caller's folder."""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True, scope="session")
def _at_repository_root():
    before = os.getcwd()
    os.chdir(ROOT)
    yield
    os.chdir(before)
