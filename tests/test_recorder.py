"""Recording: frames follow simulated time through any stepping, and the GIF lands whole."""

from __future__ import annotations

import imageio.v3 as iio

from cip_tamp.world import World
from cip_tamp.world.recorder import Recorder


def test_recorder_samples_sim_time_and_writes_gif(tmp_path):
    with World.from_domain("kitchen", seed=0) as world:
        recorder = Recorder(world, fps=10)
        with recorder:
            for _ in range(48):  # 0.2 s at 240 Hz, one physics step per call as the controllers do
                world.step_physics(1)
        world.step_physics(24)  # detached: no more frames
        assert len(recorder.frames) == 3  # at t = 0, 0.1 and 0.2 s
        out = recorder.save(tmp_path / "run.gif")
    frames = iio.imread(out, index=None)
    assert frames.shape[0] == 3 and frames.shape[-1] in (3, 4)
    assert [p.name for p in tmp_path.iterdir()] == ["run.gif"]
