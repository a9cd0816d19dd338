"""The test of bistability: pairs of runs of one scene from a random and from a plug start."""

import pytest

from analysis.branches import APART_SIGMA, pairs


def _pt(r, R, nu, nu_err, u0, u0_err, start="random"):
    return {"source": f"{start}_{r}.json", "start": start, "r": r, "R": R, "nu_center": nu,
            "nu_center_err": nu_err, "u0": u0, "u0_err": u0_err, "w_nu": 0.0, "w_nu_err": 0.01}


def test_the_same_state_is_not_apart():
    # two ends 1 standard error of the difference apart in both quantities: not bistable
    e = 0.004
    rnd = [_pt(0.99, 340.0, 0.70, e, 88.0, 0.1), _pt(0.98, 380.0, 0.72, e, 89.0, 0.1)]
    plug = [_pt(0.98, 380.0, 0.72 + e * 2**0.5, e, 89.0 - 0.1 * 2**0.5, 0.1, "plug")]
    h = pairs(rnd, plug)
    assert h["bistable"] is False and h["window"] is None
    (row,) = h["pairs"]
    assert row["z_nu_center"] == pytest.approx(1.0) and row["z_u0"] == pytest.approx(-1.0)
    assert h["max_abs_z"] == pytest.approx(1.0)


def test_two_ends_apart_in_either_quantity_are_bistable():
    # the plug start keeps its plug at R = 370 (centre area fraction 5 sigma above the random
    # start's) and flows slower at R = 375 (u0 4 sigma below): both are apart; the window is
    # the R range of the apart pairs; R = 360 is not
    e = 0.003
    rnd = [_pt(a, R, 0.70, e, 88.0, 0.1) for a, R in ((0.991, 360.0), (0.990, 370.0),
                                                     (0.989, 375.0))]
    plug = [_pt(0.991, 360.0, 0.70, e, 88.0, 0.1, "plug"),
            _pt(0.990, 370.0, 0.70 + 5 * e * 2**0.5, e, 88.0, 0.1, "plug"),
            _pt(0.989, 375.0, 0.70, e, 88.0 - 4 * 0.1 * 2**0.5, 0.1, "plug")]
    h = pairs(rnd, plug)
    assert [x["apart"] for x in h["pairs"]] == [False, True, True]
    assert h["bistable"] is True and h["window"] == [370.0, 375.0]
    assert h["threshold_sigma"] == APART_SIGMA == 3.0


def test_just_inside_the_threshold_is_not_apart():
    e = 0.003
    rnd = [_pt(0.99, 370.0, 0.70, e, 88.0, 0.1)]
    plug = [_pt(0.99, 370.0, 0.70 + 0.99 * APART_SIGMA * e * 2**0.5, e, 88.0, 0.1, "plug")]
    assert pairs(rnd, plug)["bistable"] is False


def test_no_pairs_no_verdict_and_an_unpaired_plug_start_is_refused():
    assert pairs([_pt(0.99, 370.0, 0.7, 0.003, 88.0, 0.1)], [])["bistable"] is None
    with pytest.raises(ValueError, match="no random start of the same r"):
        pairs([_pt(0.99, 370.0, 0.7, 0.003, 88.0, 0.1)],
              [_pt(0.98, 380.0, 0.7, 0.003, 88.0, 0.1, "plug")])


def test_the_pairs_panel_draws_a_run_without_a_centre_value(tmp_path):
    # a compare.json without nu_center_md (e.g. in-situ profiles) leaves its point out of the
    # panel instead of failing the figure; an apart pair is marked
    from analysis.branches import plot

    e = 0.003
    rnd = [_pt(0.99, 370.0, 0.70, e, 88.0, 0.1), _pt(0.98, 380.0, 0.71, e, 88.0, 0.1)]
    plug = [_pt(0.99, 370.0, None, None, 88.0, 0.1, "plug"),
            _pt(0.98, 380.0, 0.74, e, 88.0, 0.1, "plug")]
    h = pairs(rnd, plug)
    assert h["pairs"][0]["z_nu_center"] is None and h["bistable"] is True
    data = {"f": 0.5, "eps": 0.0026, "md": rnd, "md_plug_start": plug, "md_border": None,
            "hysteresis": h, "branches": {}}
    for p in rnd + plug:
        p["w_shear"], p["w_shear_err"] = 0.0, 0.01
    plot(data, tmp_path / "w.png")
    assert (tmp_path / "w.png").stat().st_size > 1000
