"""The shipped model gives the same motions for the same prompts and seeds as recorded
(``tests/golden.py``): a refactor of the generation path must not change what it generates."""

import numpy as np
import pytest
from golden import CASES, GOLDEN, generate_cases


@pytest.mark.slow
def test_the_shipped_model_gives_the_recorded_motions_for_the_recorded_seeds():
    recorded = np.load(GOLDEN)
    assert sorted(recorded.files) == sorted(f"case_{i}" for i in range(len(CASES)))
    for key, positions in generate_cases().items():
        text = CASES[int(key.split("_")[1])][0]
        assert positions.shape == recorded[key].shape, text
        np.testing.assert_allclose(positions, recorded[key], atol=1e-5, err_msg=text)
