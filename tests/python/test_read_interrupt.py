# SPDX-License-Identifier: MIT
# Ctrl+C stops a long read: a series whose last file is broken is read until Ctrl+C comes;
# KeyboardInterrupt (not the broken file's volsig.Error) shows that the read stopped before
# its end, and the module reads normally afterwards.
import _thread
import threading

import numpy as np
import pytest

import volsig


def test_ctrl_c_stops_reading_a_series(tmp_path):
    steps = 400
    volume = np.random.default_rng(5).random((48, 48, 48), dtype=np.float32)
    one = volsig.Dataset.from_numpy(volume)
    for i in range(steps - 1):
        volsig.write(one, tmp_path / f"step_{i:03d}.nrrd", compress=False)
    (tmp_path / f"step_{steps - 1:03d}.nrrd").write_text(
        "NRRD0004\ntype: float\ndimension: 3\nsizes: 48 48 48\nencoding: raw\n\n")
    pattern = str(tmp_path / "step_%03d.nrrd")

    # Reading 400 steps of 48³ takes about a second here; Ctrl+C comes after 0.1 s.
    timer = threading.Timer(0.1, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            volsig.read(pattern)
    finally:
        timer.cancel()
    # Not interrupted, the same read reaches the broken step.
    with pytest.raises(volsig.Error) as e:
        volsig.read(pattern)
    assert f"step_{steps - 1:03d}.nrrd" in str(e.value)
    back = volsig.read(tmp_path / "step_000.nrrd")
    np.testing.assert_array_equal(back.values(), volume)
