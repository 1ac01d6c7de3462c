# evvt_mj.cli: the `evvt` command line.
"""``evvt``: build, export, validate, simulate, identify, control, animate and view the
EVVT model.

Subcommands:
  model       write the parameterised MJCF (loadable on its own; paper or bench preset)
  validate    run the physics-vs-analytic checks; exit status 1 if any fails
  simulate    one closed-loop run (controller, reference, sensor, plant, paper or bench
              preset) to JSON/CSV/NPZ/PNG
  identify    the closed-loop identification experiment of Table 5 (Sec. 6-7.1) and the
              identified plant G(s) of eq. (44) beside the preset's own and eq. (56)
  design-occ  an OCC controller by controllers.occ for plant (40) with weights (41), plant
              (56) with weights (58), or the identified plant; compared with (42) / (59)
  reproduce   the paper's studies (sim-study: Sec. 4, Tables 2-3, Figs. 6-7; bench:
              Sec. 5-7 on the bench preset, evvt_mj.studies.benchreport; all: both, an animation
              and an index.md)
  params      write a preset's parameters as commented TOML (for --params FILE)
  animate     render a closed-loop run, or a saved .npz, offscreen to MP4/GIF
  view        the closed loop live in MuJoCo's viewer (needs a display)

Every command that builds a model takes ``--params FILE`` (evvt_mj.paramfile): the file
is applied on top of ``--preset`` and explicit options override it.  Bad option values
exit with status 2 and a one-line message; ``validate`` and ``design-occ`` exit with
status 1 when a check fails or the design does not converge, ``animate`` and ``view``
when nothing can be rendered or displayed.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from types import SimpleNamespace

__all__ = ["main", "build_parser"]

#: Help of every ``--params`` option.
PARAMS_HELP = ("parameter file (TOML, as written by `evvt params --dump`; any subset of its "
               "tables and fields): applied on top of --preset (default: the file's own "
               "`preset` key), explicit options override it; values are used as written "
               "(gear or oil changes do not re-solve the paper preset's motor)")


def _gear_args(p: argparse.ArgumentParser):
    g = p.add_argument_group("gears (Table 1 defaults)")
    g.add_argument("--sun-teeth", type=int, metavar="N", help="sun teeth ns [-] (default 30)")
    g.add_argument("--ring-teeth", type=int, metavar="N", help="ring teeth nr [-] (default 60)")
    g.add_argument("--planet-teeth", type=int, metavar="N", help="planet teeth np [-] (default 15)")
    g.add_argument("--planets", type=int, metavar="N", help="number of planets N [-] (default 3)")
    g.add_argument("--module", type=float, metavar="M", help="gear module [m] (default 1.5e-3)")
    o = p.add_argument_group("oil")
    o.add_argument("--oil", metavar="GRADE", help="oil grade (default 5W-20)")
    o.add_argument("--oil-temp", type=float, metavar="DEG_C",
                   help="oil temperature [deg C] (default 25)")
    s = p.add_argument_group("solver")
    s.add_argument("--dt", type=float, metavar="S", help="physics timestep [s] (default 2.5e-5)")
    p.add_argument("--no-teeth", action="store_true", help="omit the visual teeth")


#: Command-line option -> ``group__field`` of the parameters it overrides.
PARAM_OPTIONS = (("sun_teeth", "gears__sun_teeth"), ("ring_teeth", "gears__ring_teeth"),
                 ("planet_teeth", "gears__planet_teeth"), ("planets", "gears__n_planets"),
                 ("module", "gears__module"), ("oil", "oil__grade"),
                 ("oil_temp", "oil__temperature_c"), ("dt", "solver__timestep"))


def _params(a, preset: str | None = None, **extra):
    """(parameters, preset name) for the options ``a``.

    The preset is ``--preset`` if given, else the ``--params`` file's ``preset`` key,
    else ``preset``, else paper.  Without a file the gear, oil and solver options of
    ``a`` and ``extra`` are ``group__field`` overrides of the preset function (the paper
    preset re-solves its motor for them); with one, the file is read on top of the
    preset and they replace its values as they are."""
    from .presets import PRESETS
    file = getattr(a, "params", None)
    name = getattr(a, "preset", None)
    if file:
        from .paramfile import load_toml, toml_preset
        name = name or toml_preset(file)
    name = name or preset or "paper"
    kw = {}
    for opt, key in PARAM_OPTIONS:
        v = getattr(a, opt, None)
        if v is not None:
            kw[key] = v
    kw.update(extra)
    if file:
        p = load_toml(file, base=PRESETS[name]())
        return (p.replace(**kw) if kw else p), name
    return PRESETS[name](**kw), name


def _cmd_model(a) -> int:
    from .model import export_model
    p, _ = _params(a)
    path = export_model(a.export, p, teeth=not a.no_teeth)
    print(f"wrote {path}")
    return 0


def _cmd_validate(a) -> int:
    from . import validate
    rows = []
    head = f"{'check':30s} {'quantity':62s} {'analytic':>12s} {'MuJoCo':>12s} {'error':>10s} {'tol':>8s}  verdict"
    print(head)
    print("-" * len(head))
    for check in validate.ALL_CHECKS:
        for r in check():
            rows.append(r)
            print(f"{r.check:30s} {r.quantity[:62]:62s} {r.analytic:12.6g} {r.mujoco:12.6g} "
                  f"{r.error:10.3g} {r.tolerance:8.3g}  {r.verdict}", flush=True)
    failed = [r for r in rows if not r.passed]
    print(f"\n{len(rows) - len(failed)} passed, {len(failed)} failed")
    if a.json:
        from .fileio import atomic_write
        doc = {"rows": [r.as_dict() for r in rows], "passed": not failed}
        path = atomic_write(a.json, lambda f: json.dump(doc, f, indent=2))
        print(f"wrote {path}")
    return 1 if failed else 0


def _cmd_params(a) -> int:
    from .paramfile import dump_toml
    p, name = _params(a)
    text = dump_toml(p, name)
    if a.dump in (None, "-"):
        sys.stdout.write(text)
        return 0
    from .fileio import atomic_write
    print(f"wrote {atomic_write(a.dump, lambda f: f.write(text))}")
    return 0


# --- one closed-loop run: simulate, animate, view ------------------------------------

REFERENCES = ("transition", "bench-transition", "step", "square", "sine")
#: Controller presets in bench command units, designed for the bench plant (56).
BENCH_LAWS = ("p-bench", "occ-bench")
#: Defaults of the run options that are not parameters (filled in by _run_setup).
RUN_DEFAULTS = {"controller": "occ", "reference": "transition", "plant": "mujoco",
                "ff_tau": 0.0}
#: Run options (dest, flag) in the order of the help; animate --from takes none of them.
RUN_OPTIONS = (("controller", "--controller"), ("preset", "--preset"), ("params", "--params"),
               ("rpm", "--rpm"), ("samples_per_cycle", "--samples-per-cycle"),
               ("reference", "--reference"), ("amplitude", "--amplitude"),
               ("centre", "--centre"), ("frequency", "--frequency"), ("plant", "--plant"),
               ("no_cam_load", "--no-cam-load"), ("ff_tau", "--ff-tau"),
               ("sensor_offset", "--sensor-offset"), ("noise", "--noise"), ("seed", "--seed"),
               ("oil", "--oil"), ("oil_temp", "--oil-temp"), ("duration", "--duration"))
#: Run option -> ``group__field`` it overrides (only when given).
RUN_PARAMS = (("rpm", "engine__rpm"), ("samples_per_cycle", "sensor__slots"),
              ("sensor_offset", "sensor__offset_deg"), ("noise", "sensor__noise_deg"),
              ("seed", "sensor__seed"))


def _run_args(p: argparse.ArgumentParser, *, plant: bool = True,
              duration_help: str = "run length [s] (default: 1 cycle hold + 4 cycles)"):
    """The options of one closed-loop run (simulate, animate, view).  Every default is
    None here and filled in by :func:`_run_setup`, so that explicit options can be told
    apart (``--params`` files, ``animate --from``)."""
    from controllers.presets import PRESETS
    from controllers.units import DEG_S_PER_BENCH_UNIT
    g = p.add_argument_group("run (controller, reference, parameters)")
    g.add_argument("--controller", choices=sorted(PRESETS),
                   help="pd = 7+0.03s (39); pdff = 1+0.005s + ff (37); occ = (42) + ff; "
                        "p-bench (60) / occ-bench (59) [bench command units, 1 unit = "
                        f"{DEG_S_PER_BENCH_UNIT:g} deg/s carrier speed (the paper's '1000 rpm' "
                        "label read literally, 6000 deg/s, is wrong: see controllers.units)]; "
                        "none = ring speed only (default occ)")
    g.add_argument("--preset", choices=("paper", "bench"),
                   help="parameter set: paper (Sec. 3.2, plant (40)) or bench (Sec. 5-7, fitted "
                        "to (56) and Table 6) (default: the --params file's preset, else bench "
                        "for p-bench/occ-bench, else paper)")
    g.add_argument("--params", metavar="FILE", help=PARAMS_HELP)
    g.add_argument("--rpm", type=_positive_float, metavar="RPM",
                   help="engine speed [rpm] (default: engine.rpm of the parameters, 1500)")
    g.add_argument("--samples-per-cycle", type=_positive_int, metavar="N",
                   help="cam sensor slots = phase measurements per engine cycle [-] (default: "
                        "sensor.slots of the parameters, 4)")
    g.add_argument("--reference", choices=REFERENCES,
                   help="phase reference, defined in crank angle and engine cycles (default "
                        "transition)")
    g.add_argument("--amplitude", type=float, metavar="DEG", help="reference change / step / half-swing "
                   "[crank deg] (default -40 transition, +20 bench-transition and step, 10 "
                   "square/sine)")
    g.add_argument("--centre", type=float, metavar="DEG",
                   help="reference initial or centre phase [crank deg] (default 42.5 transition, "
                        "5 bench-transition, 10 step, 20 square/sine)")
    g.add_argument("--frequency", type=_positive_float, metavar="HZ",
                   help="square/sine frequency [Hz] (default: sine 1 Hz, square 25 cycles)")
    if plant:
        g.add_argument("--plant", choices=("mujoco", "analytic"),
                       help="MuJoCo model or the analytic twin (40) + Gm path (default mujoco)")
    g.add_argument("--no-cam-load", action="store_true", help="turn the cam torque off")
    g.add_argument("--ff-tau", type=float, metavar="S",
                   help="feedforward derivative filter (38) time constant [s]; the paper prints "
                        "0.05, the sim-study default reading is 0 (see its report) (default 0)")
    g.add_argument("--sensor-offset", type=float, metavar="DEG",
                   help="crank deg after the start at which the first slot passes [crank deg] "
                        "(default: sensor.offset_deg of the parameters, 0)")
    g.add_argument("--noise", type=float, metavar="DEG",
                   help="sensor noise std [crank deg] (default: sensor.noise_deg, 0)")
    g.add_argument("--seed", type=int, metavar="N", help="sensor noise seed [-] (default: sensor.seed, 0)")
    g.add_argument("--oil", metavar="GRADE", help="oil grade (default: oil.grade of the parameters, 5W-20)")
    g.add_argument("--oil-temp", type=float, metavar="DEG_C",
                   help="oil temperature [deg C] (default: oil.temperature_c, 25)")
    g.add_argument("--duration", type=_positive_float, metavar="S", help=duration_help)


def _given_run_options(a) -> list[str]:
    """The run options given explicitly (not None / not False)."""
    return [flag for dest, flag in RUN_OPTIONS if getattr(a, dest, None) not in (None, False)]


def _reference(a):
    from . import references as R
    amp, centre = a.amplitude, a.centre
    if a.reference == "transition":
        return R.transition(initial_deg=42.5 if centre is None else centre,
                            change_deg=-40.0 if amp is None else amp)
    if a.reference == "bench-transition":
        return R.bench_transition(initial_deg=5.0 if centre is None else centre,
                                  change_deg=20.0 if amp is None else amp)
    if a.reference == "step":
        return R.Step(initial_deg=10.0 if centre is None else centre,
                      amplitude_deg=20.0 if amp is None else amp)
    kw = {"frequency_hz": a.frequency, "period_cycles": None} if a.frequency else {}
    cls = R.Square if a.reference == "square" else R.Sine
    return cls(initial_deg=20.0 if centre is None else centre,
               amplitude_deg=10.0 if amp is None else amp, **kw)


def _controller(a):
    from controllers import presets
    kw = {}
    if a.controller in ("pdff", "occ"):
        kw["ff_tau_s"] = a.ff_tau
    return presets.make(a.controller, **kw)


def _run_setup(a, cmd: str):
    """Controller, reference, parameters, preset, rpm and plant of the run options ``a``
    (their defaults filled into ``a``); warns on stderr for a bench law on the paper
    preset."""
    for dest, v in RUN_DEFAULTS.items():
        if getattr(a, dest, None) is None:
            setattr(a, dest, v)
    if not hasattr(a, "plant"):
        a.plant = "mujoco"
    bench_law = a.controller in BENCH_LAWS
    extra = {key: getattr(a, opt) for opt, key in RUN_PARAMS if getattr(a, opt, None) is not None}
    if a.no_cam_load:
        extra["cam__enabled"] = False
    p, preset = _params(a, "bench" if bench_law else "paper", **extra)
    if bench_law and preset == "paper":
        print(f"evvt {cmd}: warning: (59)/(60) were designed for the bench plant (56), not for "
              "the simulation plant (40) of the paper preset; they may not be stable on it "
              "(--preset bench is their plant)", file=sys.stderr)
    elif not bench_law and a.controller != "none" and preset == "bench":
        print(f"evvt {cmd}: warning: {a.controller} ((39)/(42) with (37)) was designed for the "
              "simulation plant (40), not for the bench preset's slower loop; expect large "
              "errors (--preset paper is its plant)", file=sys.stderr)
    return SimpleNamespace(controller=_controller(a), reference=_reference(a), params=p,
                           preset=preset, rpm=p.engine.rpm, plant=a.plant)


def _simulate(a, cmd: str):
    """(setup, run) of the run options, or (setup, None) after printing a divergence."""
    from .closedloop import run_closed_loop
    s = _run_setup(a, cmd)
    try:
        run = run_closed_loop(s.controller, s.reference, s.params, rpm=s.rpm, plant=s.plant,
                              duration_s=a.duration)
    except FloatingPointError as e:
        print(f"evvt {cmd}: {e}", file=sys.stderr)
        return s, None
    extra = {"controller_name": a.controller, "preset": s.preset,
             "samples_per_cycle": s.params.sensor.slots}
    if getattr(a, "params", None):
        extra["params_file"] = str(a.params)
    run.meta.update(extra)                      # the JSON (run.to_dict())
    run.trajectory.meta.update(extra)           # the .npz
    return s, run


def _cmd_simulate(a) -> int:
    from .fileio import atomic_write
    s, run = _simulate(a, "simulate")
    if run is None:
        return 1
    doc = run.to_dict()
    doc["units"] = {"t": "s", "reference_deg": "crank deg", "phase_deg": "crank deg",
                    "measured_deg": "crank deg", "command": "deg/s carrier speed",
                    "cycle_end_error_deg": "crank deg, phase - reference"}
    atomic_write(a.json, lambda f: json.dump(doc, f))
    print(f"wrote {a.json}")
    if a.csv:
        print(f"wrote {run.trajectory.to_csv(a.csv)}")
    if a.npz:
        print(f"wrote {run.trajectory.to_npz(a.npz)}")
    if a.plot:
        from .render import figures
        title = (f"{a.controller}, {a.reference}, {s.rpm:g} rpm, {s.params.sensor.slots} "
                 f"samples/cycle ({s.preset} preset, {s.plant})")
        print(f"wrote {figures.phase_tracking({a.controller: run}, title, a.plot, show_measured=True)}")
    errs = ", ".join(f"{e:+.2f}" for e in run.cycle_end_error_deg)
    print(f"cycle-end errors [crank deg, phase - reference]: {errs}")
    return 0


ANIMATION_FORMATS = (".mp4", ".gif")


def _load_npz(path):
    """(trajectory, params) of a saved run (``evvt simulate --npz``)."""
    from .params import EVVTParams
    from .trajectory import Trajectory
    try:
        tr = Trajectory.from_npz(path)
    except (OSError, ValueError, KeyError) as e:
        raise ValueError(f"--from {path}: cannot read the trajectory: {e}") from None
    if "params" not in tr.meta:
        raise ValueError(f"--from {path}: its meta holds no params (write it with "
                         "`evvt simulate --npz`)")
    try:
        return tr, EVVTParams.from_dict(tr.meta["params"])
    except ValueError as e:
        raise ValueError(f"--from {path}: params: {e}") from None


def _one_line(e) -> str:
    return " ".join(str(e).split())


def _cmd_animate(a) -> int:
    import importlib
    from pathlib import Path
    from .progress import Bar
    if Path(a.out).suffix.lower() not in ANIMATION_FORMATS:
        raise ValueError(f"--out {a.out}: must end in {' or '.join(ANIMATION_FORMATS)}")
    if a.from_npz:
        given = _given_run_options(a)
        if given:
            raise ValueError(f"--from {a.from_npz}: {', '.join(given)} cannot be combined with "
                             "it (a saved run is animated as recorded)")
        traj, params = _load_npz(a.from_npz)
    try:
        animation = importlib.import_module("evvt_mj.render.animation")
    except ImportError as e:
        print(f"evvt animate: rendering unavailable: {_one_line(e)}", file=sys.stderr)
        return 1
    if not a.from_npz:
        s, run = _simulate(a, "animate")
        if run is None:
            return 1
        traj, params = run.trajectory, s.params
    bar = Bar("animate: frames", quiet=a.quiet)
    try:
        res = animation.animate(traj, a.out, params=params, width=a.width, height=a.height,
                                fps=a.fps, slowmo=a.slowmo, frame=a.frame, plot=not a.no_plot,
                                progress=bar)
    except RuntimeError as e:            # no OpenGL backend, no video writer
        bar.close()
        print(f"evvt animate: {_one_line(e)}", file=sys.stderr)
        return 1
    finally:
        bar.close()                      # idempotent
    print(f"wrote {res.path}: {res.frames} frames, {res.render_ms_per_frame:.1f} ms per frame "
          f"(render), {res.total_s:.1f} s in total")
    return 0


def _cmd_view(a) -> int:
    from .render import viewer
    if not viewer.display_available():
        print(viewer.NO_DISPLAY, file=sys.stderr)
        return 1
    s = _run_setup(a, "view")
    print(f"evvt view: {a.controller}, {a.reference}, {s.rpm:g} rpm, {s.preset} preset; "
          "close the window to stop", flush=True)
    try:
        return viewer.view(lambda: viewer.ControlLoop(s.controller, s.reference, s.params, s.rpm,
                                                      teeth=not a.no_teeth),
                           slowmo=a.slowmo, duration_s=a.duration)
    except FloatingPointError as e:
        print(f"evvt view: {e}", file=sys.stderr)
        return 1


def _cmd_reproduce(a) -> int:
    from .progress import LogBar
    if a.plant is not None and a.study != "sim-study":
        raise ValueError(f"--plant {a.plant}: only for sim-study (the {a.study} study chooses "
                         "its plants itself)")
    if a.study not in STUDIES:
        raise ValueError(f"study = {a.study!r}: must be one of {list(STUDIES)}")
    with LogBar(f"reproduce {a.study}", quiet=a.quiet) as log:
        if a.study == "sim-study":
            from .studies.simstudy import reproduce
            res = reproduce(a.out, plant=a.plant or "mujoco", log=log)
        elif a.study == "bench":
            from .studies.benchreport import reproduce
            res = reproduce(a.out, log=log)
        else:
            from .studies.reproduce_all import reproduce_all

            def frames(done, total):
                log.bar.update(done, total, note="animation frames")
            res = reproduce_all(a.out, log=log, progress=frames)
    if a.study in ("sim-study", "all"):
        r = (res["sim_study"] if a.study == "all" else res)["rms_difference_deg"]
        print(f"RMS difference to the paper: Table 2 {r['table2']:.2f} deg, Table 3 {r['table3']:.2f} deg")
    if a.study in ("bench", "all"):
        for name, value in (res["bench"] if a.study == "all" else res)["summary"].items():
            print(f"{name}: {value:.6g}" if isinstance(value, float) else f"{name}: {value}")
    if a.study == "all":
        an = res["animation"]
        print(f"animation: {an['path']}" if an.get("path") else f"animation: skipped ({an['skipped']})")
        print(f"wrote {res['index']}")
    return 0

# --- identification (Sec. 6-7.1, Table 5) and OCC design (Sec. 3.3, 7.2) -----------

def _finite(x):
    """``x`` with numpy scalars/arrays as lists and non-finite floats as None (strict JSON)."""
    import numpy as np
    if isinstance(x, dict):
        return {str(k): _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, np.ndarray):
        return _finite(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        return v if v == v and abs(v) != float("inf") else None
    if isinstance(x, complex):
        return [_finite(x.real), _finite(x.imag)]
    return x


def _write_json(path, doc) -> None:
    from .fileio import atomic_write
    out = atomic_write(path, lambda f: json.dump(_finite(doc), f, indent=2, allow_nan=False))
    print(f"wrote {out}")


def _fmt_root(re_im) -> str:
    re, im = re_im
    if abs(im) <= 1e-12 * max(1.0, abs(re)):
        return f"{re + 0.0:.4g}"
    return f"{re:.4g} {'+' if im >= 0 else '-'} {abs(im):.4g}j"


def _clean_tf(sys):
    """``sys`` as a transfer function without the round-off leading numerator terms of a
    state-space conversion (|c| < 1e-9 max |num|), which would show as zeros near infinity."""
    import control as ct
    import numpy as np
    tf = ct.tf(sys)
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    if np.any(num):
        small = np.abs(num) < 1e-9 * np.max(np.abs(num))
        k = int(np.argmin(small))          # first significant coefficient
        num = num[k:]
    return ct.tf(num, den)


def _response(sys, omega):
    import control as ct
    import numpy as np
    return np.asarray(ct.tf(sys).horner(1j * np.asarray(omega, dtype=float)), dtype=complex)[0, 0]


def _bode_plot(systems: dict, omega, title: str, path, mag_unit: str) -> None:
    """Bode magnitude [dB] and unwrapped phase [deg] of ``systems`` (label -> LTI) through
    :func:`evvt_mj.render.figures.bode_comparison`; each phase after the first is shifted by the
    multiple of 360 deg closest to the first's."""
    import numpy as np
    from .render import figures
    curves, first = [], None
    for i, (label, model) in enumerate(systems.items()):
        c = figures.bode_curve(label, omega, _response(model, omega),
                               role="ours" if i == 0 else ("paper" if "(5" in label or "printed" in label
                                                           else "preset"))
        if first is None:
            first = c["phase_deg"]
        else:
            c["phase_deg"] = c["phase_deg"] - 360.0 * np.round(np.mean(c["phase_deg"] - first) / 360.0)
        curves.append(c)
    print(f"wrote {figures.bode_comparison([{'curves': curves}], title, path, mag_label=f'magnitude [dB re 1 {mag_unit}]', phase_label='phase [deg] (mod 360)', size=(figures.SINGLE_COLUMN * 1.6, 4.6))}")


def _markov_output(requested, prbs_order: int, rpm: float, slots: int):
    """Markov parameters at the output rate for a run, and whether the default was lowered.

    The inverse PRBS lasts 2 (2^n - 1) x 5 ms and the 4-slot sensor gives one output
    per 120 / (rpm slots) s; the least squares needs at least one output row per
    fast-rate parameter (output-rate count x output/input period).  Default: Table 5's
    100, lowered for short PRBS to the largest count with two rows per parameter."""
    from .ident.experiment import SAMPLE_S
    out_s = 120.0 / (rpm * slots)
    rows = int(2 * (2 ** prbs_order - 1) * SAMPLE_S / out_s)
    ratio = max(1, int(round(out_s / SAMPLE_S)))
    if requested is None:
        if rows >= 2 * 100 * ratio:
            return 100, False
        return max(2, rows // (2 * ratio)), True
    if requested * ratio > rows - 1:
        raise ValueError(
            f"--markov {requested}: the order-{prbs_order} PRBS at {rpm:g} rpm gives about {rows} "
            f"output samples, fewer than the {requested * ratio} Markov parameters at 5 ms "
            f"({requested} x {ratio}); use --markov <= {max(2, (rows - 1) // ratio)} or a "
            "higher --prbs-order")
    return int(requested), False


def _identify(preset: str, plant: str, rpm: float, order: int, markov, prbs_order: int,
              quiet: bool, params=None):
    """Run the Table 5 experiment on ``params`` (default the preset ``preset``) and
    ``plant`` and identify G (eq. (44)); a spinner on a terminal unless ``quiet``.

    Returns (Identified, settings dict)."""
    import time
    from .ident.experiment import (ID_AMPLITUDE_DEG, ID_CENTRE_DEG, ID_KP, SAMPLE_S,
                                 identify_experiment, run_experiment)
    from .presets import PRESETS
    from .progress import Bar
    cycles = 120.0 / rpm / SAMPLE_S           # the PRBS starts one engine cycle in
    if abs(cycles - round(cycles)) > 1e-9:
        raise ValueError(f"--rpm {rpm:g}: one engine cycle ({120.0 / rpm:.6g} s) must be a whole "
                         f"number of {SAMPLE_S * 1e3:g} ms samples (24000 / rpm an integer, e.g. "
                         "1000, 1500, 2000)")
    p = PRESETS[preset]() if params is None else params
    nmo, lowered = _markov_output(markov, prbs_order, rpm, p.sensor.slots)
    prbs_s = 2 * (2 ** prbs_order - 1) * SAMPLE_S
    if not quiet:
        note = f", {nmo} Markov parameters (lowered from 100 for the short PRBS)" if lowered else ""
        print(f"running the {prbs_s:.1f} s experiment at {rpm:g} rpm (Table 5: inverse PRBS "
              f"order {prbs_order}, K = {ID_KP} bench unit/deg, {preset} preset, {plant}{note}) ...",
              flush=True)
    t0 = time.perf_counter()
    with Bar(f"identify: {prbs_s:.1f} s experiment at {rpm:g} rpm", quiet=quiet):
        exp = run_experiment(p, rpm, order=prbs_order, plant=plant)
        ident = identify_experiment(exp, order=order, n_markov_output=nmo)
    wall = time.perf_counter() - t0
    if not quiet:
        print(f"done in {wall:.0f} s", flush=True)
    settings = {"preset": preset, "plant": plant, "rpm": rpm, "order": order,
                "markov_output": nmo, "markov_default_lowered": lowered,
                "n_markov_fast": ident.n_markov, "prbs_order": prbs_order, "prbs_length_s": prbs_s,
                "kp": exp.kp, "unit_deg_s": exp.unit_deg_s, "amplitude_deg": ID_AMPLITUDE_DEG,
                "centre_deg": ID_CENTRE_DEG, "input_sample_s": SAMPLE_S,
                "output_sample_s": exp.output_sample_s, "n_outputs": int(len(exp.y)),
                "wall_s": wall}
    return ident, settings


def _cmd_identify(a) -> int:
    import numpy as np
    from controllers.units import DEG_S_PER_BENCH_UNIT
    from . import analytic
    from .studies.benchdata import gevvt_56
    from .ident.experiment import d2c_tustin, describe_tf
    p, preset = _params(a, "bench")
    try:
        ident, settings = _identify(preset, a.plant, a.rpm, a.order, a.markov, a.prbs_order,
                                    a.quiet, params=p)
    except FloatingPointError as e:
        print(f"evvt identify: {e}", file=sys.stderr)
        return 1
    if a.params:
        settings["params_file"] = str(a.params)
    own = analytic.plant(p) * DEG_S_PER_BENCH_UNIT
    own_label = f"preset {preset}" + (" + --params" if a.params else "")
    models = {"identified": describe_tf(ident.plant), own_label: describe_tf(own),
              "eq. (56)": describe_tf(gevvt_56())}
    print(f"plant G(s) [crank deg per bench unit, 1 unit = {DEG_S_PER_BENCH_UNIT:g} deg/s "
          f"carrier speed]: identified by eq. (44) at order {a.order}; the preset's analytic "
          "plant (the form of (40)) in bench units; the bench's (56)")
    cols = list(models)
    print("poles [rad/s]  " + "".join(f"{c:>24s}" for c in cols))
    rows = max(len(m["poles"]) for m in models.values())
    for i in range(rows):
        cells = [(_fmt_root(models[c]["poles"][i]) if i < len(models[c]["poles"]) else "")
                 for c in cols]
        print(" " * 15 + "".join(f"{x:>24s}" for x in cells))
    sv = np.asarray(ident.singular_values, dtype=float)
    print(f"auto order (largest gap of the singular values; Table 5 uses 4): {ident.auto_order}")
    print("singular values: " + ", ".join(f"{v:.4g}" for v in sv[:8]) + (" ..." if len(sv) > 8 else ""))
    print(f"residual ratio ||y - H u|| / ||y||: {ident.residual_ratio:.4g}")
    print(f"Markov parameters: {settings['markov_output']} at the output rate "
          f"({ident.n_markov} at 5 ms); {settings['n_outputs']} output samples")
    if a.json:
        doc = {"command": "identify", "settings": settings,
               "identified": models["identified"], "preset_plant": models[own_label],
               "eq56": models["eq. (56)"],
               "closed_loop": describe_tf(d2c_tustin(ident.closed_loop)),
               "auto_order": ident.auto_order, "singular_values": sv,
               "residual_ratio": ident.residual_ratio, "n_markov": ident.n_markov,
               "units": {"identified, preset_plant, eq56": "crank deg per bench unit "
                         f"(1 unit = {DEG_S_PER_BENCH_UNIT} deg/s carrier speed), continuous "
                         "time, coefficients in descending powers of s",
                         "closed_loop": "H, reference -> measured phase [crank deg / crank deg], "
                         "continuous by the inverse bilinear map",
                         "poles, zeros": "[real, imag] rad/s",
                         "dc_gain": "null = infinite (integrator)",
                         "rpm": "engine rpm", "kp": "bench unit per crank deg",
                         "amplitude_deg, centre_deg": "crank deg",
                         "*_s": "s", "unit_deg_s": "deg/s per bench unit",
                         "singular_values": "of the Markov-parameter Hankel matrix [-]"}}
        _write_json(a.json, doc)
    if a.plot:
        omega = np.logspace(-1.0, 2.0, 300)
        _bode_plot({"identified (44)": ident.plant, f"{own_label} (analytic)": own,
                    "eq. (56)": gevvt_56()}, omega,
                   f"plant G(s), Table 5 identification at {a.rpm:g} rpm ({preset}, {a.plant})",
                   a.plot, "crank deg per bench unit")
    return 0


def _cmd_design_occ(a) -> int:
    import numpy as np
    from controllers.occ import occ_design
    from .studies import occstudy as S
    from .ident.experiment import describe_tf
    for opt, val in (("--rpm", a.rpm), ("--prbs-order", a.prbs_order), ("--params", a.params)):
        if val is not None and a.plant != "identified":
            raise ValueError(f"{opt} {val if isinstance(val, str) else format(val, 'g')}: only "
                             "with --plant identified")
    weights = dict(S.PAPER_WEIGHTS if a.plant == "paper" else S.BENCH_WEIGHTS)
    for key, val in (("Wp", a.wp), ("V", a.v), ("R", a.r)):
        if val is not None:
            weights[key] = val
    ident_doc = None
    if a.plant == "paper":
        plant, target, target_name = S.paper_plant_40(), S.paper_target_tf(), "(42)"
        fit = S.paper_occ_fit if a.ybar is None else None
    else:
        target, target_name = S.bench_target_tf(), "(59)"
        fit = S.bench_occ_fit if a.ybar is None else None
        if a.plant == "bench":
            plant = S.bench_plant_56()
        else:
            rpm = 1500.0 if a.rpm is None else a.rpm
            order = 13 if a.prbs_order is None else a.prbs_order
            p, preset = _params(a, "bench")
            try:
                ident, settings = _identify(preset, "mujoco", rpm, 4, None, order, a.quiet,
                                            params=p)
            except FloatingPointError as e:
                print(f"evvt design-occ: {e}", file=sys.stderr)
                return 1
            from .ident.experiment import SAMPLE_S, design_plant
            plant, dropped, d_drop = design_plant(ident.plant, math.pi / SAMPLE_S)
            print(f"identified plant: the feedthrough D = {d_drop:.4g} crank deg per bench unit "
                  "of the continuous (Tustin) model"
                  + (f" and its mode(s) beyond the {math.pi / SAMPLE_S:.0f} rad/s Nyquist "
                     f"frequency ({', '.join(_fmt_root((p.real, p.imag)) for p in dropped)} rad/s)" if dropped else "")
                  + (" are" if dropped else " is") + " dropped: occ_design needs a strictly "
                  "proper plant")
            if a.params:
                settings["params_file"] = str(a.params)
            ident_doc = {"settings": settings, "plant": describe_tf(ident.plant),
                         "feedthrough_dropped": d_drop, "modes_dropped": dropped,
                         "auto_order": ident.auto_order, "residual_ratio": ident.residual_ratio}
    ybar, ybar_source = a.ybar, "--ybar"
    if ybar is None:
        ybar = fit().ybar
        ybar_source = f"the bound whose design best reproduces {target_name} (evvt_mj.studies.occstudy)"
    res = occ_design(plant, ybar, weights["Wp"], weights["V"], weights["R"],
                     exponent=OCC_EXPONENT, tol=OCC_TOL)
    unit_in = "deg/s" if a.plant == "paper" else "bench unit"
    K = describe_tf(_clean_tf(res.controller_tf))
    print(f"OCC design on {PLANT_LABELS[a.plant]}: Wp = {weights['Wp']:g}, V = {weights['V']:g}, "
          f"R = {weights['R']:g}, ybar = {ybar:.6g} crank deg^2 ({ybar_source})")
    print(f"status: {res.status} ({res.message})")
    print(f"iterations: {res.iterations}, q = {float(res.q[0]):.6g}")
    print(f"Y = {float(res.Y[0]):.6g} crank deg^2 (ybar {ybar:.6g}), "
          f"U = {float(np.asarray(res.U)[0, 0]):.6g} ({unit_in})^2")
    head = f"K(s) [{unit_in} per crank deg]: "
    print(f"{head}num = [{', '.join(f'{c:.6g}' for c in K['num'])}]")
    print(f"{'':{len(head)}s}den = [{', '.join(f'{c:.6g}' for c in K['den'])}]")
    doc = {"command": "design-occ", "plant": a.plant, "plant_label": PLANT_LABELS[a.plant],
           "plant_tf": describe_tf(_clean_tf(plant)), "weights": weights, "ybar": ybar,
           "ybar_source": ybar_source, "status": res.status, "converged": res.converged,
           "message": res.message, "iterations": res.iterations, "q": res.q, "Y": res.Y,
           "U": res.U, "J": res.J, "exponent": OCC_EXPONENT, "tol": OCC_TOL,
           "controller": K,
           "controller_ss": {"A": np.asarray(res.controller_ss.A), "B": np.asarray(res.controller_ss.B),
                             "C": np.asarray(res.controller_ss.C), "D": np.asarray(res.controller_ss.D)},
           "target": target_name, "max_mag_db": None, "max_phase_deg": None,
           "units": {"plant_tf": f"crank deg per {unit_in}", "controller": f"{unit_in} per crank deg "
                     "(error r - y -> command), descending powers of s",
                     "Wp": f"({unit_in})^2 s", "V": "crank deg^2 s", "R": "-",
                     "ybar, Y": "crank deg^2", "U": f"({unit_in})^2",
                     "max_mag_db": f"dB, over {S.FIT_OMEGA[0]:g}-{S.FIT_OMEGA[-1]:g} rad/s",
                     "max_phase_deg": "deg"}}
    if ident_doc is not None:
        doc["identification"] = ident_doc
    if res.converged and np.any(np.asarray(K["num"]) != 0):
        db, deg = S.bode_difference(res.controller_tf, target)
        doc["max_mag_db"], doc["max_phase_deg"] = db, deg
        print(f"largest difference to {target_name} over {S.FIT_OMEGA[0]:g}-{S.FIT_OMEGA[-1]:g} "
              f"rad/s: {db:.3g} dB, {deg:.3g} deg")
    _write_json(a.json, doc)
    if not res.converged:
        print(f"evvt design-occ: {res.status}: {res.message}", file=sys.stderr)
        return 1
    if a.plot:
        _bode_plot({"designed": res.controller_tf, f"printed {target_name}": target}, S.FIT_OMEGA,
                   f"OCC K(s) on {PLANT_LABELS[a.plant]} vs {target_name}", a.plot,
                   f"{unit_in} per crank deg")
    return 0


#: OCC update exponent and tolerance (evvt_mj.studies.occstudy's settings: 4-9 iterations on both
#: studies).
#: OCC update exponent and tolerance (evvt_mj.studies.occstudy's settings: 4-9 iterations on both
#: studies).
OCC_EXPONENT = 2.0
OCC_TOL = 1e-6
PLANT_LABELS = {"paper": "plant (40), weights (41)", "bench": "plant (56), weights (58)",
                "identified": "the identified plant (44), weights (58)"}
STUDIES = ("sim-study", "bench", "all")


def _positive_float(x):
    try:
        v = float(x)
    except ValueError:
        v = math.nan
    if not (v > 0 and v != float("inf")):
        raise argparse.ArgumentTypeError(f"{x!r}: must be a finite number > 0")
    return v


def _int_range(lo: int, hi: int):
    def parse(x):
        try:
            v = int(x)
        except ValueError:
            v = None
        if v is None or not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{x!r}: must be an integer in {lo}..{hi}")
        return v
    parse.__name__ = f"integer {lo}..{hi}"
    return parse


def _positive_int(x):
    try:
        v = int(x)
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError(f"{x!r}: must be an integer >= 1")
    return v


class _Parser(argparse.ArgumentParser):
    def error(self, message):           # one line, exit status 2, no traceback
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


class _Help(argparse.ArgumentDefaultsHelpFormatter):
    """Shows ``(default: X)`` only where it says something: not for None, not for flags,
    not where the help text already names its default."""

    def _get_help_string(self, action):
        h = action.help or ""
        if (action.default in (None, False, argparse.SUPPRESS) or "default" in h.lower()
                or not action.option_strings):
            return h
        return super()._get_help_string(action)


class _TopHelp(argparse.HelpFormatter):
    """Each subcommand's name and purpose on one line of ``evvt --help``."""

    def __init__(self, prog):
        super().__init__(prog, max_help_position=18)
        self._action_max_length = 16            # the longest name, "design-occ", + indent


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="evvt", formatter_class=_TopHelp,
                description="EVVT actuator on MuJoCo (Ren & Zhu, JDSMC 2014): build, validate, "
                            "simulate, identify, control, animate and view the model.",
                epilog="`evvt COMMAND --help` lists a command's options with their units and "
                       "defaults.  Exit status: 0 done, 1 a check failed / the design did not "
                       "converge / nothing to render or display, 2 bad arguments.")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser, metavar="COMMAND")

    def add(name, help, **kw):
        return sub.add_parser(name, help=help, formatter_class=_Help, **kw)

    m = add("model", "write the parameterised MJCF (loadable on its own)")
    _gear_args(m)
    m.add_argument("--preset", choices=("paper", "bench"),
                   help="parameter set: paper (Sec. 3.2, (33)-(35)) or bench (Sec. 5-7); the "
                        "gear, oil and solver options override it (default: the --params "
                        "file's preset, else paper)")
    m.add_argument("--params", metavar="FILE", help=PARAMS_HELP)
    m.add_argument("--export", required=True, metavar="PATH", help="output .xml path")
    m.set_defaults(func=_cmd_model)

    v = add("validate", "physics-vs-analytic checks; exit 1 if any fails")
    v.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    v.set_defaults(func=_cmd_validate)

    s = add("simulate", "one closed-loop run to JSON (and CSV, NPZ, PNG)")
    _run_args(s)
    o = s.add_argument_group("output")
    o.add_argument("--json", required=True, metavar="PATH", help="write the run as JSON")
    o.add_argument("--csv", metavar="PATH", help="also write every column as CSV")
    o.add_argument("--npz", metavar="PATH",
                   help="also write the trajectory as .npz (its meta holds the parameters: "
                        "`evvt animate --from PATH` replays it)")
    o.add_argument("--plot", metavar="PATH", help="also draw phase vs reference (PNG/SVG/PDF)")
    s.set_defaults(func=_cmd_simulate)

    i = add("identify", "Table 5 closed-loop identification and G(s) of (44)",
            description="Run the closed-loop identification experiment of Table 5 "
            "(Sec. 6-7.1: K = 0.07 bench unit/deg, inverse PRBS (45)-(51) of 10 crank "
            "deg about 20 deg, 5 ms input samples, 4-slot sensor) and identify the "
            "plant by q-Markov COVER and eq. (44); compare its poles with the preset's "
            "analytic plant and with eq. (56).")
    i.add_argument("--rpm", type=_positive_float, required=True,
                   help="engine speed [rpm]; one engine cycle must be a whole number of 5 ms "
                        "samples (Table 5: 1000, 1500)")
    i.add_argument("--preset", choices=("bench", "paper"),
                   help="parameter set (default: the --params file's preset, else bench, "
                        "Sec. 5-7)")
    i.add_argument("--params", metavar="FILE", help=PARAMS_HELP)
    i.add_argument("--plant", choices=("mujoco", "analytic"), default="mujoco",
                   help="MuJoCo model or the analytic twin (default mujoco)")
    i.add_argument("--order", type=_positive_int, default=4,
                   help="model order of H and G [-] (default 4, Table 5)")
    i.add_argument("--markov", type=_int_range(2, 100000), metavar="N",
                   help="Markov parameters counted at the output rate [-] (default 100 = Table 5; "
                        "lowered for PRBS orders too short for 100)")
    i.add_argument("--prbs-order", type=_int_range(6, 13), default=13, metavar="N",
                   help="inverse PRBS order, 6-13 [-] (default 13 = Table 5, 81.9 s; 9 = 5.1 s)")
    i.add_argument("--json", metavar="PATH", help="write models, singular values and settings")
    i.add_argument("--plot", metavar="PATH",
                   help="Bode of identified vs preset vs (56), 0.1-100 rad/s (PNG/SVG/PDF)")
    i.add_argument("--quiet", action="store_true", help="no progress lines or spinner")
    i.set_defaults(func=_cmd_identify)

    d = add("design-occ", "OCC design for (40), (56) or the identified plant",
            description="Design an output covariance constraint controller "
            "(controllers.occ.occ_design; process noise at the plant input) and "
            "compare it with the paper's (42) (plant (40), weights (41)) or (59) "
            "(plant (56), weights (58)).  Exit status 1 if the design does not "
            "converge (the JSON is still written).")
    d.add_argument("--plant", choices=("paper", "bench", "identified"), default="paper",
                   help="paper = (40) [deg/s -> crank deg]; bench = (56) [bench unit -> crank "
                        "deg]; identified = G(s) of (44) from the Table 5 experiment on the bench "
                        "preset, MuJoCo (default paper)")
    d.add_argument("--wp", type=_positive_float,
                   help="process noise intensity Wp [(input unit)^2 s] (default 2 (41) for "
                        "paper, 1 (58) otherwise)")
    d.add_argument("--v", type=_positive_float,
                   help="measurement noise intensity V [crank deg^2 s] (default 0.01, (41)/(58))")
    d.add_argument("--r", type=_positive_float,
                   help="control weight R [(input unit)^-2] (default 1, (41)/(58))")
    d.add_argument("--ybar", type=_positive_float,
                   help="output variance bound [crank deg^2] (default: the bound whose design "
                        "best reproduces (42) for paper, (59) for bench/identified; about 5.03 "
                        "and 306)")
    d.add_argument("--rpm", type=_positive_float,
                   help="identified only: engine speed of the experiment [rpm] (default 1500)")
    d.add_argument("--prbs-order", type=_int_range(6, 13), metavar="N",
                   help="identified only: inverse PRBS order, 6-13 [-] (default 13 = Table 5)")
    d.add_argument("--params", metavar="FILE",
                   help="identified only: the experiment's parameters instead of the bench "
                        "preset; " + PARAMS_HELP)
    d.add_argument("--json", required=True, metavar="PATH",
                   help="write the design (status, q, Y, U, K(s), state space)")
    d.add_argument("--plot", metavar="PATH",
                   help="Bode of the designed vs the printed controller, 0.1-1000 rad/s")
    d.add_argument("--quiet", action="store_true", help="no progress lines (identified)")
    d.set_defaults(func=_cmd_design_occ)

    r = add("reproduce", "the paper's studies into a folder: sim-study, bench or all")
    r.add_argument("study", choices=STUDIES,
                   help="sim-study: Sec. 4, Tables 2-3, Figs. 6-7; bench: Sec. 5-7 (Table 5 "
                        "identification, (56)-(60), Table 6, Sec. 7.4) on the bench preset; "
                        "all: both (into DIR/sim-study, DIR/bench), an animation "
                        "(DIR/animation.mp4, skipped with a note if nothing renders) and "
                        "DIR/index.md linking them")
    r.add_argument("--out", required=True, metavar="DIR", help="output folder")
    r.add_argument("--plant", choices=("mujoco", "analytic"),
                   help="sim-study only: MuJoCo model or the analytic twin (default mujoco)")
    r.add_argument("--quiet", action="store_true",
                   help="no progress (a bar on a terminal, progress lines otherwise)")
    r.set_defaults(func=_cmd_reproduce)

    pa = add("params", "a preset's parameters as commented TOML (for --params FILE)",
             description="Write every parameter group as a [group] table, each field with "
                         "its description and unit, to PATH or stdout.  Edit it (or keep any "
                         "subset of it) and pass it as --params FILE.")
    pa.add_argument("--dump", nargs="?", const="-", required=True, metavar="PATH",
                    help="write the TOML to PATH (no PATH or '-': stdout)")
    pa.add_argument("--preset", choices=("paper", "bench"),
                    help="the preset to write (default: the --params file's preset, else paper)")
    pa.add_argument("--params", metavar="FILE",
                    help="start from this parameter file on top of --preset and write the full "
                         "set it gives")
    pa.set_defaults(func=_cmd_params)

    an = add("animate", "render a run (or a saved .npz) offscreen to MP4/GIF",
             description="Simulate a run as `evvt simulate` does (same options and defaults) "
                         "or load one saved by `evvt simulate --npz`, and render it offscreen "
                         "(evvt_mj.render.animation) to MP4 or GIF.  Exit status 1 if nothing can "
                         "render (no OpenGL backend).")
    _run_args(an)
    an.add_argument("--from", dest="from_npz", metavar="PATH.npz",
                    help="animate this saved trajectory (`evvt simulate --npz`) instead of "
                         "simulating; the run options do not apply")
    v3 = an.add_argument_group("video")
    v3.add_argument("--out", required=True, metavar="PATH", help="output .mp4 or .gif")
    v3.add_argument("--width", type=_positive_int, default=640, metavar="PX",
                    help="frame width [pixels], 3-D view and plot together")
    v3.add_argument("--height", type=_positive_int, default=480, metavar="PX", help="frame height [pixels]")
    v3.add_argument("--fps", type=_positive_float, default=30.0, metavar="FPS",
                    help="video frames per second [1/s]")
    v3.add_argument("--slowmo", type=_positive_float, default=1.0, metavar="SLOWMO",
                    help="slow-motion factor [-]: the video lasts SLOWMO times the run")
    v3.add_argument("--frame", choices=("ring", "world"), default="ring",
                    help="view frame: ring = turning with the ring (the phase shows as the "
                         "sun's angle), world = fixed")
    v3.add_argument("--no-plot", action="store_true",
                    help="only the 3-D view, no phase plot beside it")
    v3.add_argument("--quiet", action="store_true", help="no progress bar")
    an.set_defaults(func=_cmd_animate)

    vw = add("view", "the closed loop live in MuJoCo's viewer (needs a display)",
             description="Open mujoco.viewer.launch_passive on the parameterised model with "
                         "the cam load on and the chosen controller running in real time "
                         "(5 ms control periods, cam sensor events).  Without a display "
                         "(DISPLAY / WAYLAND_DISPLAY unset) it says so and exits with status 1: "
                         "render offline with `evvt animate` instead.")
    _run_args(vw, plant=False,
              duration_help="stop after this much simulated time [s] (default: run until the "
                            "window is closed)")
    vw.add_argument("--slowmo", type=_positive_float, default=1.0, metavar="SLOWMO",
                    help="run SLOWMO times slower than real time [-]")
    vw.add_argument("--no-teeth", action="store_true", help="omit the visual teeth")
    vw.set_defaults(func=_cmd_view)
    return p


def main(argv: list[str] | None = None) -> int:
    a = build_parser().parse_args(argv)
    try:
        return a.func(a)
    except ValueError as e:              # bad parameter values: one line, status 2
        print(f"evvt {a.cmd}: error: {_one_line(e)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
