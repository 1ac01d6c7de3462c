import pytest

from evvt_mj.presets import paper


@pytest.fixture(scope="session")
def paper_params():
    return paper()
