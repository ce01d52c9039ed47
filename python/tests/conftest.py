# SPDX-License-Identifier: MIT
import os
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("FLING_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("FLING_CLI", str(SOURCE / "build" / "fling"))


@pytest.fixture
def scenes() -> Path:
    return SOURCE / "scenes"


@pytest.fixture
def cli() -> str:
    return CLI
