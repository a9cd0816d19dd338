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
