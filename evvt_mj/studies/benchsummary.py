# evvt_mj.studies.benchsummary: the bench study's headline numbers and what each means.
"""The headline numbers of ``evvt reproduce bench`` (``summary`` in its results.json) and
their labels.

The summary's keys are short and stable for scripts (``table6_rms_mag_P``,
``rise_s_SAE 30``); every text a reader sees (the bench report's headline table,
``index.md``) shows :func:`summary_label` instead: what the number is, and its unit.
"""

from __future__ import annotations

from .benchdata import RISE_TIMES_S

__all__ = ["FIGURE_LABELS", "summary", "summary_label", "headline"]

#: What each bench figure of :func:`evvt_mj.studies.benchfigures.figures` shows, by its key.
FIGURE_LABELS = {
    "table6": "Table 6",
    "identified": "eqs. (44), (56): identified plants",
    "occ": "eqs. (42), (59): OCC designs",
    "square": "Fig. 11",
    "trajectory": "Fig. 12",
    "sine": "Fig. 13",
    "oil": "Fig. 15 (Sec. 7.4)",
}

_CONTROLLER_NAMES = {"P": "P (60)", "OCC": "OCC (59)", "OCC-ID": "OCC-ID (vs the paper's OCC)"}


def summary(r: dict, controllers) -> dict:
    """The headline numbers of the bench results ``r``: key -> number (see
    :func:`summary_label` for each key's meaning)."""
    t6 = r["table6"]
    s = {}
    for c in controllers:
        if f"rms {c}" in t6:
            s[f"table6_rms_mag_{c}"] = t6[f"rms {c}"]["mag"]
            s[f"table6_rms_lag_deg_{c}"] = t6[f"rms {c}"]["lag_deg"]
    s["occ42_max_db"], s["occ42_max_deg"] = r["occ"]["eq42"]["max_db"], r["occ"]["eq42"]["max_deg"]
    s["occ59_max_db"], s["occ59_max_deg"] = r["occ"]["eq59"]["max_db"], r["occ"]["eq59"]["max_deg"]
    g1, g2 = list(RISE_TIMES_S)
    s[f"rise_s_{g1}"] = r["oil"]["at_25c"][g1]["rise_s"]
    s[f"rise_s_{g2}"] = r["oil"]["at_25c"][g2]["rise_s"]
    s["rise_ratio"] = r["oil"]["ratio"]
    s["warm_90c_ratio"] = r["oil"]["warm_90c_ratio"]
    for e in r["identification"]:
        if e["preset"] == "bench":
            f = e["fits"][0]
            s[f"id_{int(e['rpm'])}_max_db_to_preset"] = f["max_db_to_preset"]
    return s


def summary_label(key: str) -> str:
    """What a :func:`summary` key means, with its unit, e.g. ``"table6_rms_mag_P"`` ->
    "Table 6, P (60): RMS magnitude difference to the paper [-]".

    Raises
    ------
    KeyError
        For a key :func:`summary` does not write.
    """
    for prefix, what in (
        ("table6_rms_mag_", "RMS magnitude difference to the paper [-]"),
        ("table6_rms_lag_deg_", "RMS phase-lag difference to the paper [deg]"),
    ):
        if key.startswith(prefix) and key[len(prefix) :]:
            c = key[len(prefix) :]
            return f"Table 6, {_CONTROLLER_NAMES.get(c, c)}: {what}"
    for eq in ("42", "59"):
        what = f"OCC ({eq}) designed here vs printed: max Bode difference over 0.1-1000 rad/s"
        if key == f"occ{eq}_max_db":
            return f"{what}, magnitude [dB]"
        if key == f"occ{eq}_max_deg":
            return f"{what}, phase [deg]"
    for g in RISE_TIMES_S:
        if key == f"rise_s_{g}":
            return (
                f"Sec. 7.4 (Fig. 15): 10-90 % rise time of the 20 deg step, {g} at 25 °C "
                f"[s] (paper {RISE_TIMES_S[g]:g})"
            )
    g1, g2 = list(RISE_TIMES_S)
    if key == "rise_ratio":
        return (
            f"Sec. 7.4: rise-time ratio {g2} / {g1} at 25 °C [-] "
            f"(paper {RISE_TIMES_S[g2] / RISE_TIMES_S[g1]:.2f})"
        )
    if key == "warm_90c_ratio":
        return f"Sec. 7.4: predicted rise-time ratio {g2} / {g1} at 90 °C [-]"
    if key.startswith("id_") and key.endswith("_max_db_to_preset"):
        rpm = key[3 : -len("_max_db_to_preset")]
        return (
            f"Table 5 identification at {rpm} rpm: max magnitude difference of the "
            "identified plant to the preset's own model over 0.3-30 rad/s [dB]"
        )
    raise KeyError(f"bench summary key {key!r} has no label")


def headline(summary: dict) -> list[tuple[str, str]]:
    """(label, value to 4 significant digits) of each number of a :func:`summary`."""
    return [(summary_label(k), f"{v:.4g}") for k, v in summary.items()]
