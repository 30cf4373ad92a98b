"""Behaviour pinned: every config/ scenario through `simulate` and `record` (51.2 kHz, 2 MHz)
matches the committed reference in tests/golden/data.

Tolerance (tests/golden/golden.py, compare_arrays): float channels within 1e-11 of their
peak plus, for accelerations, F_r / m_s (an acceleration is the difference of forces of the
size of the static load, whose rounding sets a last-bit difference); one float32 unit in
the last place for float32 payloads; counts and stamps exact; N_LZ exact but within one
sample of a change. Any change of the model's behaviour is far above that (halving dt moves
the outputs by 3e-6); a last-bit difference of another CPU's math library is below it.
Regenerate after an intended change with
`.venv/bin/python tests/golden/golden.py write tests/golden/data` and say why in the commit.
"""

from pathlib import Path

from . import golden

DATA = Path(__file__).parent / "data"


def test_every_scenario_matches_the_reference(tmp_path):
    golden.write(tmp_path, "short")
    problems = golden.compare(DATA, tmp_path, exact=False)
    assert not problems, "\n".join(problems[:20])
