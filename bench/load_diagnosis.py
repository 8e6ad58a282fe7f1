#!/usr/bin/env python3
"""The load-level diagnosis of docs/validation.md ("Why the paper targets are missed"): each
candidate cause isolated as a scenario change, run with `icedem run`, and its effect on
both targets of docs/model.md §6 measured.

  bench/load_diagnosis.py ICEDEM [--impacts-only | --moored-only] [--seeds 21,22,23]
                          [--duration 3000] [--only NAME,...] [--jobs 2]

Impact rows: the `timco` preset at E = 1, 10 and 100 MPa, the fitted coefficient a of
F = a E_k^0.532 (exponent held) and its growth per decade of E. Moored rows: the
`kulluk` preset at 20% and 90% cover, the maximum global ice load (and floater offset)
over `--seeds`, as the median and the range. Every row is a set of scenario fields, so
any row can be repeated with `icedem run` on the printed patch. Prints a Markdown
table (and the patches) on standard output.
"""
import argparse
import concurrent.futures
import copy
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

# The paper's numbers, from `icedem validate --list-references` (validation/references.json,
# the one table): E (Pa) -> a, and cover -> (lo, hi) of the maximum global ice load, MN.
PAPER_A = {}
PAPER_PEAK_MN = {}


def load_references(icedem):
    proc = subprocess.run([icedem, "validate", "--list-references"], check=True,
                          capture_output=True, text=True)
    ref = json.loads(proc.stdout)
    for m in ref["impact"]["moduli"]:
        PAPER_A[m["elastic_modulus_pa"]] = m["paper_coefficient"]
    for c in ref["peaks"]["cases"]:
        PAPER_PEAK_MN[c["concentration"]] = tuple(v * 1e-6 for v in c["paper_band_n"])
    return ref

# The changes tried on both the impact and the moored scenarios, one patch each; a row
# names it with what it isolates in that scenario (shared() below).
SHARED_PATCHES = {
    "pressure cap off": {"contact": {"pressure_cap": False}},
    "time step factor 0.1": {"numerics": {"time_step_factor": 0.1}},
    "restitution 0.5": {"contact": {"restitution": 0.5}},
    "wall length scale centroid": {"contact": {"wall_length_scale": "centroid"}},
    "structure length scale half_space": {"contact": {"structure_length_scale": "half_space"}},
    "damping normal_velocity": {"contact": {"damping": "normal_velocity"}},
}


def shared(name, what):
    return (name, what, SHARED_PATCHES[name])


# name, what it isolates, patch applied to the impact scenario (None: not an impact row)
IMPACT_ROWS = [
    ("defaults", "as shipped", {}),
    ("orientation random", "headings drawn at random", {"impact": {"orientation": "random"}}),
    ("orientation mixed", "each impact edge or random", {"impact": {"orientation": "mixed"}}),
    shared("pressure cap off", "Eq. 7 not applied"),
    ("start gap 0", "the first contact at a step's start", {"impact": {"start_gap_fraction": 0.0}}),
    ("start gap 0.1", "a tenth of the floe's size to fly", {"impact": {"start_gap_fraction": 0.1}}),
    ("energy 1e-6..1e-2 GJ", "the energies of field floes", {
        "impact": {"min_energy_gj": 1e-6, "max_energy_gj": 1e-2}}),
    ("energy 1e-9..1 GJ", "upper energies only", {
        "impact": {"min_energy_gj": 1e-9, "max_energy_gj": 1.0}}),
    ("field floes", "sizes 30-80 m, 0.5-4 m thick, 0.1-1 m/s (field floes of the paper's range)", {
        "impact": {"min_size_m": 30.0, "max_size_m": 80.0, "min_thickness_m": 0.5,
                   "max_thickness_m": 4.0, "min_speed_m_s": 0.1, "max_speed_m_s": 1.0}}),
    ("field floes at random", "the same, random headings", {
        "impact": {"orientation": "random", "min_size_m": 30.0, "max_size_m": 80.0,
                   "min_thickness_m": 0.5, "max_thickness_m": 4.0, "min_speed_m_s": 0.1,
                   "max_speed_m_s": 1.0}}),
    ("kulluk field 20%", "the kulluk floes: 1 m, 0.5 m/s, its size distribution (see below)",
     ("kulluk field", 0.2, "edge")),
    ("kulluk field 90%", "the same from the 90% field", ("kulluk field", 0.9, "edge")),
    ("kulluk field 90% at random", "the same, random headings", ("kulluk field", 0.9, "random")),
    ("thickness 1 m", "one thickness", {"impact": {"min_thickness_m": 1.0, "max_thickness_m": 1.0}}),
    shared("time step factor 0.1", "dt = 0.1 pi sqrt(m/Eh) (docs/model.md §7)"),
    shared("restitution 0.5", "less damping (zeta_n 0.22)"),
    shared("wall length scale centroid", "Eq. 3 with the wall's centroid, not l = 4 r_floe"),
    shared("structure length scale half_space", "l = 4 r_floe against a structure (no wall here)"),
    shared("damping normal_velocity", "2 zeta_n sqrt(k_n m*) v_n, k_n = E h l_c / l"),
    ("drive current", "held speed: a current of the floe's speed pushes through the contact", {
        "impact": {"drive": "current"}}),
    ("drive current at random", "the same, random headings", {
        "impact": {"drive": "current", "orientation": "random"}}),
    ("kulluk field 90% drive current", "the kulluk floes, held speed",
     ("kulluk field", 0.9, "edge", "current")),
]

MOORED_ROWS = [
    ("defaults", "as shipped", {}),
    shared("time step factor 0.1", "dt = 0.1 pi sqrt(m/Eh)"),
    ("sheltering none", "full form drag in the pack", {"water": {"sheltering": "none"}}),
    shared("pressure cap off", "Eq. 7 not applied"),
    ("added mass 0", "C_m = 0", {"water": {"added_mass": 0.0}}),
    ("floater 128-gon", "a finer outline", {"floater": {"vertices": 128}}),
    shared("restitution 0.5", "less damping"),
    shared("wall length scale centroid", "Eq. 3 with a wall's centroid (no wall here)"),
    shared("structure length scale half_space", "l = 4 r_floe against the floater"),
    shared("damping normal_velocity", "2 zeta_n sqrt(k_n m*) v_n, k_n = E h l_c / l"),
    ("mooring fixed", "the floater held still: no give on its mooring", {"mooring": {"mode": "fixed"}}),
    ("modulus 10 MPa", "sensitivity only, not a reading", {"contact": {"elastic_modulus_pa": 1e7}}),
]


def merge(base, patch):
    out = copy.deepcopy(base)
    for key, value in patch.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def run(icedem, scenario):
    with tempfile.TemporaryDirectory(prefix="icedem-diag-") as tmp:
        path = os.path.join(tmp, "s.json")
        with open(path, "w") as f:
            json.dump(scenario, f)
        out = os.path.join(tmp, "out")
        proc = subprocess.run([icedem, "run", path, "--out", out, "--no-limits"],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            return {"error": proc.stderr.strip().splitlines()[-1:]}
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)


FIELD_SAMPLES = {}  # concentration -> (patch, description), filled by field_sample()


def field_sample(icedem, concentration, seed=21):
    """The impact sample of the kulluk field's own floes: the field's one thickness, its
    drift speed, and energies log-uniform over the range whose log has the field's mean
    and spread (a log-uniform over [mu - sqrt(3) s, mu + sqrt(3) s] has mean mu and
    standard deviation s). The field's sizes come from its size histogram (bin centres,
    seed 21); the energy of a floe of size D is 0.5 rho h k D^2 v^2, k = the field's mean
    floe area over its mean D^2 (the energy fixes the size, as in the impact protocol)."""
    if concentration in FIELD_SAMPLES:
        return FIELD_SAMPLES[concentration]
    s = {"type": "moored", "preset": "kulluk", "duration_s": 0.5, "seed": seed,
         "ice": {"concentration": concentration}, "output": {"interval_s": 0.5, "frames": 0}}
    summary = run(icedem, s)
    field = summary["ice_field"]
    sizes, counts = [], []
    for b in field["size_histogram"]:
        sizes.append(0.5 * (b["lo_m"] + b["hi_m"]))
        counts.append(b["count"])
    n = sum(counts)
    mu = sum(c * math.log(d) for d, c in zip(sizes, counts)) / n
    sd = math.sqrt(sum(c * (math.log(d) - mu) ** 2 for d, c in zip(sizes, counts)) / n)
    mean_d2 = sum(c * d * d for d, c in zip(sizes, counts)) / n
    length, width, thick, rho, v = 1560.0, 1180.0, 1.0, 920.0, 0.5  # the kulluk preset's
    mean_area = field["concentration"] * length * width / field["floes"]
    k = mean_area / mean_d2
    d_lo, d_hi = math.exp(mu - math.sqrt(3.0) * sd), math.exp(mu + math.sqrt(3.0) * sd)
    energy = lambda d: 0.5 * rho * thick * k * d * d * v * v * 1e-9
    patch = {"impact": {"min_thickness_m": thick, "max_thickness_m": thick,
                        "min_speed_m_s": v, "max_speed_m_s": v,
                        "min_energy_gj": energy(d_lo), "max_energy_gj": energy(d_hi)}}
    desc = (f"{int(concentration * 100)}% field (seed {seed}): {field['floes']} floes, sizes "
            f"{field['min_floe_size_m']:.1f}-{field['max_floe_size_m']:.1f} m, mean "
            f"{field['mean_floe_size_m']:.1f} m, ln D mean {mu:.3f} sd {sd:.3f}, area / D^2 "
            f"{k:.3f}; impact energies {energy(d_lo):.3g}-{energy(d_hi):.3g} GJ "
            f"(sizes {d_lo:.1f}-{d_hi:.1f} m)")
    FIELD_SAMPLES[concentration] = (patch, desc)
    return patch, desc


def resolve(icedem, patch):
    if isinstance(patch, tuple):  # ("kulluk field", concentration, orientation[, drive])
        base, _ = field_sample(icedem, patch[1])
        extra = {"impact": {"orientation": patch[2]}}
        if len(patch) > 3:
            extra["impact"]["drive"] = patch[3]
        return merge(base, extra)
    return patch


def impact_row(icedem, patch, pool):
    base = {"type": "impact", "preset": "timco"}
    futures = {}
    for modulus in PAPER_A:
        s = merge(merge(base, patch), {"contact": {"elastic_modulus_pa": modulus}})
        futures[modulus] = pool.submit(run, icedem, s)
    a = {}
    for modulus, fut in futures.items():
        summary = fut.result()
        if "error" in summary:
            return None, summary["error"]
        a[modulus] = summary["impact"]["coefficient"]
    return a, None


def moored_row(icedem, patch, seeds, duration, pool):
    cells = {}
    for c in PAPER_PEAK_MN:
        futs = []
        for seed in seeds:
            s = merge({"type": "moored", "preset": "kulluk", "duration_s": duration, "seed": seed,
                       "ice": {"concentration": c}, "output": {"interval_s": 1.0, "frames": 0}},
                      patch)
            futs.append(pool.submit(run, icedem, s))
        peaks, offsets = [], []
        for fut in futs:
            summary = fut.result()
            if "error" in summary:
                return None, summary["error"]
            peaks.append(summary["ice_load"]["max_n"] * 1e-6)
            offsets.append(summary["offset"]["max_m"])
        cells[c] = (peaks, offsets)
    return cells, None


def fmt_range(values, digits=2):
    med = statistics.median(values)
    return f"{med:.{digits}f} ({min(values):.{digits}f}-{max(values):.{digits}f})"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("icedem")
    ap.add_argument("--impacts-only", action="store_true")
    ap.add_argument("--moored-only", action="store_true")
    ap.add_argument("--seeds", default="", help="default: the validation's peak seeds")
    ap.add_argument("--duration", type=float, default=3000.0)
    ap.add_argument("--only", default="")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()
    ref = load_references(args.icedem)
    only = set(filter(None, args.only.split(",")))
    seeds = [int(x) for x in args.seeds.split(",")] if args.seeds else ref["peaks"]["seeds"]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        if not args.moored_only:
            print("| impact row | isolates | a at 1 MPa | 10 MPa | 100 MPa | growth per decade |")
            print("|---|---|---|---|---|---|")
            pa = list(PAPER_A.values())
            growths = ", ".join(f"x{hi / lo:.2f}" for lo, hi in zip(pa, pa[1:]))
            print("| paper (Fig. 6) | | " + " | ".join(f"{v:g}" for v in pa) + f" | {growths} |")
            for name, what, patch in IMPACT_ROWS:
                if only and name not in only:
                    continue
                patch = resolve(args.icedem, patch)
                a, err = impact_row(args.icedem, patch, pool)
                if a is None:
                    print(f"| {name} | {what} | error: {err} | | | |")
                    continue
                g1, g2 = a[1e7] / a[1e6], a[1e8] / a[1e7]
                print(f"| {name} | {what} | {a[1e6]:.1f} | {a[1e7]:.1f} | {a[1e8]:.1f} | "
                      f"x{g1:.2f}, x{g2:.2f} |", flush=True)
            print()
        if not args.impacts_only:
            print(f"| moored row | isolates | max ice load 20%, MN | 90%, MN | "
                  f"max offset 20%, m | 90%, m |")
            print("|---|---|---|---|---|---|")
            bands = " | ".join(f"{lo:g}-{hi:g}" for lo, hi in PAPER_PEAK_MN.values())
            print(f"| paper (Fig. 15) | | {bands} | ~0.2 | ~0.4 |")
            for name, what, patch in MOORED_ROWS:
                if only and name not in only:
                    continue
                cells, err = moored_row(args.icedem, patch, seeds, args.duration, pool)
                if cells is None:
                    print(f"| {name} | {what} | error: {err} | | | |")
                    continue
                print(f"| {name} | {what} | {fmt_range(cells[0.2][0])} | "
                      f"{fmt_range(cells[0.9][0])} | {fmt_range(cells[0.2][1])} | "
                      f"{fmt_range(cells[0.9][1])} |", flush=True)
            print()
    print("Patches (merged into the row's scenario):")
    for name, _, patch in IMPACT_ROWS + MOORED_ROWS:
        if not only or name in only:
            if isinstance(patch, tuple) and args.moored_only:
                continue
            print(f"- {name}: `{json.dumps(resolve(args.icedem, patch))}`")
    for _, desc in FIELD_SAMPLES.values():
        print(f"- kulluk {desc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
