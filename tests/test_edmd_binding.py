"""The C boundary: the binding refuses a core of another ABI, takes wall codes and error
messages from the core itself, and checks array lengths before they reach C."""

import numpy as np
import pytest

from edmd import EDMDError, Simulation, _core


class _FakeCore:
    def __init__(self, version=_core.ABI_VERSION, stats=None, fields=None):
        import ctypes

        self.v = version
        self.s = ctypes.sizeof(_core.Stats) if stats is None else stats
        self.f = len(_core.BIN_FIELDS) if fields is None else fields

    def edmd_abi_version(self):
        return self.v

    def edmd_stats_size(self):
        return self.s

    def edmd_acc_fields(self):
        return self.f


def test_the_real_core_matches_its_binding():
    _core.check_abi()  # raises on a mismatch
    assert _core.lib.edmd_abi_version() == _core.ABI_VERSION


@pytest.mark.parametrize("kw, what", [({"version": 1}, "ABI version 1"),
                                      ({"stats": 72}, "sizeof(edmd_stats_t) 72"),
                                      ({"fields": 5}, "accumulator fields 5")])
def test_a_mismatched_core_is_refused(kw, what):
    with pytest.raises(ImportError, match=r"does not match its binding.*" + what.replace(
            "(", r"\(").replace(")", r"\)")):
        _core.check_abi(_FakeCore(**kw))


def test_wall_codes_and_messages_come_from_the_core():
    assert _core.WALLS == {"rough": 0, "bounce-back": 1, "periodic": 2}
    assert _core.lib.edmd_wall_model(b"flat") == -1
    assert "overlapping" in _core.ERRORS[-3]
    assert _core.lib.edmd_error_message(12345) == b"unknown error"


def test_array_lengths_are_checked():
    s = Simulation.random(50, 12.0, 12.0, 0.9, 1.0, "rough", 1e-4, seed=1)
    with pytest.raises(EDMDError, match="must be 50 numbers"):
        s.set_last_collision_times(np.zeros(49))
    s.set_last_collision_times(np.zeros(50))
    assert s.min_gap() > -1e-9


def test_the_timer_build_times_every_event_once(tmp_path):
    """benchmarks/edmd_event_times.py's build: its counts per kind are the engine's own."""
    import importlib.util
    import shutil
    from pathlib import Path

    if shutil.which("gcc") is None:
        pytest.skip("no gcc")
    bench = Path(__file__).resolve().parents[1] / "benchmarks"
    spec = importlib.util.spec_from_file_location("edmd_event_times",
                                                  bench / "edmd_event_times.py")
    et = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(et)
    from edmd.bench import _channel
    from edmd.sim import save_checkpoint

    sim = _channel(400, 0.5, 1.25, 0.9, "rough", 1e-4, 2)
    save_checkpoint(sim, tmp_path / "start.h5")
    core = et.Core(str(et.build_timed(tmp_path)), et.load_state(tmp_path / "start.h5"), 1.0)
    core.chunk(20_000)
    ticks, counts = et.timers(core)
    k = dict(zip(et.KINDS, counts, strict=True))
    core.lib.edmd_get_stats(core.h, core.buf)
    events, stale, pairs, walls, crossings = core.buf[:5]  # edmd_stats_t order
    # every event is popped once and then timed as exactly one kind; the frame's rebuilds are
    # not events
    assert k["pop"] == events
    assert k["pair"] + k["stale"] + k["cell_crossing"] + k["wall"] + k["other"] == events
    assert k["stale"] == stale and k["cell_crossing"] == crossings
    # a pair event whose disks separate (round-off) is not a collision: at most a few
    assert pairs <= k["pair"] <= pairs * 1.001 + 2
    assert k["wall"] >= walls and k["reframe"] >= 1  # frames every time unit, run > 1
    assert np.all(ticks >= 0) and ticks[:4].sum() > 0
