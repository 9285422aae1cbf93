"""Text reports of the JSON results, as the command line prints them (one function per command's
result; the CLI only dispatches). Every function takes the result's JSON form."""
from __future__ import annotations

from pathlib import Path

from ..parameters import constants as C


def table(rows: list[list[str]], header: list[str]) -> str:
    """A right-aligned plain-text table."""
    widths = [max(len(str(r[i])) for r in rows + [header]) for i in range(len(header))]
    line = "  ".join(h.rjust(w) for h, w in zip(header, widths))
    out = [line, "-" * len(line)]
    out += ["  ".join(str(c).rjust(w) for c, w in zip(r, widths)) for r in rows]
    return "\n".join(out)


def loads(peak: dict, risk: float, subject: str, extra: list[str]) -> str:
    """The per-joint peak table, the T12/L1 risk line and ``extra`` lines."""
    rows = [[j, f"{v['Fz']:.0f}", f"{v['t_Fz'] * 1e3:.1f}", f"{v['Fx']:.0f}", f"{v['My']:.1f}"]
            for j, v in peak.items()]
    lines = [table(rows, ["joint", "Fz peak (N)", "t (ms)", "Fx peak (N)", "My peak (N m)"]),
             f"T12/L1 fracture risk ({subject}): {risk:.1%} at {peak['T12L1']['Fz']:.0f} N"]
    return "\n".join(lines + list(extra))


def seat_line(j: dict) -> list[str]:
    """The seat's response in one line (nothing for the rigid seat)."""
    s = j["seat"]
    if s["name"] == "rigid":
        return []
    line = f"seat {s['name']}: pan acceleration peak {s['pan_az_peak_mps2'] / C.GRAVITY:.1f} g"
    if "max_compression_m" in s:
        line += f", largest compression {s['max_compression_m'] * 1e2:.1f} cm"
    if "peak_seat_force_N" in s:
        line += f", element force peak {s['peak_seat_force_N']:.0f} N"
    if s["name"] == "stroking":
        line += f", stroke used {s['stroke_used_m'] * 1e2:.1f} cm, {s['energy_absorbed_J']:.0f} J absorbed"
    if s.get("bottomed"):
        line += " (bottomed out / end stop)"
    if "pan_az_note" in s:
        line += "; the limit load caps the absorber's force, not the bucket's acceleration"
    return [line]


def _injury_lines(j: dict) -> list[str]:
    faa = j["faa_25_562_lumbar"]
    return [f"DRIz: {j['DRIz']:.2f} (about 5 % risk at {C.DRI_5PCT:g}; AEP-55 limit {C.DRI_AEP55_LIMIT:g})",
            f"lumbar load peak (L5/S1): {j['lumbar_load_peak']:.0f} N, 14 CFR 25.562 limit "
            f"{C.FAA_LUMBAR_LIMIT:.0f} N: {'pass' if faa['pass'] else 'FAIL'}"]


def load_paths(block: dict) -> str:
    """The load-path table: per level, the axial load across the cut at that level's peak by path
    (N), and the joint's share of it."""
    paths = ("joint", "muscles", "tissue", "iap", "abdomen")
    rows = [[name, f"{v['at_peak']['t_ms']:.1f}", f"{v['at_peak']['total_N']:.0f}"]
            + [f"{v['at_peak'][f'{p}_N']:.0f}" for p in paths] + [f"{v['at_peak']['share']['joint']:.0%}"]
            for name, v in block.items()]
    return ("load paths at each level's peak (axial force across the cut, compression positive; N):\n"
            + table(rows, ["joint", "t (ms)", "total"] + list(paths) + ["joint share"]))


def _plot_lines(plot: "str | Path | None") -> list[str]:
    if not plot:
        return []
    from .load_paths import load_path_plot_file

    return [f"plot: {plot} (load paths: {load_path_plot_file(plot)})"]


def run(j: dict, plot: str | None = None) -> str:
    """``lumbar-fmu run``."""
    seat = j["seat"]["name"]
    where = "seat-pan" if seat == "rigid" else f"floor, {seat} seat,"
    p = j["pulse"]
    head = (f"{j['subject']}, activation {j['activation']}, {where} pulse {p['name']} "
            f"({p['peak_az_g']:.1f} g, {p['duration_s'] * 1e3:.0f} ms), "
            f"{j['duration_s'] * 1e3:.0f} ms at dt {j['dt_s'] * 1e6:.0f} us")
    extra = _injury_lines(j)
    if j["switches"]["iap"]:
        extra.append(f"intra-abdominal pressure: {j['iap']['static_Pa']:.0f} Pa at rest, peak "
                     f"{j['iap']['peak_Pa']:.0f} Pa")
    if j["switches"]["muscles"]:
        extra.append("muscle tension peaks (N): " + ", ".join(f"{g} {v['peak_N']:.0f}"
                                                              for g, v in j["muscles"].items()))
    extra += posture_lines(j)
    extra += seat_line(j) + [f"warning: {w}" for w in j["warnings"]] + [load_paths(j["load_paths"])]
    return head + "\n" + loads(j["peak"], j["risk"]["T12L1"], j["subject"], extra + _plot_lines(plot))


def posture_lines(j: dict) -> list[str]:
    """The backrest, the postural control and the shock dose of a run's JSON."""
    lines = []
    b, pc = j.get("backrest", {}), j.get("posture_control", {})
    if b:
        lines.append(f"backrest: peak {b['Fx_peak_N']:.0f} N on the torso" if b["on"] else "backrest: none")
    if pc:
        lines.append(f"postural control: on (kp {pc['kp_per_rad']:.2f}/rad, kd {pc['kd_s_per_rad']:.2f} s/rad, "
                     f"delay {pc['delay_s'] * 1e3:.0f} ms)" if pc["on"] else "postural control: off")
    d = j.get("dose")
    if d:
        lines.append(f"shock dose (ISO 2631-5, model forces): S_ed {d['Sed_MPa']:.3f} MPa at {d['level']} for "
                     f"{d['daily_exposure_h']:g} h a day of this run ({d['assessment']}; 0.5 low, 0.8 high), "
                     f"R {d['R']:.2f} ({d['R_assessment']})")
    return lines


def built(path: "str | Path") -> str:
    """What a file ``lumbar-fmu build`` wrote is, by its name."""
    name = Path(path).name
    if name.endswith("_fmi3.fmu"):
        return "FMI 3.0 co-simulation FMU" + (", seat and occupant in one monolithic solve"
                                               if name.startswith("LumbarSpine") and name != "LumbarSpine_fmi3.fmu"
                                               else "")
    if name.endswith(".ssp"):
        return "SSP 1.0 system package"
    if name == "OspSystemStructure.xml":
        return "OSP system structure"
    if name.startswith("LumbarSpine") and name != "LumbarSpine.fmu":
        return "FMI 2.0 co-simulation FMU, seat and occupant in one monolithic solve"
    return "FMI 2.0 co-simulation FMU"


def build(j: dict) -> str:
    """``lumbar-fmu build``."""
    width = max((len(f["path"]) for f in j["files"]), default=0)
    return "\n".join(f"wrote {f['path']:<{width}}  {f['what']}" for f in j["files"])


def cosim(j: dict) -> str:
    """``lumbar-fmu cosim``."""
    c = j["cosim"]
    via = ("OSP system structure" if c.get("system") != "ssp" else
           f"SSP {c['ssp']}" if c.get("ssp") else "SSP written for the pair")
    head = (f"libcosim ({via}): {c['seat_fmu']} + LumbarSpine.fmu, {j['subject']}, {j['activation']}, floor "
            f"pulse {j['pulse']['name']}; {c['steps']} steps of {c['step_s'] * 1e6:.0f} us in "
            f"{c['wall_s']:.2f} s ({c['realtime_factor']:.2f}x real time)")
    tail = [f"note: {n}" for n in j.get("notes", [])] + ([f"plot: {j['plot']}"] if j.get("plot") else [])
    return "\n".join([head, loads(j["peak"], j["risk"]["T12L1"], j["subject"], _injury_lines(j) + seat_line(j))]
                     + tail)


def compare_seats(j: dict) -> str:
    """``lumbar-fmu compare-seats``."""
    rows = [[r["seat"], f"{r['T12L1_Fz_peak_N']:.0f}", f"{r['risk_T12L1']:.1%}", f"{r['DRIz']:.1f}",
             f"{r['lumbar_load_peak_N']:.0f}", "pass" if r["faa_25_562_pass"] else "FAIL",
             f"{r['stroke_used_m'] * 100:.1f}", f"{r['max_seat_compression_m'] * 100:.1f}",
             "yes" if r["bottomed"] else "no"] for r in j["seats"]]
    out = [f"{j['subject']}, {j['activation']}, floor pulse {j['pulse']['name']} ({j['pulse']['description']})",
           table(rows, ["seat", "T12L1 peak (N)", "risk", "DRIz", "L5S1 peak (N)", "25.562",
                        "stroke (cm)", "compression (cm)", "bottomed"])]
    if j.get("plot"):
        out.append(f"plot: {j['plot']}")
    return "\n".join(out)


def sensitivity(j: dict) -> str:
    """``lumbar-fmu sensitivity``."""
    run_ = j["run"]
    out = [f"sensitivity: {j['cases']} LHS cases (seed {j['seed']}) of the {j['experiment']} experiment, "
           f"{run_['cases_run']} run now ({run_['cases_resumed']} found done) in {run_['wall_s']:.1f} s on "
           f"{run_['workers']} worker(s); results in {j['out']}"]
    for key in ("T12L1.Fz_peak", "L5S1.Fz_peak", "iap_peak"):
        top = sorted(((abs(d[key]["r"]), name, d[key]) for name, d in j["correlations"].items()
                      if d[key]["r"] == d[key]["r"]), key=lambda x: x[0], reverse=True)[:5]
        m = j["metamodel"][key]
        fit = (f"R2 {m['r2']:.3f}, adjusted {m['r2_adjusted']:.3f}, {m['dof']} dof" if m["dof"] > 0
               else f"R2 {m['r2']:.3f} meaningless: {m['n']} cases for {m['predictors']} variables, it "
                 f"needs more than {m['predictors'] + 1}")
        out.append(f"{key} (metamodel {fit}): " + ", ".join(
            f"{name} r={d['r']:+.2f} [{d['ci'][0]:+.2f}, {d['ci'][1]:+.2f}]" for _, name, d in top))
    for f in j["findings"].values():
        out.append(f"study finding ({f['study']}): {'reproduced' if f['reproduced'] else 'not reproduced'}; "
                   f"leading here {', '.join(f['leading_variables'])}")
    return "\n".join(out)


def sweep(info: dict, out_dir: str) -> str:
    """``lumbar-fmu sweep``."""
    out = [f"sweep: {info['cases']} cases, {info['cases_run']} run now ({info['cases_resumed']} found "
           f"done) in {info['wall_s']:.1f} s on {info['workers']} worker(s): {out_dir}/results.parquet"]
    if info.get("plot"):
        out.append(f"plot: {info['plot']}")
    return "\n".join(out)


def weibayes(j: dict) -> str:
    """``lumbar-fmu weibayes``."""
    inc = j["incidence"]
    rows = [[k, f"{c['shape']:.3f}", f"{c['scale_N']:.0f}", f"{c['ci95_N'][0]:.0f}-{c['ci95_N'][1]:.0f}",
             f"{c['tetanic_T12L1_N']:.0f}", f"{c['study_scale_N']:.0f}", f"{c['difference_pct']:+.1f} %"]
            for k, c in j["curves"].items()]
    return "\n".join([
        f"convulsive therapy, thoracic/thoracolumbar fractures: men {inc['male']['fractured']}/"
        f"{inc['male']['n']}, women {inc['female']['fractured']}/{inc['female']['n']} "
        f"(lumbar fractures {inc['all']['lumbar_fractures']})",
        table(rows, ["curve", "shape", "scale (N)", "95 % CI", "tetanic F (N)", "study (N)", "difference"]),
        j["method"]] + _strength_lines(j))


def _strength_lines(j: dict) -> list[str]:
    """The tetanus strength behind the curves: per group, and what the study's scales imply."""
    out = []
    for subject, st in j.get("strength", {}).items():
        rows = [[g, f"{v['pcsa_cm2_per_side']:.2f}", f"{v['F0_N']:.0f}", f"{v['tetanus_N']:.0f}", v["source"]]
                for g, v in st["groups"].items()]
        p = st["T12L1_paths_N"]
        out += ["", f"tetanus strength, {subject} (supine, all groups fully active): F0 = PCSA x 0.5 MPa, "
                    f"sum {st['sum_F0_N']:.0f} N",
                table(rows, ["group", "PCSA (cm2/side)", "F0 (N)", "tetanus (N)", "PCSA source"]),
                f"T12/L1 at tetanus: joint {p['joint']:.0f} N = strands' pull across it {-p['muscles']:.0f} N "
                f"- IAP {p['iap']:.0f} N ({st['iap_Pa'] / 1e3:.1f} kPa) - passive tissue {p['tissue']:.0f} N"
                f" - abdomen {p['abdomen']:.0f} N"]
    lo, hi = j.get("pcsa_sf_range", (float("nan"),) * 2)
    gaps = [f"{k}: {c['implied_tetanic_T12L1_N']:.0f} N (x{c['pcsa_factor_needed']:.2f})"
            for k, c in j["curves"].items() if "implied_tetanic_T12L1_N" in c]
    if gaps:
        factors = [c["pcsa_factor_needed"] for c in j["curves"].values() if "pcsa_factor_needed" in c]
        inside = sum(lo <= f <= hi for f in factors)
        out += ["", "the study's scales imply tetanic T12/L1 forces of " + ", ".join(gaps)
                + f" (the factor on this model's force); {len(factors) - inside} of {len(factors)} lie outside "
                f"the study's PCSASF range [{lo:g}, {hi:g}]: no PCSA is scaled to close the gap (docs/validation.md)"]
    return out


def seats(items: dict) -> str:
    """``lumbar-fmu seats``."""
    out = []
    for k, params in items.items():
        out.append(f"{k}:")
        for p in params:
            note = " (design occupant + pan)" if p.get("derived") else ""
            out.append(f"  {p['name']:24s} {p['value']:<10.5g} {p['unit']:6s} [{p['low']:g}, {p['high']:g}]  "
                       f"{p['source']}{note}")
    return "\n".join(out)


def experiment(j: dict, plot: str | None = None) -> str:
    """``lumbar-fmu experiment sacral-displacement``."""
    preload = (f"; the full model from its gravity preload (T12/L1 {j['preload']['T12L1_Fz_N']:.0f} N at rest)"
               if j["preload"]["gravity"] else "")
    head = (f"potted spine, {j['subject']}, activation {j['activation']}, case {j['case']}: sacral displacement "
            f"D = {j['peak_displacement_mm']:.3f} mm (sin^2 pulse, 24 ms){preload}")
    extra = ([f"strain energy at the T12/L1 peak: {j['energy_at_peak_J']:.2f} J"]
             + ([f"study targets: {j['targets']}"] if j["targets"] else []) + [load_paths(j["load_paths"])]
             + _plot_lines(plot))
    return head + "\n" + loads(j["peak"], j["risk"]["T12L1"], j["subject"], extra)


def optimisation(j: dict) -> str:
    """``lumbar-fmu optimise-activation``."""
    rows = [[g, f"{v:.4f}", f"{j['muscle_force_N'][g]:.0f}"] for g, v in j["activations"].items()]
    c = j["constraints"]
    return "\n".join([
        f"optimised {j['state']} state, {j['subject']} (standing, sacrum fixed, gravity, IAP baseline "
        f"{j['iap_Pa'] - j['iap_change_Pa']:.0f} Pa): {j['message']}, {j['evaluations']} equilibria",
        table(rows, ["group", "activation", "tension (N)"]),
        f"T12/L1 compression {j['T12L1_compression_N']:.0f} N (limit {c['T12L1_limit_N']:.0f} N); torso CG "
        f"AP displacement {j['torso_dx_mm']:.2f} mm (limit {c['torso_dx_limit_mm']:g} mm); IAP "
        f"{j['iap_Pa']:.0f} Pa ({j['iap_change_Pa']:+.0f} Pa from the baseline)"])


def pulses(items: list[dict]) -> str:
    """``lumbar-fmu pulses``."""
    rows = [[p["name"], f"{p['peak_az_g']:.1f}", f"{p['duration_s'] * 1e3:.0f}",
             f"{p['delta_v_mps']:.2f}", p["description"]] for p in items]
    return (table(rows, ["name", "peak az (g)", "ms", "dv (m/s)", "what it is"])
            + "\n\nparametric: halfsine:<g>g:<ms>ms, triangle:<g>g:<rise_ms>ms:<ms>ms; or a CSV "
              "file with a header time,az (s, m/s2; --units g)")


def demo(j: dict) -> str:
    """``lumbar-fmu demo``."""
    p = j["pulse"]
    head = (f"built {j['fmu']} ({j['build_s']:.1f} s); ran it in fmpy on {p['name']} ({p['description']}; "
            f"{p['source']}) in {j['fmpy_wall_s']:.2f} s")
    return head + "\n" + loads(j["peak"], j["risk"]["T12L1"], j["subject"],
                               _injury_lines(j) + [f"plot: {j['plot']}", f"summary: {j['json']}"])


def validation(j: dict) -> str:
    """``lumbar-fmu validate``."""
    rows = [[r["name"], f"{r['model']:.4g}", f"{r['reference']:.4g}", r["unit"],
             f"{r['tolerance']:.1%}" if r["relative"] else f"+/-{r['tolerance']:g}", "pass" if r["pass"] else "FAIL"]
            for r in j["cases"]]
    n = sum(r["pass"] for r in j["cases"])
    tail = [f"report: {j['report']}"] if j.get("report") else []
    return "\n".join([table(rows, ["case", "model", "study", "unit", "tolerance", "result"]),
                      f"{n} of {len(rows)} cases within tolerance ({j['wall_s']:.0f} s)"] + tail)
