import pytest

from evvt_mj.params.presets import paper


@pytest.fixture(scope="session")
def paper_params():
    return paper()


# Hypothesis: the same examples on every run and machine (the suite is deterministic);
# no per-example deadline (a loaded 2-core machine is not a failure).
from hypothesis import settings  # noqa: E402

settings.register_profile("evvt", derandomize=True, deadline=None, print_blob=True)
settings.load_profile("evvt")
