import pytest

from evvt_mj.params import paper


@pytest.fixture(scope="session")
def paper_params():
    return paper()
