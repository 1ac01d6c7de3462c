"""The multi-rate closed loop on both plants, and the simulation study (Sec. 4)."""

import json

import numpy as np
import pytest

import controllers as C
from evvt_mj import paper
from evvt_mj.sim.closedloop import run_closed_loop
from evvt_mj.sim.references import transition
from evvt_mj.studies.simstudy import CELLS, CONTROLLERS, DEFAULT, make_controller, reproduce


@pytest.mark.parametrize("rpm", [1500.0, 2000.0])
@pytest.mark.parametrize("slots", [4, 8, 16])
def test_mujoco_matches_the_analytic_loop_without_cam_load(rpm, slots):
    # (40) + the same controller, sensor and schedule; 0.05 crank deg at
    # every controller sample over the transition, PD, PD+FF and OCC+FF
    p = paper(cam__enabled=False, sensor__slots=slots)
    for name in CONTROLLERS:
        runs = [
            run_closed_loop(make_controller(name, DEFAULT), transition(), p, rpm=rpm, plant=plant)
            for plant in ("mujoco", "analytic")
        ]
        a, b = (r.trajectory.phase_deg for r in runs)
        assert len(a) == len(b) > 40
        assert np.max(np.abs(a - b)) < 0.05, (name, np.max(np.abs(a - b)))
        assert np.max(np.abs(runs[0].cycle_end_error_deg - runs[1].cycle_end_error_deg)) < 0.05


def test_cycle_end_error_sign_and_times():
    # a controller that only holds the ring speed never moves: the error at the end of
    # cycle k is phase - reference = 42.5 - reference(end k) > 0 (lagging the retard)
    p = paper(cam__enabled=False)
    run = run_closed_loop(C.presets.hold(), transition(), p, rpm=1500.0, plant="analytic")
    assert np.allclose(run.cycle_ends[:, 0], 0.08 * np.arange(2, 6))
    assert np.allclose(run.cycle_end_error_deg, [20.0, 20 + 40 / 3, 40.0, 40.0], atol=1e-9)


def test_user_controller_in_a_few_lines():
    class Bang(C.Controller):
        def update(self, reference_deg, measured_deg, ring_speed_deg_s):
            return ring_speed_deg_s + 30.0 * np.sign(reference_deg - measured_deg)

    run = run_closed_loop(Bang(), transition(), paper(), rpm=1500.0, plant="analytic")
    assert run.trajectory.phase_deg[-1] < 42.5 - 5.0  # it retards


def test_loop_rejects_bad_inputs():
    class NoPeriod:
        period_s = 0.0

    with pytest.raises(ValueError, match="controller.period_s"):
        run_closed_loop(NoPeriod(), transition(), plant="analytic")
    with pytest.raises(ValueError, match="plant"):
        run_closed_loop(C.presets.hold(), transition(), plant="simulink")
    with pytest.raises(ValueError, match="rpm"):
        run_closed_loop(C.presets.hold(), transition(), rpm=-5.0, plant="analytic")


# Our own Table 2 and 3 numbers (MuJoCo plant, default reading), pinned: a change that
# moves any of them by more than 0.01 crank deg shows up here.  Regenerate from
# `evvt reproduce sim-study` results.json when a change is intended, and say why.
# The numbers are those of the model as it is: the cam torque its exact mean over each
# physics step, the governor's fast pole integrated exactly, the time stepping consistent
# with MuJoCo's leapfrog (centred cam-torque interval, speeds extrapolated to the step
# instant for the governor and the dampers, command changes split over their kick, start
# from v(-dt/2)), the ring drive stiff (1e7 on 1000 kg m^2), the camshaft on the sun, the
# mesh rows stiffened and dt 1e-4 s.
PINNED = {
    (1500, 4, "pd"): (3.5, 2.71, 1.48, 0.02),
    (1500, 4, "pdff"): (0.63, -0.34, -0.83, -1.0),
    (1500, 4, "occ"): (0.55, -0.75, -1.13, -1.1),
    (2000, 4, "pd"): (5.21, 3.84, 2.05, 0.02),
    (2000, 4, "pdff"): (1.35, 0.21, -0.6, -1.11),
    (2000, 4, "occ"): (1.42, -0.19, -1.02, -1.38),
    (2000, 8, "pd"): (6.73, 5.16, 2.32, 0.1),
    (2000, 8, "pdff"): (1.8, 0.84, -0.04, -0.68),
    (2000, 8, "occ"): (1.8, 0.64, -0.32, -0.9),
    (2000, 16, "pd"): (7.2, 5.37, 2.68, 0.21),
    (2000, 16, "pdff"): (2.01, 1.1, 0.25, -0.47),
    (2000, 16, "occ"): (2.03, 0.93, 0.0, -0.66),
}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim-study")
    res = reproduce(out, log=lambda *a: None)
    return out, res


@pytest.mark.slow
def test_sim_study_writes_report_results_and_figures(study):
    out, res = study
    for f in ("report.md", "results.json", "fig6.png", "fig7.png"):
        assert (out / f).stat().st_size > 1000
    doc = json.loads((out / "results.json").read_text())
    assert len(doc["cells"]) == 48
    report = (out / "report.md").read_text()
    # every cell of Tables 2 and 3 beside ours
    rows = [
        ln for ln in report.splitlines() if ln.startswith("| 1500 |") or ln.startswith("| 2000 |")
    ]
    assert len(rows) == 16
    # the claims table prints each verdict the study computed (not just the words)
    for c in res["claims"]:
        line = [ln for ln in report.splitlines() if ln.startswith(f"| {c['claim']} |")]
        assert len(line) == 1 and line[0].split(" | ")[3] == ("held" if c["held"] else "NOT held")
    assert "Assumed (the default reading)" in report


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.mark.slow
def test_paper_claims_by_our_numbers(study):
    """The Sec. 4 claims, re-evaluated here from the pinned cells (rules as the report
    states them) and compared with the study's verdicts: by our numbers one of the four
    holds.  OCC w/ ff is not the lowest overall (RMS 1.07 against PD w/ ff 0.99); the
    error grows from 1500 to 2000 rpm for every controller (held); 8 samples do not help
    PD (RMS 3.39 -> 4.40 at 2000 rpm); 4 samples are not enough for OCC (an error of
    1.42 deg > 1)."""
    _, res = study
    C = ("pd", "pdff", "occ")
    cells = [(1500, 4), (2000, 4), (2000, 8), (2000, 16)]
    overall = {c: _rms(np.concatenate([PINNED[(r, n, c)] for r, n in cells])) for c in C}
    grows = all(_rms(PINNED[(2000, 4, c)]) > _rms(PINNED[(1500, 4, c)]) for c in C)
    rate = {c: [_rms(PINNED[(2000, n, c)]) for n in (4, 8, 16)] for c in C}
    eight = all(v[1] < v[0] and abs(v[1] - v[2]) <= 0.5 * abs(v[0] - v[1]) for v in rate.values())
    four = (
        rate["occ"][0] - rate["occ"][2] <= 0.3
        and max(abs(x) for x in PINNED[(2000, 4, "occ")]) <= 1.0
    )
    expected = [min(overall, key=overall.get) == "occ", grows, eight, four]
    assert expected == [False, True, False, False]
    assert [c["held"] for c in res["claims"]] == expected


@pytest.mark.slow
def test_sim_study_numbers_are_pinned(study):
    _, res = study
    got = {}
    for c in res["cells"]:
        got.setdefault((c["rpm"], c["samples_per_cycle"], c["controller"]), []).append(
            c["ours_deg"]
        )
    assert set(got) == set(PINNED)
    for k, v in PINNED.items():
        assert np.allclose(got[k], v, atol=0.011), (k, got[k], v)
    assert set(CELLS) == {(1500, 4), (2000, 4), (2000, 8), (2000, 16)}


@pytest.mark.parametrize("plant", ["mujoco", "analytic"])
def test_a_plants_records_are_its_readings_as_columns(plant):
    """The loop keeps each instant's plant.record() and makes columns of them at the end:
    they are the plant's time, crank angle, phase and sample() of each instant, bit for
    bit, in the trajectory's order (its own columns after COLUMNS and measured_deg)."""
    from evvt_mj.sim.plants import make_plant
    from evvt_mj.sim.trajectory import COLUMNS

    p = paper(belt__stiffness=2e3, gears__backlash=2e-5) if plant == "mujoco" else paper()
    pl = make_plant(plant, p)
    records, seen = [], []
    with pl.running():
        pl.reset(20.0, 1500.0)
        for k in range(6):
            pl.set_command(pl.ring_speed_deg_s() + 40.0 * k)
            records.append(pl.record())
            seen.append({"t_s": pl.time, "crank_deg": pl.crank_deg(), "phase_deg": pl.phase_deg()})
            seen[-1].update(pl.sample())
            pl.advance_to(0.005 * (k + 1))
    cols = pl.columns(records)
    assert list(cols) == list(seen[0])
    for name, col in cols.items():
        assert col.tobytes() == np.array([s[name] for s in seen]).tobytes(), name
    run = run_closed_loop(C.make("occ"), transition(), p, plant=plant, duration_s=0.05)
    own = ["phaser_deg", "play_deg"] if plant == "mujoco" else []
    assert list(run.trajectory.data) == [*COLUMNS, "measured_deg", *own]
