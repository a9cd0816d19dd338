"""`plugflow plan`: the collision count it predicts from the hydro against the engine itself,
its JSON keys (public interface) and the refusal of a sweep over the CPU budget."""

import json
import math

import numpy as np
import pytest

from analysis.plan import collision_rate, collisions_by, edmd_cost_factor, event_rates


def test_enskog_collision_frequency_against_the_engine():
    # elastic periodic box at area fraction 0.3: the measured pair collisions per unit time
    # against (L/2) int n omega dy with omega = 2 sqrt(pi) n chi sqrt(T). Measured agreement
    # 0.5 % at 0.1-0.3 with 2000 disks; 3 % allows for the Henderson chi's error (~1 % here)
    # and the noise of 10 time units of 1000 disks (~1 %)
    import numpy as np

    from edmd import Simulation

    N, nu = 1000, 0.3
    L = math.sqrt(N * math.pi / 4 / nu)
    s = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=2)
    s.run(duration=5.0)
    s.reset_stats()
    t0 = s.report_time
    s.run(duration=10.0)
    rate = s.stats()["pair_collisions"] / (s.report_time - t0)
    T = s.kinetic_energy() / N
    y = np.linspace(-L / 2, L / 2, 11)
    hyd = {"y": y, "n": np.full_like(y, N / L**2), "T": np.full_like(y, T)}
    assert collision_rate(hyd, L) == pytest.approx(rate, rel=0.03)


def test_cell_crossings_and_wall_collisions_against_the_engine():
    # Rice's formula for the crossings of the cell lines (density at the line times the mean
    # |velocity| across it) and the wall theorem's contact density for the wall collisions,
    # against the engine's own counters. (1) An elastic periodic box at area fraction 0.3,
    # its disks at rest on average: crossings = N (E|v_x| / c_x + E|v_y| / c_y); 3 % for the
    # noise of 10 time units of 1000 disks (~1 %) and the box's median velocity, which the
    # moving cells follow (the formula takes it as the mean, 0). (2) The same disks between
    # flat bounce-back walls without gravity, over 50 time units: collisions with the two
    # walls per unit time against 2 L n (1 + 2 nu chi) sqrt(T / 2 pi); 8 %: ~1700 wall hits
    # (2.4 % noise, so 3 sigma 7 %) and the bulk density a little below N / area, which the
    # uniform n ignores. Without the contact factor (1 + 2 nu chi = 1.9) it is 47 % low
    import numpy as np

    from edmd import Simulation

    N, nu = 1000, 0.3
    L = math.sqrt(N * math.pi / 4 / nu)
    for walls, key in (("periodic", "cross"), ("bounce-back", "wall")):
        s = Simulation.random(N, L, L, 1.0, 0.0, walls, 0.0, seed=3)
        s.run(duration=5.0)
        s.reset_stats()
        t0 = s.report_time
        s.run(duration=10.0 if key == "cross" else 50.0)
        st = s.stats()
        measured = (st["cell_crossings"] if key == "cross" else st["wall_collisions"])
        measured /= s.report_time - t0
        T = s.kinetic_energy() / N
        H = L  # a square box; between the walls the centres reach -+(H - 1) / 2
        y = np.linspace(-H / 2, H / 2, 11)
        area = L * (H - 1.0) if walls == "bounce-back" else L * H
        hyd = {"y": y, "n": np.full_like(y, N / area), "u": np.zeros_like(y),
               "T": np.full_like(y, T)}
        ev = event_rates(hyd, L, H)
        assert ev[key] == pytest.approx(measured, rel=0.03 if key == "cross" else 0.08), walls


def test_edmd_cost_per_collision_and_transient():
    # the reference state costs one reference collision each; a state with more crossings,
    # wall hits or neighbours per collision costs more, by their weights
    from analysis.plan import EDMD_EVENT_WEIGHTS, EDMD_REF_EVENTS

    ref = {"pair": 1e6, "cross": EDMD_REF_EVENTS["cross"] * 1e6,
           "wall": EDMD_REF_EVENTS["wall"] * 1e6, "neighbours": EDMD_REF_EVENTS["neighbours"]}
    assert edmd_cost_factor(ref, "rough") == pytest.approx(1.0, rel=1e-12)
    more = dict(ref, cross=ref["cross"] + 1e6)
    base = 1.0 + EDMD_EVENT_WEIGHTS["cross"] * ref["cross"] / 1e6 + (
        EDMD_EVENT_WEIGHTS["rough"] * ref["wall"] / 1e6)
    assert edmd_cost_factor(more, "rough") == pytest.approx(
        1.0 + EDMD_EVENT_WEIGHTS["cross"] / base, rel=1e-12)
    assert edmd_cost_factor(dict(ref, neighbours=2.0), "rough") < 1.0
    # from a random start the run makes the steady rate's collisions less a deficit that
    # tends to the relaxation time tau; short runs make about rate t^2 / (2 tau); a hydro
    # start makes the steady rate's from the first
    from analysis.plan import TRANSIENT_TAU

    tau = TRANSIENT_TAU * 100.0
    assert collisions_by(10.0, 1e5, 100.0) == pytest.approx(10.0 * (1e5 - tau), rel=1e-9)
    assert collisions_by(10.0, 1e-3 * tau, 100.0) == pytest.approx(
        10.0 * (1e-3 * tau) ** 2 / (2 * tau), rel=1e-3)
    assert collisions_by(10.0, 50.0, 100.0, start="hydro") == 500.0


def test_plan_counts_the_tc_guards_chatter():
    # below r = 0.95 the run's collisions are the count's hydro state's times the TC guard's
    # chatter (analysis.plan.EDMD_CHATTER, measured in the channel of H = 36.5 d: 2.33 at
    # r = 0.8, tc = 1e-6 against 1.01 at 1e-3): the predicted collisions follow the table's
    # ratio exactly (the same hydro state, and the chatter adds pair collisions only); the
    # estimate has a note only outside the table (r < 0.8, tc < 1e-6, a plug narrower or
    # deeper than the table's channels' at that r; below r = 0.95)
    from analysis.plan import EDMD_CHATTER, plan

    def edmd(r, tc, N=1155, f=0.6):
        return plan({"scenes": [{"r": r, "f": f, "N": N, "L_over_H": 1.25}],
                     "walls": "rough", "engines": {"hydro": True, "edmd": True, "lammps": False},
                     "edmd": {"tc": tc}})["scenes"][0]["edmd"]

    fine, coarse = edmd(0.8, 1e-6), edmd(0.8, 1e-3)
    assert fine["collisions"] / coarse["collisions"] == pytest.approx(
        EDMD_CHATTER[0][0][0] / EDMD_CHATTER[0][0][3], rel=1e-9)
    assert fine["cpu_seconds"] > 2.0 * coarse["cpu_seconds"]
    ev_f, ev_c = fine["events_per_collision"], coarse["events_per_collision"]
    assert ev_f["cell_crossing"] == pytest.approx(
        ev_c["cell_crossing"] * EDMD_CHATTER[0][0][3] / EDMD_CHATTER[0][0][0], rel=1e-9)
    assert "note" not in fine and "note" not in edmd(0.85, 1e-4)
    assert "lower bound" in edmd(0.75, 1e-4)["note"]
    assert "lower bound" in edmd(0.8, 1e-7)["note"]
    deep = edmd(0.85, 1e-4, N=11500)["note"]
    assert "deeper than the table's" in deep and "lower bound" in deep
    assert "narrower than the table's" in edmd(0.85, 1e-4, f=0.5)["note"]
    assert "no plug" in edmd(0.9, 1e-4, f=0.3)["note"]
    # a narrow plug at tc = 1e-3 leaves the edge value close, and r < 0.8 still says lower
    mixed = edmd(0.75, 1e-3, f=0.3)["note"]
    assert "narrower than the table's" in mixed and "lower bound" in mixed
    # the depth is the plug's, not the channel's: at the same H (49.9 d) the plug of f = 0.5
    # (16 d) is narrower than f = 0.6's (22 d), and each estimate takes its own plug's factor;
    # at tc = 1e-6, where the table grows with depth at r = 0.8 (2.33, 3.22, 5.85, 11.9), the
    # narrower plug chatters less
    from analysis.plan import chatter_depth, chatter_factor, count_state
    from plugflow.scene import Scene

    depths = []
    for N, f in ((1800, 0.5), (2160, 0.6)):
        w = count_state(Scene(0.8, f, N, 1.25, walls="rough"), "auto")["plug_width"]
        assert edmd(0.8, 1e-5, N=N, f=f)["tc_chatter"] == pytest.approx(
            chatter_factor(0.8, 1e-5, w), rel=1e-12)
        depths.append(chatter_depth(0.8, w))
    assert depths[0] < depths[1] - 0.5
    assert edmd(0.8, 1e-6, N=1800, f=0.5)["tc_chatter"] < edmd(0.8, 1e-6, N=2160)["tc_chatter"]
    assert "note" not in edmd(0.96, 1e-7)  # no chatter at r >= 0.95, whatever tc
    for row in (fine, coarse):  # the events the cost counts, the hydro state's
        assert row["events_per_collision"]["cell_crossing"] > 0
        assert 0 < row["events_per_collision"]["wall"] < 0.1


def test_chatter_table_is_its_seeds_mean_and_its_band_holds_them():
    # each entry of EDMD_CHATTER with more than one seed is their mean (to the table's 4
    # figures), and the band of EDMD_CHATTER_SCATTER about it holds every seed (it is their
    # envelope: a table or band changed without the seeds fails here); the band is never
    # narrower than +- a, and wider where the chatter is larger
    from analysis.plan import (
        EDMD_CHATTER,
        EDMD_CHATTER_N,
        EDMD_CHATTER_R,
        EDMD_CHATTER_SCATTER,
        EDMD_CHATTER_SEEDS,
        EDMD_CHATTER_TC,
        chatter_band,
    )

    assert len(EDMD_CHATTER_SEEDS) >= 10
    for (N, r, tc), seeds in EDMD_CHATTER_SEEDS.items():
        k = EDMD_CHATTER[EDMD_CHATTER_N.index(N)][EDMD_CHATTER_R.index(r)][
            EDMD_CHATTER_TC.index(tc)]
        assert len(seeds) >= 2
        assert k == pytest.approx(sum(seeds) / len(seeds), rel=5e-4)
        lo, hi = chatter_band(k)
        assert all(lo * (1 - 1e-3) <= x <= hi * (1 + 1e-3) for x in seeds), (N, r, tc)
    a = EDMD_CHATTER_SCATTER[0]
    assert chatter_band(1.0) == pytest.approx((math.exp(-a), math.exp(a)), rel=1e-12)
    lo, hi = chatter_band(11.93)
    assert hi / lo > 2.4  # the seeds of r = 0.8, tc = 1e-6, H = 73 d: 16.95 / 6.91 = 2.45


def test_plan_gives_the_cost_models_measured_range():
    # every EDMD estimate carries its 95 % range, the estimate times exp(-+ 2 sigma) with
    # sigma = hypot(s0, s ln K) (analysis.plan.EDMD_COST_SCATTER, fitted to the calibrated
    # runs by benchmarks/plan_check.py --fit): +- 2 s0 where nothing chatters (r >= 0.95),
    # wider for the deep strongly inelastic crystal at tc = 1e-6 (K ~ 12, its seeds 2.45 times
    # apart) than for the narrow one at tc = 1e-4 (K ~ 1.4), and wide enough there to hold
    # both of its seeds' chatter about the table's mean. Below r = 0.95 the estimate also
    # carries the chatter's own band (the seeds' envelope), inside the cost's range in ratio:
    # the seeds of one scene scatter less than the runs of different scenes
    from analysis.cli import _plan_band
    from analysis.plan import (
        EDMD_CHATTER_SEEDS,
        EDMD_COST_SCATTER,
        EDMD_COST_Z,
        chatter_band,
        plan,
    )

    def edmd(r, tc, N):
        return plan({"scenes": [{"r": r, "f": 0.6, "N": N, "L_over_H": 1.25}],
                     "walls": "rough", "engines": {"hydro": True, "edmd": True, "lammps": False},
                     "edmd": {"tc": tc}})["scenes"][0]["edmd"]

    s0, s = EDMD_COST_SCATTER
    assert 0.05 < s0 < 0.3 and 0.05 < s < 0.5  # the measured fit (0.134, 0.211), not a guess
    deep, narrow, elastic = edmd(0.8, 1e-6, 4620), edmd(0.85, 1e-4, 1155), edmd(0.96, 1e-6, 1155)
    for e in (deep, narrow, elastic):
        lo, hi = e["cpu_seconds_range"]
        half = 0.5 * math.log(hi / lo)
        sigma = math.hypot(s0, s * math.log(e["tc_chatter"]))
        assert half == pytest.approx(EDMD_COST_Z * sigma, rel=1e-9)
        assert math.log(e["cpu_seconds"] / lo) == pytest.approx(half, rel=1e-9)
        assert "(95 % range" in _plan_band(e)
    assert 0.5 * math.log(elastic["cpu_seconds_range"][1] / elastic["cpu_seconds_range"][0]) \
        == pytest.approx(EDMD_COST_Z * s0, rel=1e-9)
    assert "tc_chatter_range" not in elastic
    for e in (deep, narrow):
        klo, khi = e["tc_chatter_range"]
        assert (klo, khi) == pytest.approx(chatter_band(e["tc_chatter"]), rel=1e-12)
        assert khi / klo < e["cpu_seconds_range"][1] / e["cpu_seconds_range"][0]
    width = [math.log(e["cpu_seconds_range"][1] / e["cpu_seconds_range"][0])
             for e in (deep, narrow, elastic)]
    assert width[0] > 2.0 * width[1] > 2.0 * width[2]
    b = math.exp(EDMD_COST_Z * math.hypot(s0, s * math.log(deep["tc_chatter"])))
    assert deep["tc_chatter"] == pytest.approx(11.93, rel=0.02)  # the table's own channel
    assert all(deep["tc_chatter"] * b > x > deep["tc_chatter"] / b
               for x in EDMD_CHATTER_SEEDS[(4620, 0.8, 1e-6)])


def test_bounce_back_plugs_lean_above_the_rough_table():
    # the lean and the scatter of the bounce-back plugs are the mean and the deviation (less
    # the rough seeds' 0.09 in quadrature) of the plugs measured (EDMD_BOUNCE_BACK_PLUGS, to
    # the constants' 3 figures: a constant changed without its data fails), and the lean is
    # there in the data (its mean over 2 standard errors); the plan's factor between
    # bounce-back walls is the rough table's at the bounce-back state's own plug times
    # exp(lean) at r <= 0.85, tapered to none at r = 0.9, and none between rough walls; the
    # range's half width is 2 sqrt(s0^2 + (s ln K)^2 + b^2) with that K
    from analysis.plan import (
        EDMD_BOUNCE_BACK_LEAN,
        EDMD_BOUNCE_BACK_PLUGS,
        EDMD_BOUNCE_BACK_SCATTER,
        EDMD_COST_SCATTER,
        EDMD_COST_Z,
        bounce_back_lean,
        chatter_factor,
        count_state,
        plan,
    )
    from plugflow.scene import Scene

    x = np.log([k for _, r, k in EDMD_BOUNCE_BACK_PLUGS if r <= EDMD_BOUNCE_BACK_SCATTER[1]])
    assert len(x) == len(EDMD_BOUNCE_BACK_PLUGS) >= 20
    assert EDMD_BOUNCE_BACK_LEAN == pytest.approx(x.mean(), abs=5e-4)
    sd = x.std(ddof=1)
    assert EDMD_BOUNCE_BACK_SCATTER[0] == pytest.approx(math.sqrt(sd ** 2 - 0.09 ** 2), abs=5e-4)
    assert x.mean() > 2.0 * sd / math.sqrt(len(x))

    def edmd(r, walls, N=2310):
        return plan({"scenes": [{"r": r, "f": 0.6, "N": N, "L_over_H": 1.25}],
                     "walls": walls, "engines": {"hydro": True, "edmd": True, "lammps": False},
                     "edmd": {"tc": 1e-4, "t_end": 600.0}})["scenes"][0]["edmd"]

    s0, s = EDMD_COST_SCATTER
    for r, lean in ((0.8, math.exp(EDMD_BOUNCE_BACK_LEAN)),
                    (0.875, math.exp(0.5 * EDMD_BOUNCE_BACK_LEAN)), (0.9, 1.0)):
        assert bounce_back_lean(r, "bounce-back") == pytest.approx(lean, rel=1e-12)
        assert bounce_back_lean(r, "rough") == 1.0
        w = count_state(Scene(r, 0.6, 2310, 1.25, walls="bounce-back"), "auto")["plug_width"]
        e = edmd(r, "bounce-back")
        k = chatter_factor(r, 1e-4, w, 600.0) * lean
        assert e["tc_chatter"] == pytest.approx(k, rel=1e-9)
        b = EDMD_BOUNCE_BACK_SCATTER[0] * min(max((0.9 - r) / 0.05, 0.0), 1.0)
        lo, hi = e["cpu_seconds_range"]
        assert 0.5 * math.log(hi / lo) == pytest.approx(
            EDMD_COST_Z * math.sqrt(s0 ** 2 + (s * math.log(k)) ** 2 + b ** 2), rel=1e-9)
    w = count_state(Scene(0.8, 0.6, 2310, 1.25, walls="rough"), "auto")["plug_width"]
    assert edmd(0.8, "rough")["tc_chatter"] == pytest.approx(
        chatter_factor(0.8, 1e-4, w, 600.0), rel=1e-9)


@pytest.mark.parametrize("r, low, high", [(0.8, 1.2, 3.0), (0.95, 0.9, 1.1)])
def test_the_engines_collisions_grow_as_the_tc_guard_shrinks(tmp_path, r, low, high):
    # what the chatter table stands on, in the engine itself: a strongly inelastic dense
    # channel (r = 0.8, f = 0.6, N = 700, H = 28 d) makes more pair collisions per unit time
    # at tc = 1e-6 than at 1e-3, at the same wall pressure. Measured, last half of t = 150:
    # 1.41 times at r = 0.8 (2.3 in the N = 1155 channel of the table), 1.01 at r = 0.95; the
    # pressures within 0.3 % and 1.5 %. The bounds: at r = 0.8 above 1.2, under a broken guard
    # (tc ignored) 1.00; at r = 0.95, no chatter, within 10 %; the pressure within 3 %, three
    # times the noise of these short runs
    import h5py
    import numpy as np

    from edmd.run import run_scene

    rates, ps = [], []
    for tc in (1e-3, 1e-6):
        scene = {"N": 700, "f": 0.6, "L_over_H": 1.25, "r": r, "gravity": 1.0,
                 "walls": "rough", "t_end": 150.0, "sample_interval": 5.0, "seed": 1,
                 "tc": tc}
        out = tmp_path / f"tc{tc:g}.h5"
        run_scene(scene, out, progress=False)
        with h5py.File(out, "r") as h5:
            t = h5["observables/pair_collisions/time"][()]
            c = h5["observables/pair_collisions/value"][()]
            i = len(t) // 2
            rates.append((c[-1] - c[i]) / (t[-1] - t[i]))
            ps.append(float(np.mean(h5["observables/pressure/value"][()][i + 1:])))
    assert low < rates[1] / rates[0] < high
    assert ps[1] == pytest.approx(ps[0], rel=0.03)


def test_chatter_table_interpolates_in_depth_r_and_log_tc():
    # log K trilinear in the depth coordinate (log of the plug width, 0 and 1 at the table's
    # channels' plugs at that r), r and log10 tc between the measured nodes (the factor grows
    # by orders of magnitude: 2.3 to 17 from H = 36.5 to 73 d at r = 0.8, tc = 1e-6), held at
    # the edges, 1 at r >= 0.95
    from analysis.plan import (
        EDMD_CHATTER,
        EDMD_CHATTER_PLUG,
        EDMD_CHATTER_R,
        EDMD_CHATTER_TC,
        chatter_depth,
        chatter_factor,
    )

    for k in range(len(EDMD_CHATTER_PLUG)):
        for i, r in enumerate(EDMD_CHATTER_R):
            assert chatter_depth(r, EDMD_CHATTER_PLUG[k][i]) == pytest.approx(k, abs=1e-12)
            for j, tc in enumerate(EDMD_CHATTER_TC):
                assert chatter_factor(r, tc, EDMD_CHATTER_PLUG[k][i]) == pytest.approx(
                    EDMD_CHATTER[k][i][j], rel=1e-12)
    t = EDMD_CHATTER[0]
    r_mid = 0.5 * (EDMD_CHATTER_R[0] + EDMD_CHATTER_R[1])
    w_mid = 0.5 * (EDMD_CHATTER_PLUG[0][0] + EDMD_CHATTER_PLUG[0][1])  # the plug at r_mid
    mid = chatter_factor(r_mid, math.sqrt(1e-6 * 1e-5), w_mid)
    assert mid == pytest.approx(math.prod(t[i][j] for i in (0, 1) for j in (0, 1)) ** 0.25,
                                rel=1e-12)
    W_mid = math.sqrt(EDMD_CHATTER_PLUG[0][0] * EDMD_CHATTER_PLUG[1][0])
    assert chatter_depth(0.8, W_mid) == pytest.approx(0.5, rel=1e-12)
    assert chatter_factor(0.8, 1e-4, W_mid) == pytest.approx(
        math.sqrt(EDMD_CHATTER[0][0][2] * EDMD_CHATTER[1][0][2]), rel=1e-12)
    # held: a narrower plug, or none, takes the narrow channel's value; a deeper one the wide's
    narrow = chatter_factor(0.8, 1e-6, EDMD_CHATTER_PLUG[0][0])
    assert chatter_factor(0.7, 1e-8, 5.0) == narrow == chatter_factor(0.8, 1e-6, 0.0)
    assert chatter_factor(0.8, 1.0, 500.0) == chatter_factor(0.8, 1e-3, EDMD_CHATTER_PLUG[-1][0])
    assert chatter_factor(0.97, 1e-6) == 1.0 == chatter_factor(1.0, 0.0)


def test_a_short_run_from_rest_has_made_less_of_its_chatter():
    # the chatter sets in after the flow (EDMD_CHATTER_EARLY: the table's runs' factor had
    # they ended at t = 100-400, over the factor at 600): at the nodes the factor is the
    # table's times the early one, linear in t between them, held before t = 100 and after
    # 600; the deep r = 0.8 crystal at tc = 1e-6 (H = 73 d) has made 0.61 of it by t = 150.
    # In the estimate it counts from a random start only: a run from a hydro state keeps
    # the factor at 600 whatever its length
    from analysis.plan import (
        EDMD_CHATTER,
        EDMD_CHATTER_EARLY,
        EDMD_CHATTER_PLUG,
        EDMD_CHATTER_R,
        EDMD_CHATTER_T,
        EDMD_CHATTER_TC,
        chatter_factor,
        plan,
    )

    w = EDMD_CHATTER_PLUG[3][0]
    for m, t in enumerate(EDMD_CHATTER_T[:-1]):
        for i, r in enumerate(EDMD_CHATTER_R[:-1]):
            for j, tc in enumerate(EDMD_CHATTER_TC):
                assert chatter_factor(r, tc, EDMD_CHATTER_PLUG[3][i], t) == pytest.approx(
                    EDMD_CHATTER[3][i][j] * EDMD_CHATTER_EARLY[3][i][j][m], rel=1e-12)
    deep = [chatter_factor(0.8, 1e-6, w, t) for t in (50.0, 100.0, 125.0, 150.0, 600.0, 2000.0)]
    assert deep[0] == deep[1] == pytest.approx(11.93 * 0.506, rel=1e-3)
    assert deep[2] == pytest.approx(math.sqrt(deep[1] * deep[3]), rel=1e-12)  # log-linear in t
    assert deep[3] / deep[4] == pytest.approx(0.612, rel=1e-3)
    assert deep[4] == deep[5] == pytest.approx(11.93, rel=1e-3)
    assert chatter_factor(0.96, 1e-6, w, 100.0) == 1.0

    def edmd(t_end, start):
        return plan({"scenes": [{"r": 0.8, "f": 0.6, "N": 4620, "L_over_H": 1.25}],
                     "walls": "rough", "engines": {"hydro": True, "edmd": True, "lammps": False},
                     "edmd": {"tc": 1e-6, "t_end": t_end, "start": start}}
                    )["scenes"][0]["edmd"]["tc_chatter"]

    assert edmd(150.0, "random") == pytest.approx(0.612 * edmd(600.0, "random"), rel=2e-3)
    assert edmd(150.0, "hydro") == pytest.approx(edmd(600.0, "random"), rel=1e-12)


@pytest.mark.slow
def test_chatter_tables_plug_widths_are_the_count_states():
    # EDMD_CHATTER_PLUG is the count state's plug width of the table's channels (f = 0.6,
    # L/H = 1.25, rough walls, EDMD_CHATTER_N); a change of the count's closure or walls
    # moves them, and then the depth coordinate no longer points at the runs the table holds.
    # 1e-3 relative: the solve's tolerance (PLAN_TOL) moves the width by less, and the table
    # keeps 5 digits
    from analysis.plan import EDMD_CHATTER_N, EDMD_CHATTER_PLUG, EDMD_CHATTER_R, count_state
    from plugflow.scene import Scene

    assert len(EDMD_CHATTER_N) == len(EDMD_CHATTER_PLUG)
    for k, N in enumerate(EDMD_CHATTER_N):
        for i in (EDMD_CHATTER_R.index(0.8), EDMD_CHATTER_R.index(0.9)):
            st = count_state(Scene(EDMD_CHATTER_R[i], 0.6, N, 1.25, walls="rough"), "auto")
            assert st["plug_width"] == pytest.approx(EDMD_CHATTER_PLUG[k][i], rel=1e-3)


def test_collisions_counted_with_the_crystals_measured_dissipation():
    # the count's state is `enskog` with G times exp(-0.90 nu^6) (analysis.plan.COUNT_G, the
    # EDMD's measured dissipation): in the default plug scene its plug is hotter than plain
    # `enskog`'s at nearly the same pressure, so it counts fewer collisions there (measured
    # on the MD, docs/plan.md: 0.87 of the run's against `enskog`'s 0.98 at r = 0.9, and in
    # the Fig. 1 channel 0.99 against 1.37); in a dilute one-phase scene, where the correction
    # is below 1 % (nu < 0.5), the two counts agree within 1 %
    import numpy as np

    from analysis.plan import collision_rate, count_state, hydro_state
    from plugflow.scene import Scene

    for f, lo, hi in ((0.6, 0.75, 0.97), (0.2, 0.99, 1.01)):
        sc = Scene(r=0.9, f=f, N=1155, L_over_H=1.25, walls="rough")
        ens, cnt = hydro_state(sc, "enskog", "auto"), count_state(sc, "auto")
        ratio = collision_rate(cnt, sc.L) / collision_rate(ens, sc.L)
        assert lo < ratio < hi, (f, ratio)
        if f == 0.6:  # hotter plug: the centre's temperature rises
            assert np.interp(0.0, cnt["y"], cnt["T"]) > 1.2 * np.interp(0.0, ens["y"], ens["T"])


@pytest.mark.slow
def test_plan_json_keys_and_budget(cli, tmp_path):
    from conftest import REPO

    p = cli("plan", REPO / "config.yaml", "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert set(d) >= {"scenes", "total_cpu_hours", "wall_hours"}
    assert len(d["scenes"]) == 3
    for row in d["scenes"]:
        # LAMMPS runs the rough plug scene only (no bounce-back wall; the f = 0.3 scene
        # switched off in config.yaml): the plan costs it there only
        sc = row["scene"]
        engines = (("edmd", "lammps") if sc["walls"] == "rough" and sc["f"] == 0.6
                   else ("edmd",))
        assert set(row) == {"scene", "other", *engines}
        for eng in engines:
            assert row[eng]["cpu_seconds"] > 0 and row[eng]["memory_mb"] > 0
        # the scene's other jobs: its hydro solve and linear stability at least (a plug
        # state's stability, 74 s, costs about 7 times a one-phase one's, 11 s)
        assert row["other"]["cpu_seconds"] > (14.8 + 74 if sc["f"] == 0.6 else 14.8 + 11)
    # the total is the sum of the jobs; 2 cores at most halve it
    total = (sum(r[e]["cpu_seconds"] for r in d["scenes"] for e in ("edmd", "lammps", "other")
                 if e in r) + d["sweep_jobs"]["cpu_seconds"]) / 3600
    assert d["total_cpu_hours"] == pytest.approx(total)
    assert d["wall_hours"] >= d["total_cpu_hours"] / 2 - 1e-12
    q = cli("plan", REPO / "config.yaml", "--max-cpu-hours", "0.001")
    assert q.returncode == 2 and "more than --max-cpu-hours" in q.stderr


@pytest.mark.slow
def test_plan_counts_the_plug_starts(tmp_path):
    # hysteresis.plug_from_r runs every scene twice: the plan charges the second EDMD run at
    # the cost of the first without the random start's deficit (it starts moving), its
    # profiles and comparison, and the plug's own hydro solve
    import copy

    from conftest import REPO

    from analysis.plan import count_state, hydro_state, mean_velocity, plan
    from plugflow.config import load
    from plugflow.scene import Scene

    base = load(REPO / "config.yaml")
    base["engines"] = {"hydro": True, "edmd": True, "lammps": False}
    one = plan(base)
    cfg = copy.deepcopy(base)
    cfg["hysteresis"] = {"plug_from_r": 0.85, "t_start": 100.0}
    two = plan(cfg)
    for a, b in zip(one["scenes"], two["scenes"], strict=True):
        assert "edmd_plug" not in a
        assert b["edmd_plug"]["cpu_seconds"] > a["edmd"]["cpu_seconds"] > 0
        boundary = base.get("hydro", {}).get("boundary", "auto")
        st = count_state(Scene(**a["scene"]), boundary,
                         hydro_state(Scene(**a["scene"]), "enskog", boundary))
        assert b["edmd_plug"]["collisions"] == pytest.approx(
            a["edmd"]["collisions"] * collisions_by(1.0, 600.0, 0.0)
            / collisions_by(1.0, 600.0, mean_velocity(st)), rel=1e-9)
        assert b["other"]["cpu_seconds"] > a["other"]["cpu_seconds"]
    extra = sum(b["edmd_plug"]["cpu_seconds"] for b in two["scenes"]) / 3600
    assert two["total_cpu_hours"] > one["total_cpu_hours"] + extra - 1e-12
    assert json.loads(json.dumps(two))["scenes"][0]["edmd_plug"]  # --json prints it


@pytest.mark.slow
def test_calibration_divides_the_edmd_runs_by_the_speed_found(cli):
    from conftest import REPO

    from analysis.plan import EDMD_COLUMN_SECONDS, EDMD_FRAME_SECONDS, calibrate, plan
    from plugflow.columns import COLUMN_INTERVAL  # the runs' record, which the plan counts
    from plugflow.config import load

    config = load(REPO / "config.yaml")
    one, two = plan(config), plan(config, edmd_speed=2.0)
    three = plan(config, lammps_speed=4.0)
    assert any("lammps" in a for a in one["scenes"])  # the default sweep has a LAMMPS run
    for a, b, c in zip(one["scenes"], two["scenes"], three["scenes"], strict=True):
        frames = a["edmd"]["settings"]["t_end"] / a["edmd"]["settings"]["frame_interval"]
        samples = a["edmd"]["settings"]["t_end"] / min(
            COLUMN_INTERVAL, a["edmd"]["settings"]["frame_interval"])
        # the whole run, its start-up, frames and column record too, is divided by the speed
        fixed = 1.0 + EDMD_FRAME_SECONDS * frames + EDMD_COLUMN_SECONDS * samples
        assert b["edmd"]["cpu_seconds"] == pytest.approx(a["edmd"]["cpu_seconds"] / 2,
                                                         rel=1e-12)
        assert a["edmd"]["cpu_seconds"] > fixed > 1.0
        assert c["edmd"]["cpu_seconds"] == a["edmd"]["cpu_seconds"]
        assert c["other"]["cpu_seconds"] == b["other"]["cpu_seconds"] == a["other"]["cpu_seconds"]
        if "lammps" in a:  # each engine by its own speed only
            assert b["lammps"]["cpu_seconds"] == a["lammps"]["cpu_seconds"]
            assert c["lammps"]["cpu_seconds"] == pytest.approx(a["lammps"]["cpu_seconds"] / 4,
                                                               rel=1e-12)
    for bad in ({"edmd_speed": float("nan")}, {"lammps_speed": 0.0}):
        with pytest.raises(ValueError, match="positive and finite"):
            plan(config, **bad)
    # the speed found is this machine's now: the short runs' median over the ratio and the
    # table; any machine that runs the engine at all gives a positive, finite speed, and one
    # within a factor 20 of the table's (the table is this machine's over 12-13 ... 12-19,
    # whose days differed by 4 times)
    cal = calibrate(rounds=1)
    assert 0.05 < cal["edmd_speed"] < 20 and len(cal["runs"]) == 1
    assert "lammps_speed" not in cal
    # LAMMPS likewise (its table's rate spread 4 times over the days of plan_runs.json)
    cal = calibrate(rounds=1, lammps=True, lammps_rounds=1)
    assert 0.05 < cal["lammps_speed"] < 20 and len(cal["lammps_runs"]) == 1
    p = cli("plan", REPO / "config.yaml", "--json", "--calibrate")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert set(d["calibration"]) == {"edmd_speed", "edmd_rate_now", "runs", "cpu_seconds",
                                     "lammps_speed", "lammps_rate_now", "lammps_runs"}
    assert d["edmd_speed"] == d["calibration"]["edmd_speed"]
    assert d["lammps_speed"] == d["calibration"]["lammps_speed"]
    lmp = [r["lammps"]["cpu_seconds"] for r in d["scenes"] if "lammps" in r]
    assert lmp == pytest.approx([r["lammps"]["cpu_seconds"] / d["lammps_speed"]
                                 for r in one["scenes"] if "lammps" in r], rel=1e-9)
