import json
import pathlib

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

# Property tests: a CI-sized default; `pytest --hypothesis-profile=long` runs thousands.
settings.register_profile("ci", max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")

# The conventions' reference values (a copy of shared/data/golden_chain.json), kept here so no clone lacks them.
GOLDEN = pathlib.Path(__file__).resolve().parent / "data" / "golden_chain.json"


def pytest_collection_modifyitems(items):
    # Under pytest-xdist (make pytest), the tests sharing the session's smoke runs go to one worker
    # (--dist loadgroup), so that the runs are made once.
    for item in items:
        if "smoke_results" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("smoke_results"))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def golden():
    return json.loads(GOLDEN.read_text())


@pytest.fixture(scope="session")
def smoke_results(tmp_path_factory):
    """One folder with a tiny run of `zpm all`: tracking, emplacement (1 obstacle, 2 seeds), TVLQR (2 seeds, 1 swept).

    Seeds 5 and 6: the TVLQR comparison's seed 0 starts from the U-shape no ZPM curve leaves (row 30, see
    README), so with seeds 0 and 1 a loaded machine left too few ZPM-RRT paths to check (two CI runs).
    """
    from zpm.tools.cli import main

    out = tmp_path_factory.mktemp("smoke")
    assert main(["all", "--out", str(out), "--seed", "5", "--obstacles", "1", "--trials", "2", "--time-limit", "10",
                 "--attempts", "1",
                 "--iterations", "3", "--samples", "30", "--sweep-seeds", "1", "--jobs", "2"]) == 0
    return out
