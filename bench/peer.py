#!/usr/bin/env python3
"""tdk beside LIGGGHTS-PUBLIC on one study file (examples/dem_peer_bed.toml by default).

  python3 bench/peer.py physics [--steps 1000] [--write]   same physics: energies, contacts, floor force
  python3 bench/peer.py speed [--steps 2000] [--repeats 3] speed: both codes interleaved, 1 and 2 threads
  python3 bench/peer.py scaling [--steps 2000]              what two cores give: 1 thread, 2 threads, and
                                                           two 1-thread runs at once, for both codes
  python3 bench/peer.py deck --out DIR                     the generated LIGGGHTS deck and data file

--study examples/dem_peer_bed_eepa.toml runs the same bed with EEPA against LIGGGHTS's `model edinburgh`
(its properties from the study's EEPA keys; docs/dem-models.md maps them and says where the codes differ).

The LIGGGHTS input deck and data file are generated from the study (materials, the one material
pair, walls, time step, skin, gravity, particles), so both codes always run the same case. Without a
`liggghts` (or `lmp_*`) binary on PATH both commands print a note and exit 0 (skipped).

`physics` runs both codes from rest for --steps steps and compares, at every half of the run
(steps 500 and 1000 by default), the translational and rotational kinetic energy, the particle–particle
contacts per particle (geometric: centre distance below the radius sum, in both codes) and the floor's
normal force averaged over the steps since the previous sample. --write puts the table into
bench/results/dem.md between its "peer-physics" markers.

`speed` runs `tdk dem bench STUDY` and LIGGGHTS on the generated deck in turn, --repeats times each,
on 1 thread (1 MPI rank) and 2, and prints particle-steps per second, the medians and their ratio.
With --own it also times tdk on the study without its `conventions` line (tdk's own definitions).

`scaling` bounds the gain of a second thread: beside 1 and 2 threads it runs two independent
1-thread copies at once. Their summed throughput is what the two cores deliver to two streams
with no sharing at all; a 2-thread run cannot beat it.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_STUDY = os.path.join(ROOT, "examples", "dem_peer_bed.toml")
RESULTS = os.path.join(ROOT, "bench", "results", "dem.md")
# The settled peer bed's mean overlap (m): its step-0 elastic energy in tdk, 2.94e-6 J, over its 46,173 contacts
# (44,075 pairs, 2,098 with walls), as Hertz energies 0.4 k1 d^2.5 (k1 = (4/3) E* sqrt(R*)). Sets the restitution
# LIGGGHTS's edinburgh model is given (Case.edinburgh_restitution).
EEPA_REFERENCE_OVERLAP_M = 1.44e-6
BEGIN, END = "<!-- peer-physics: begin (bench/peer.py physics --write) -->", "<!-- peer-physics: end -->"


def find_liggghts():
    for name in ("liggghts", "lmp_auto", "lmp_fedora", "lmp_ubuntu", "lmp_mpi"):
        p = shutil.which(name)
        if p:
            return p
    return None


def find_tdk():
    env = os.environ.get("TDK")
    if env:
        return env
    for rel in ("build/ci/apps/tdk/tdk", "build/release/apps/tdk/tdk", "build/bench/apps/tdk/tdk", "build/debug/apps/tdk/tdk"):
        p = os.path.join(ROOT, rel)
        if os.path.exists(p):
            return p
    return shutil.which("tdk")


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


# ---------------------------------------------------------------- the case, read from the study
class Case:
    """What the LIGGGHTS deck needs from a tdk study (one material, one pair, axis-aligned walls)."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        with open(self.path, "rb") as f:
            self.toml = tomllib.load(f)
        dem = self.toml["dem"]
        base = os.path.dirname(self.path)
        if len(dem["material"]) != 1 or len(dem["pair"]) != 1:
            sys.exit(f"{path}: the peer deck supports one material and one pair")
        self.mat = dem["material"][0]
        self.pair = dem["pair"][0]
        if self.pair.get("normal", "hertz") not in ("hertz", "eepa") or self.pair.get("rolling", "none") not in ("none", "cdt"):
            sys.exit(f"{path}: the peer deck supports normal = \"hertz\" or \"eepa\" with rolling = \"none\" or \"cdt\"")
        if self.pair.get("normal") == "eepa" and (float(self.pair.get("slope_exponent", 1.5)) != 1.5 or "k1_N_per_m_n" in self.pair
                                                  or float(self.pair.get("tangential_stiffness_multiplier", 1)) != 1):
            sys.exit(f"{path}: the peer deck supports EEPA with slope_exponent 1.5 and k1 from E* (LIGGGHTS's k1 = (4/3) E* sqrt(R*))")
        self.dt = float(dem["time_step_s"])
        self.skin = float(dem["skin_mm"]) * 1e-3
        self.lo = [v * 1e-3 for v in dem["domain_min_mm"]]
        self.hi = [v * 1e-3 for v in dem["domain_max_mm"]]
        g = dem.get("gravity_m_per_s2", [0, 0, -9.81])
        self.g = math.sqrt(sum(c * c for c in g))
        self.gdir = [c / self.g for c in g] if self.g > 0 else [0, 0, -1]
        self.walls = []
        for w in dem.get("wall", []):
            n = w["normal"]
            axis = [k for k in range(3) if n[k] != 0]
            if len(axis) != 1 or any(k in w for k in ("velocity_m_per_s", "amplitude_mm", "segment", "motion_table")):
                sys.exit(f"{path}: wall '{w['name']}': the peer deck supports fixed axis-aligned planes only")
            self.walls.append((w["name"], "xyz"[axis[0]], w["point_mm"][axis[0]] * 1e-3))
        parts = dem["particles"]
        if len(parts) != 1 or parts[0]["kind"] != "csv":
            sys.exit(f"{path}: the peer deck supports one [[dem.particles]] table of kind \"csv\"")
        self.csv = os.path.join(base, parts[0]["file"])
        self.floor = next((w for w in self.walls if w[1] == "z" and w[2] <= self.lo[2] + 1e-12), None)

    def write_deck(self, out_dir, floor_every=None, clear_opened=False):
        """bed.data and in.peer in out_dir. With floor_every, the deck also averages the floor force.
        clear_opened: contact_distance_factor 1.01, so that LIGGGHTS clears the history of a contact in
        the step it opens (with 1, its default, the history is kept until the next list build)."""
        with open(self.csv) as f:
            rows = list(csv.DictReader(f))
        rho = float(self.mat["density_kg_per_m3"])
        with open(os.path.join(out_dir, "bed.data"), "w") as f:
            f.write(f"spheres of {os.path.basename(self.path)}\n\n{len(rows)} atoms\n1 atom types\n\n")
            for k, a in enumerate("xyz"):
                f.write(f"{self.lo[k]!r} {self.hi[k]!r} {a}lo {a}hi\n")
            f.write("\nAtoms\n\n")
            for k, r in enumerate(rows):  # atom-ID atom-type diameter density x y z
                f.write(f"{k + 1} 1 {2 * float(r['radius_m'])!r} {rho!r} {r['x_m']} {r['y_m']} {r['z_m']}\n")
        p = self.pair
        rolling = p.get("rolling", "none") == "cdt"
        eepa = p.get("normal", "hertz") == "eepa"
        model = f"model {'edinburgh' if eepa else 'hertz'} tangential history" + (" rolling_friction cdt" if rolling else "")
        lines = [
            f"# generated by bench/peer.py from {os.path.basename(self.path)}",
            "atom_style granular", "atom_modify map array", "boundary f f f", "newton off",
            "communicate single vel yes", "units si", "processors * * 1", "read_data bed.data",
            f"neighbor {self.skin!r} bin", "neigh_modify delay 0" + (" contact_distance_factor 1.01" if clear_opened else ""),
            f"fix m1 all property/global youngsModulus peratomtype {float(self.mat['youngs_modulus_MPa']) * 1e6!r}",
            f"fix m2 all property/global poissonsRatio peratomtype {float(self.mat['poisson_ratio'])!r}",
            f"fix m3 all property/global coefficientRestitution peratomtypepair 1 {float(p['restitution'])!r}",
            f"fix m4 all property/global coefficientFriction peratomtypepair 1 {float(p.get('friction', 0.5))!r}",
        ]
        if rolling:
            lines.append(f"fix m5 all property/global coefficientRollingFriction peratomtypepair 1 {float(p['rolling_friction'])!r}")
        if eepa:
            # The properties normal_model_edinburgh.h registers, from tdk's EEPA keys (docs/dem-models.md):
            # k2/k1 = 1/(1 - plasticity ratio); exponents n and chi; the constant pull-off force f0 (both codes
            # add it to the normal force, < 0 attracts); the surface energy. The adhesion-stiffness
            # coefficient is read only with the model's fixKc option (off): required, unused.
            lam = float(p.get("plasticity_ratio", 0.5))
            lines[lines.index(next(l for l in lines if "coefficientRestitution" in l))] = (
                f"fix m3 all property/global coefficientRestitution peratomtypepair 1 {self.edinburgh_restitution(rows)!r}")
            lines += [
                f"fix m6 all property/global UnloadingStiffness peratomtypepair 1 {1.0 / (1.0 - lam)!r}",
                f"fix m7 all property/global overlapExponent scalar {float(p.get('slope_exponent', 1.5))!r}",
                f"fix m8 all property/global adhesionExponent scalar {float(p.get('tensile_exponent', 1.5))!r}",
                f"fix m9 all property/global pullOffForce peratomtypepair 1 {float(p.get('constant_pull_off_force_N', 0.0))!r}",
                f"fix m10 all property/global surfaceEnergy peratomtypepair 1 {float(p.get('surface_energy_J_per_m2', 0.0))!r}",
                "fix m11 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.0",
            ]
        lines += [f"pair_style gran {model}", "pair_coeff * *"]
        for k, (name, axis, at) in enumerate(self.walls):
            store = " store_force yes" if floor_every and self.floor and name == self.floor[0] else ""
            lines.append(f"fix w{k} all wall/gran {model} primitive type 1 {axis}plane {at!r}{store}")
        lines += [f"fix gravi all gravity {self.g!r} vector {self.gdir[0]!r} {self.gdir[1]!r} {self.gdir[2]!r}",
                  f"timestep {self.dt!r}", "fix integr all nve/sphere",
                  # contact/atom counts centre distances below the radius sum (contact/atom/gran also counts
                  # pairs whose contact flag survives their separation until the next list build).
                  "compute cg all contact/atom", "compute cgave all reduce ave c_cg",
                  "compute rke all erotate/sphere"]
        cols = "step atoms ke c_rke c_cgave"
        if floor_every and self.floor:
            k = [w[0] for w in self.walls].index(self.floor[0])
            lines += [f"compute ff all reduce sum f_force_w{k}[3]",
                      f"fix ffm all ave/time 1 {floor_every} {floor_every} c_ff"]
            cols += " f_ffm"
        lines += [f"thermo_style custom {cols}", "thermo ${nthermo}",
                  "thermo_modify lost ignore norm no format float %.12g", "run ${nsteps}"]
        with open(os.path.join(out_dir, "in.peer"), "w") as f:
            f.write("\n".join(lines) + "\n")

    def edinburgh_restitution(self, rows):
        """The restitution to give LIGGGHTS's `model edinburgh` so that its normal dashpot equals tdk's EEPA dashpot
        (Hertz-Mindlin's, 2 sqrt(5/6) |beta| sqrt(S m*), S = 2 E* sqrt(R* d) on loading) at the bed's mean overlap.
        normal_model_edinburgh.h uses gamma = sqrt(4 m* k1 / (1 + (pi / ln e)^2)) with k1 = (4/3) E* sqrt(R*) in
        N/m^1.5, which has no overlap in it: with the study's e = 0.3 it is about 16 times tdk's dashpot on this bed,
        close enough to the explicit scheme's limit that the settled bed heats up (LIGGGHTS's kinetic energy grows a
        thousandfold in 200 steps). Equal monodisperse spheres: R* = r/2, m* = m/2."""
        e = float(self.pair["restitution"])
        nu, young = float(self.mat["poisson_ratio"]), float(self.mat["youngs_modulus_MPa"]) * 1e6
        e_star = young / (2.0 * (1.0 - nu * nu))
        r = float(rows[0]["radius_m"])
        r_eff = r / 2.0
        m_eff = float(self.mat["density_kg_per_m3"]) * 4.0 / 3.0 * math.pi * r ** 3 / 2.0
        beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
        s_n = 2.0 * e_star * math.sqrt(r_eff * EEPA_REFERENCE_OVERLAP_M)
        c_tdk = 2.0 * math.sqrt(5.0 / 6.0) * abs(beta) * math.sqrt(s_n * m_eff)
        k1 = 4.0 / 3.0 * e_star * math.sqrt(r_eff)
        # gamma^2 (1 + (pi/ln e_L)^2) = 4 m* k1
        ratio = 4.0 * m_eff * k1 / (c_tdk * c_tdk) - 1.0
        return math.exp(-math.pi / math.sqrt(ratio))

    def write_tdk_study(self, out_dir, steps, record_every):
        """A copy of the study for `tdk dem run`: the same model and particles, only the run length and
        the record interval changed (and the particle file made absolute)."""
        text = open(self.path).read()
        text = re.sub(r"(?m)^duration_s\s*=.*$", f"duration_s = {steps * self.dt!r}", text)
        text = re.sub(r"(?m)^record_interval_s\s*=.*$", f"record_interval_s = {record_every * self.dt!r}", text)
        text = re.sub(r'(?m)^file\s*=\s*"[^"]*"', f'file = "{self.csv}"', text)
        path = os.path.join(out_dir, "study.toml")
        with open(path, "w") as f:
            f.write(text)
        return path


def run_liggghts(lig, deck_dir, steps, nthermo, ranks):
    cmd = [lig, "-in", "in.peer", "-var", "nsteps", str(steps), "-var", "nthermo", str(nthermo), "-log", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    r = subprocess.run(cmd, cwd=deck_dir, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"liggghts failed ({r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    out = r.stdout
    head = re.search(r"^\s*Step\s+Atoms.*$", out, re.M)
    rows = {}
    for line in out[head.end():].lstrip("\n").splitlines():
        f = line.split()
        if not f or not re.fullmatch(r"\d+", f[0]):
            break
        rows[int(f[0])] = [float(x) for x in f[2:]]
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+)", out).group(1))
    return rows, loop


def binaries(what):
    """(liggghts, tdk); liggghts None (after a note) when it is not installed: the caller skips."""
    lig, tdk = find_liggghts(), find_tdk()
    if not lig:
        print(f"peer {what}: skipped (no liggghts binary on PATH; Debian: apt-get install liggghts)")
        return None, None
    if not tdk:
        sys.exit(f"peer {what}: no tdk binary (build it: cmake --build --preset ci --target tdk_cli, or set $TDK)")
    return lig, tdk


# ---------------------------------------------------------------- same physics
def physics(args):
    lig, tdk = binaries("physics")
    if not lig:
        return 0
    case = Case(args.study)
    steps, half = args.steps, args.steps // 2
    with tempfile.TemporaryDirectory(prefix="tdk-peer-") as tmp:
        case.write_deck(tmp, floor_every=half)
        t0 = time.time()
        lrows, _ = run_liggghts(lig, tmp, steps, half, 1)
        lig_s = time.time() - t0
        case.write_deck(tmp, floor_every=half, clear_opened=True)
        crows, _ = run_liggghts(lig, tmp, steps, half, 1)
        study = case.write_tdk_study(tmp, steps, 1)
        out = os.path.join(tmp, "tdk")
        t0 = time.time()
        r = subprocess.run([tdk, "dem", "run", study, "-o", out, "-j", "1"], capture_output=True, text=True)
        tdk_s = time.time() - t0
        if r.returncode != 0:
            sys.exit(f"tdk dem run failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
        with open(os.path.join(out, "timeseries.csv")) as f:
            trows = list(csv.DictReader(f))
    floor = case.floor[0] if case.floor else None
    fz_col = next((k for k in trows[0] if floor and k.startswith(floor + "_fz")), None)
    tdk_at = {}
    for k, row in enumerate(trows):
        tdk_at[int(round(float(row["t_s"]) / case.dt))] = row
    samples, cleared = [], []
    for s in (half, steps):
        row = tdk_at[s]
        ke, rke, cpp = float(row["kinetic_J"]), float(row["rotational_J"]), float(row["contacts_per_particle"])
        # The floor's normal force on the particles (tdk records the load on the wall: its negative),
        # averaged over the steps s - half + 1 ... s, as LIGGGHTS's fix ave/time.
        ff = statistics.fmean(-float(tdk_at[q][fz_col]) for q in range(s - half + 1, s + 1)) if fz_col else float("nan")
        samples.append((s, *[(a, b) for a, b in zip((ke, rke, cpp, ff), lrows[s][:4])]))
        cleared.append((s, *[(a, b) for a, b in zip((ke, rke, cpp, ff), crows[s][:4])]))
    limits = (0.02, 0.02, 0.02, 0.005)
    lines = [f"Study `{os.path.relpath(case.path, ROOT)}`, both codes from rest, {steps} steps, 1 thread "
             f"(LIGGGHTS: `{os.path.basename(lig)}`, {lig_s:.1f} s; tdk: {tdk_s:.1f} s with a record every step). "
             "Contacts per particle: particle pairs whose centre distance is below the radius sum. Floor force: the "
             f"floor's normal force on the bed, averaged over the {half} steps up to the row's step.",
             "",
             "| step | translational energy tdk / LIGGGHTS (J) | rotational energy tdk / LIGGGHTS (J) | contacts per particle tdk / LIGGGHTS | mean floor force tdk / LIGGGHTS (N) |",
             "|---|---|---|---|---|"]
    ok = True

    def row(s, pairs, check):
        nonlocal ok
        cells = []
        for (a, b), lim in zip(pairs, limits):
            d = a / b - 1.0 if b else float("nan")
            good = abs(d) <= lim
            if check:
                ok = ok and good
            cells.append(f"{a:.5g} / {b:.5g} ({100 * d:+.2f} %{'' if good else ', over ' + format(100 * lim, 'g') + ' %'})")
        return f"| {s} | " + " | ".join(cells) + " |"

    for s, *pairs in samples:
        lines.append(row(s, pairs, True))
    lines += ["", "The same, LIGGGHTS run with `neigh_modify contact_distance_factor 1.01`, so that it clears the "
              "history of a contact in the step the contact opens, as tdk does (with its default, 1, LIGGGHTS keeps "
              "it until the next neighbour-list build; docs/dem-models.md):", "",
              "| step | translational energy | rotational energy | contacts per particle | mean floor force |",
              "|---|---|---|---|---|"]
    for s, *pairs in cleared:
        lines.append(row(s, pairs, False))
    lines += ["", f"Limits: energies and contacts 2 %, floor force 0.5 %: **{'all within' if ok else 'NOT all within'}**. "
              f"Load average {load_average():.1f}. Command: `python3 bench/peer.py physics --steps {steps}`."]
    text = "\n".join(lines)
    print(text)
    if args.write:
        md = open(RESULTS).read()
        block = BEGIN + "\n" + text + "\n" + END
        if BEGIN in md:
            md = md[:md.index(BEGIN)] + block + md[md.index(END) + len(END):]
        else:
            md += "\n" + block + "\n"
        with open(RESULTS, "w") as f:
            f.write(md)
    return 0 if ok else 3


# ---------------------------------------------------------------- speed, side by side
def tdk_bench_cmd(tdk, study, steps, threads, out):
    return [tdk, "dem", "bench", study, "--steps", str(steps), "-j", str(threads), "--json", "-o", out]


def tdk_bench(tdk, study, steps, threads, out):
    r = subprocess.run(tdk_bench_cmd(tdk, study, steps, threads, out), capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"tdk dem bench failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return json.loads(r.stdout)


def own_study(case, tmp):
    """The study without its `conventions` line: tdk's own definitions, everything else the same."""
    text = open(case.path).read()
    text = re.sub(r"(?m)^conventions\s*=.*$", "", text)
    text = re.sub(r'(?m)^file\s*=\s*"[^"]*"', f'file = "{case.csv}"', text)
    path = os.path.join(tmp, "own.toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def speed(args):
    lig, tdk = binaries("speed")
    if not lig:
        return 0
    case = Case(args.study)
    n = sum(1 for _ in open(case.csv)) - 1
    report = []
    with tempfile.TemporaryDirectory(prefix="tdk-peer-") as tmp:
        case.write_deck(tmp)
        for threads in args.threads:
            tv, lv, loads = [], [], []
            own = []
            for rep in range(args.repeats):
                loads.append(load_average())
                tv.append(tdk_bench(tdk, case.path, args.steps, threads, os.path.join(tmp, "out"))["particle_steps_per_s"])
                _, loop = run_liggghts(lig, tmp, args.steps, args.steps, threads)
                lv.append(n * args.steps / loop)
                if args.own:
                    own.append(tdk_bench(tdk, own_study(case, tmp), args.steps, threads, os.path.join(tmp, "out"))["particle_steps_per_s"])
                print(f"  {threads} thread(s), run {rep + 1}: tdk {tv[-1] / 1e6:.2f} M, LIGGGHTS {lv[-1] / 1e6:.2f} M "
                      + (f"(tdk's own definitions {own[-1] / 1e6:.2f} M) " if own else "")
                      + f"particle-steps/s (load {loads[-1]:.1f})", flush=True)
            mt, ml = statistics.median(tv), statistics.median(lv)
            report.append((threads, tv, lv, mt, ml, loads, own))
    print(f"\n{os.path.relpath(case.path, ROOT)}: {n} spheres, {args.steps} steps, interleaved {args.repeats}x; "
          f"tdk `{os.path.relpath(tdk, ROOT) if tdk.startswith(ROOT) else tdk}`, LIGGGHTS `{lig}`")
    print("| threads (tdk) / MPI ranks (LIGGGHTS) | tdk runs (M particle-steps/s) | LIGGGHTS runs | tdk median | LIGGGHTS median | ratio of medians | load average |")
    print("|---|---|---|---|---|---|---|")
    for threads, tv, lv, mt, ml, loads, own in report:
        print(f"| {threads} | {', '.join(f'{v / 1e6:.2f}' for v in tv)} | {', '.join(f'{v / 1e6:.2f}' for v in lv)} | "
              f"{mt / 1e6:.2f} M | {ml / 1e6:.2f} M | **{mt / ml:.2f}x** | {min(loads):.1f}-{max(loads):.1f} |")
    for threads, tv, lv, mt, ml, loads, own in report:
        if own:
            print(f"tdk's own definitions, {threads} thread(s): {', '.join(f'{v / 1e6:.2f}' for v in own)} M, median "
                  f"{statistics.median(own) / 1e6:.2f} M ({statistics.median(own) / ml:.2f}x LIGGGHTS)")
    if len(report) > 1:
        print(f"\nFrom {report[0][0]} to {report[1][0]} threads: tdk {report[1][3] / report[0][3]:.2f}x, "
              f"LIGGGHTS {report[1][4] / report[0][4]:.2f}x.")
    return 0


def scaling(args):
    lig, tdk = find_liggghts(), find_tdk()
    if not tdk:
        sys.exit("peer scaling: no tdk binary (set $TDK)")
    case = Case(args.study)
    n = sum(1 for _ in open(case.csv)) - 1
    with tempfile.TemporaryDirectory(prefix="tdk-peer-") as tmp:
        case.write_deck(tmp)
        rows = []
        for rep in range(args.repeats):
            load = load_average()
            one = tdk_bench(tdk, case.path, args.steps, 1, os.path.join(tmp, "o1"))["particle_steps_per_s"]
            two = tdk_bench(tdk, case.path, args.steps, 2, os.path.join(tmp, "o2"))["particle_steps_per_s"]
            procs = [subprocess.Popen(tdk_bench_cmd(tdk, case.path, args.steps, 1, os.path.join(tmp, f"p{k}")),
                                      stdout=subprocess.PIPE, text=True) for k in range(2)]
            pair = sum(json.loads(p.communicate()[0])["particle_steps_per_s"] for p in procs)
            row = [load, one, two, pair]
            if lig:
                _, l1 = run_liggghts(lig, tmp, args.steps, args.steps, 1)
                _, l2 = run_liggghts(lig, tmp, args.steps, args.steps, 2)
                dirs = []
                for k in range(2):
                    d = os.path.join(tmp, f"l{k}")
                    os.makedirs(d, exist_ok=True)
                    for f in ("in.peer", "bed.data"):
                        shutil.copy(os.path.join(tmp, f), d)
                    dirs.append(d)
                lp = [subprocess.Popen([lig, "-in", "in.peer", "-var", "nsteps", str(args.steps), "-var", "nthermo",
                                        str(args.steps), "-log", "none"], cwd=d, stdout=subprocess.PIPE, text=True) for d in dirs]
                lpair = sum(n * args.steps / float(re.search(r"Loop time of ([0-9.eE+-]+)", p.communicate()[0]).group(1)) for p in lp)
                row += [n * args.steps / l1, n * args.steps / l2, lpair]
            rows.append(row)
            print("  " + ", ".join(f"{v / 1e6:.2f} M" if v > 1000 else f"load {v:.1f}" for v in row), flush=True)
    med = [statistics.median(r[k] for r in rows) for k in range(len(rows[0]))]
    print(f"\nmedians of {args.repeats} ({args.steps} steps, particle-steps/s):")
    print(f"tdk: 1 thread {med[1] / 1e6:.2f} M, 2 threads {med[2] / 1e6:.2f} M ({med[2] / med[1]:.2f}x), "
          f"two 1-thread runs at once {med[3] / 1e6:.2f} M in all ({med[3] / med[1]:.2f}x)")
    if lig:
        print(f"LIGGGHTS: 1 rank {med[4] / 1e6:.2f} M, 2 ranks {med[5] / 1e6:.2f} M ({med[5] / med[4]:.2f}x), "
              f"two 1-rank runs at once {med[6] / 1e6:.2f} M in all ({med[6] / med[4]:.2f}x)")
    return 0


def deck(args):
    os.makedirs(args.out, exist_ok=True)
    Case(args.study).write_deck(args.out)
    print(f"{os.path.join(args.out, 'in.peer')} and bed.data: liggghts -in in.peer -var nsteps N -var nthermo N")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    def command(name, fn, help, steps, repeats=False):
        c = sub.add_parser(name, help=help)
        c.add_argument("--study", default=DEFAULT_STUDY)
        c.add_argument("--steps", type=int, default=steps)
        if repeats:
            c.add_argument("--repeats", type=int, default=3)
        c.set_defaults(fn=fn)
        return c

    p = command("physics", physics, "same physics: both codes from rest, compared at every half of the run", 1000)
    p.add_argument("--write", action="store_true", help="put the table into bench/results/dem.md")
    s = command("speed", speed, "both codes timed in turn on the same case, 1 and 2 threads", 2000, True)
    s.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    s.add_argument("--own", action="store_true", help="also time tdk with its own definitions")
    command("scaling", scaling, "1 thread, 2 threads and two 1-thread runs at once, both codes", 2000, True)
    d = command("deck", deck, "write the LIGGGHTS deck (in.peer) and its data file (bed.data) for the study", 0)
    d.add_argument("--out", required=True, help="directory for in.peer and bed.data")
    args = ap.parse_args()
    return args.fn(args)


if __name__ == "__main__":
    sys.exit(main())
