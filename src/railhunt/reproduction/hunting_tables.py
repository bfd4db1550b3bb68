"""The report's tables and figures of the nonlinear hunting's cross-checks (:mod:`railhunt.reproduction.hunting`)."""

from __future__ import annotations

from railhunt.reproduction.hunting import ASSESSMENT, CONTACTS, CONTINUATION, RAMP_DISTURBANCE, ContactHunting

__all__ = ["hunting_sections", "draw_hunting", "disagreements"]


def _speed(v: float | None) -> str:
    return f"{v:.2f} m/s ({v * 3.6:.0f} km/h)" if v else "none in the range"


def _fold_cell(h: ContactHunting) -> str:
    if h.continuation is None:
        return "not computed (build_report(..., nonlinear='full'))"
    fold = h.continuation.nonlinear_critical_speed
    if not fold:
        return h.continuation.settings.get("note", "none in the range")
    cycles = sorted((b for b in h.continuation.branches if b.branch == "limit cycle"), key=lambda b: b.speed)
    text = f"{_speed(fold)}, its lowest cycle {cycles[0].amplitude * 1e3:.2f} mm"
    if cycles[0].settled:
        return text
    settled = [b for b in cycles if b.settled]
    lowest = f"{settled[0].amplitude * 1e3:.2f} mm at {settled[0].speed:.2f} m/s" if settled else "none"
    return f"{text}, not settled within the windows (a slow decay or a small cycle); lowest settled cycle: {lowest}"


def _pct(c: dict | None) -> str:
    return "-" if c is None else f"{c['percent']:+.1f} %"


def _path_cell(h: ContactHunting) -> str:
    if h.path is None:
        return "not computed (build_report(..., nonlinear='full'))"
    p = h.path
    amp = "" if p.critical_amplitude is None else f", {p.critical_amplitude * 1e3:.2f} mm"
    return f"{_speed(p.nonlinear_critical_speed)} ({p.critical_kind or 'periodic'}{amp})"


def _ramp_cell(h: ContactHunting) -> str:
    r = h.ramp.settings
    return f"{_speed(h.ramp.nonlinear_critical_speed)} ({r['vstart']:g} to {r['vend']:g} m/s at {r['rate']:g} m/s^2)"


def _ramp_against(checks: dict) -> str:
    if checks["ramp"] is None:
        return "-"
    text = f"{_pct(checks['ramp'])} (half the settled amplitude)"
    at = checks["ramp_at_definition"]
    if at is not None:
        where = "the fold's amplitude" if at["criterion"] == "fold amplitude" else "the walk's floor"
        text += f"; {at['speed']:.2f} m/s, {_pct(at)} (below {where}, {at['threshold'] * 1e3:.2f} mm)"
    return text


def _summary_rows(results) -> list[tuple]:
    rows = []
    for h in results:
        v_nl = h.nonlinear_critical_speed
        ratio = f"{v_nl / h.hopf_speed:.3f} ({h.basis})" if v_nl and h.hopf_speed else "-"
        checks = h.against_path()
        cont = _pct(checks["continuation"])
        row = (h.contact, _speed(h.hopf_speed), _path_cell(h), _fold_cell(h), cont, _ramp_cell(h))
        rows.append(row + (_ramp_against(checks), ratio, f"{h.seconds:.0f} s"))
    return rows


def disagreements(results) -> list[str]:
    """Where a cross-check disagrees with the path following, one sentence per case.

    The stepped continuation agrees when it lies within its bisection's resolution of the path
    following's speed; the ramp (0.05 m/s^2) when it lies at or below it by at most 3 % (issue 23: a ramp
    lags the loss, a slow passage), both as it reads itself (half its settled amplitude, a threshold of
    its own) and read at the definition's loss amplitude
    (:func:`~railhunt.nonlinear.deceleration.against_definition`).

    Parameters
    ----------
    results : sequence of ContactHunting
        From :func:`railhunt.reproduction.hunting.gather_hunting`.

    Returns
    -------
    list of str
        Empty where every cross-check agrees or there is no path following to compare with.
    """
    out = []
    for h in results:
        if h.path is None:
            continue
        checks, v = h.against_path(), h.path.nonlinear_critical_speed
        cont = checks["continuation"]
        if h.continuation is not None and cont is None:
            out.append(f"{h.contact}: the stepped continuation found no hunting ({_fold_cell(h)})")
        elif cont is not None:
            c = h.continuation.settings
            resolution = c["step"] / 2 ** c.get("refine", 4)
            if abs(cont["difference"]) > resolution + 1e-9:
                out.append(
                    f"{h.contact}: the stepped continuation lies {cont['difference']:+.3f} m/s from {v:.3f} m/s, "
                    f"beyond its resolution {resolution:.3f} m/s"
                )
        own = checks["ramp"]
        if own is not None and not -3.0 <= own["percent"] <= 1e-6:
            out.append(
                f"{h.contact}: the ramp's own reading (half its settled amplitude) lies {own['percent']:+.2f} % from it"
            )
        at = checks["ramp_at_definition"]
        if at is None:
            out.append(f"{h.contact}: the ramp's envelope does not fall below the definition's loss amplitude")
        elif not -3.0 <= at["percent"] <= 1e-6:
            out.append(f"{h.contact}: the ramp at the definition's loss amplitude lies {at['percent']:+.2f} % from it")
    return out


def _branch_rows(results) -> list[tuple]:
    rows = []
    for h in results:
        if h.continuation is None:
            continue
        for b in h.continuation.branches:
            if b.branch == "limit cycle":
                amps = ", ".join(f"{a * 1e3:.2f}" for a in b.amplitudes)
                period = "-" if b.period is None else f"{b.period:.3f}"
                rows.append((h.contact, f"{b.speed:.2f}", amps, period, "yes" if b.settled else "no"))
    return rows


def _assessment_rows(results) -> list[tuple]:
    rows = []
    for h in results:
        for factor, a in h.assessments:
            bogie = f"{max(a.bogie_acceleration_rms):.2f}" if a.bogie_acceleration_rms else "-"
            bogie_lim = "-" if a.bogie_acceleration_limit is None else f"{a.bogie_acceleration_limit:.2f}"
            rows.append(
                (
                    h.contact,
                    f"{a.speed:.2f} m/s ({factor:g} x {h.nonlinear_critical_speed:.2f}, {h.basis})",
                    f"{a.hunting_frequency:.2f}",
                    f"{max(a.track_shift_force_rms) / 1e3:.2f}",
                    f"{a.track_shift_force_limit / 1e3:.2f}",
                    bogie,
                    bogie_lim,
                    "stable" if a.stable else "UNSTABLE",
                )
            )
    return rows


def hunting_sections(results) -> list[dict]:
    """The report's tables of the nonlinear hunting's cross-checks: critical speeds, stepped cycles, EN 14363.

    Parameters
    ----------
    results : sequence of ContactHunting
        From :func:`railhunt.reproduction.hunting.gather_hunting`.

    Returns
    -------
    list of dict
        Sections (title, intro, header, rows) for the report templates; empty without results.
    """
    if not results:
        return []
    steps = "; ".join(
        f"{name}: from {c['vmax']:g} m/s down in {c['step']:g} m/s steps, the loss bisected {c['refine']} times (to "
        f"{c['step'] / 2 ** c['refine']:.2f} m/s), a motion of the leading wheelset below {c['floor'] * 1e3:g} mm no "
        "hunting"
        for name, c in CONTINUATION.items()
    )
    contacts = "; ".join(f"{name}: {text}" for name, text in CONTACTS.items())
    method = next(iter(CONTINUATION.values()))["method"]
    odd = disagreements(results)
    verdict = (
        "Where they disagree: " + "; ".join(odd) + "."
        if odd
        else "Both cross-checks agree with the path following where it was computed (the continuation within its "
        "resolution, both ramp readings at or below it by at most 3 %)."
    )
    intro = (
        "Computed here: coach17 (Table 1), Shen-Hedrick-Elkins creep, mu = 0.3, model creep coefficients "
        f"(chi = 190), integrated by {method} (railhunt.nonlinear.simulate); {contacts}. The nonlinear critical "
        "speed is the path following's (the section before: the lowest speed of sustained hunting on a "
        "branch connected to the hunting mode); the brute-force methods are its cross-checks, each reported "
        "against it. Hopf: the centred running's loss of stability (eigenvalues of the Jacobian at the centre). "
        f"Stepped continuation (stable cycles only; each speed held until its windows settle): {steps}. Ramp: "
        f"settled at the start speed from {RAMP_DISTURBANCE * 1e3:g} mm of both wheelsets of the leading bogie "
        "(until two 4 s windows agree within 0.5 %, at most 120 s), then "
        "a slow deceleration; its own reading is where the leading wheelset's peaks fall below half their settled "
        "amplitude, and the same envelope is read again at the amplitude where the definition loses the hunting "
        "(the fold's amplitude, or the floor of the constant-speed runs for a quasi-periodic hunting): a ramp lags "
        f"that loss (a slow passage), so it lies below, by at most 3 % at this rate (issue 23). {verdict}"
    )
    sections = [
        {
            "title": "Nonlinear hunting: the linear against the nonlinear critical speed",
            "intro": intro,
            "header": [
                "contact",
                "linear (Hopf)",
                "nonlinear (path following)",
                "stepped continuation",
                "against the path",
                "ramp",
                "ramp against the path",
                "v_nl / v_Hopf",
                "cross-checks' time",
            ],
            "rows": _summary_rows(results),
        }
    ]
    branch_rows = _branch_rows(results)
    if branch_rows:
        sections.append(
            {
                "title": "Nonlinear hunting: the stable limit cycles of the stepped continuation",
                "intro": "Half the peak-to-peak lateral displacement of each wheelset relative to the track, and the "
                "leading wheelset's period. Settled: two consecutive windows agreed within the tolerance; 'no' "
                "means the windows ran out first (a slow decay or a wandering cycle, counted as a cycle). The "
                "unstable cycles are not traced (simulation finds only stable solutions): the path following's diagram "
                "has them.",
                "header": ["contact", "speed (m/s)", "amplitudes, wheelsets 1-4 (mm)", "period (s)", "settled"],
                "rows": branch_rows,
            }
        )
    a = ASSESSMENT
    sections.append(
        {
            "title": "Nonlinear hunting: EN 14363 stability assessment at 0.9 and 1.1 x the nonlinear critical speed",
            "intro": f"{a['duration']:g} s from {a['disturbance'] * 1e3:g} mm of the leading wheelset on perfect track "
            "(railhunt.nonlinear.assess): sum Y band-passed f0 +- 2 Hz, sliding rms over 100 m in 10 m steps, "
            "limit (10 + P0/3)/2 kN; bogie frame lateral acceleration, limit (12 - m_b/5)/2 m/s^2 (EN 14363:2005 "
            "as commonly quoted). The verdict is against both limits.",
            "header": [
                "contact",
                "speed",
                "f0 (Hz)",
                "(sum Y)rms max (kN)",
                "limit (kN)",
                "bogie acc. rms max (m/s^2)",
                "limit (m/s^2)",
                "verdict",
            ],
            "rows": _assessment_rows(results),
        }
    )
    return sections


def _stem(contact: str) -> str:
    return contact.split("/")[0].lower()


def draw_hunting(results, figs) -> dict[str, str]:
    """Draw each contact's bifurcation diagram and ramp into ``figs`` (:mod:`railhunt.io.nonlinear`).

    Parameters
    ----------
    results : sequence of ContactHunting
        The computed hunting (:func:`railhunt.reproduction.hunting.gather_hunting`); a contact without
        a continuation gets only its ramp.
    figs : pathlib.Path
        Folder of the report's figures (PNG and SVG).

    Returns
    -------
    dict
        The stem of each figure drawn -> its caption.
    """
    from railhunt.io.nonlinear import plot_bifurcation, plot_ramp

    out = {}
    for h in results:
        what = f"coach17, {h.contact}, SHE creep, mu = 0.3"
        if h.continuation is not None:
            stem = f"bifurcation_{_stem(h.contact)}"
            plot_bifurcation(h.continuation, figs / stem, f"{what}: stepped continuation")
            out[stem] = f"nonlinear hunting, {h.contact}: stepped continuation (stable cycles, centred, fold, Hopf)"
        r = h.ramp.settings
        stem = f"ramp_{_stem(h.contact)}"
        plot_ramp(h.ramp, figs / stem, f"{what}: deceleration ramp at {r['rate']:g} m/s^2")
        out[stem] = f"nonlinear hunting, {h.contact}: deceleration ramp from {r['vstart']:g} m/s at {r['rate']:g} m/s^2"
    return out
