"""Mutation runner: prove that the quick benchmark suite can fail.

A validation check that cannot fail proves nothing.  This module holds a list of named
one-line *mutations* of the physics code (:data:`MUTATIONS`: a sign flip or a 0.3 %
scale, ×1.003, of a coefficient in every physics module) and runs the quick suite once
per mutation on a scratch copy of the repository.  Every mutation must be *caught*: the
suite must exit 1.

For each mutation the runner

1. copies ``sd/``, ``reference/``, ``benchmarks/``, ``report/`` and ``sdfiber_cli.py``
   (without ``__pycache__``, ``.venv`` or results folders) into a scratch folder;
2. applies the mutation: the anchor (the exact text of one source line, or a unique
   substring of it) must occur in exactly one line of the file, else the run stops with
   an error — so the list cannot silently rot when the code changes;
3. runs ``python -m sdfiber_cli bench run --suite quick --stop-on-failure`` in a
   subprocess with ``PYTHONPATH`` = the scratch folder, a fresh ``NUMBA_CACHE_DIR`` and
   ``SDFIBER_CACHE_DIR`` (the numba cache and the on-disk data caches, e.g. the
   two-sphere series and the sphere–plane table, are rebuilt from the mutated code) and
   ``GIT_DIR`` pointing at this checkout's repository (cases that read the git history,
   e.g. ``lees_edwards_supercell``, still find it);
4. records the outcome: ``caught`` (exit 1), ``escaped`` (exit 0), ``broke`` (the
   mutated code does not import: counted as caught, flagged), ``timeout``; the first
   case that failed and its failing metrics (from the run's ``results.json``), the
   number of cases run and the wall time.

The quick cases are run fastest first (wall times from a previous ``results.json``,
``--timings``; default ``results/results.json`` of the checkout when present), so a
caught mutation usually costs one cheap case.

Usage (from the repository root)::

    python -m benchmarks.mutate --list                     # the mutations
    python -m benchmarks.mutate --check                    # every anchor matches one line
    python -m benchmarks.mutate --out mutation_results     # the full table (long)
    python -m benchmarks.mutate --only blake_pair_s3_sign --out /tmp/m
    python -m benchmarks.mutate --cases ewald_hasimoto --out /tmp/m   # development only

Output (``--out DIR``): ``mutations.json`` (schema ``sdfiber.mutations/1``: the records,
the commit, the date, the case order) and ``mutations.md`` (a Markdown table), rewritten
after every mutation; ``logs/NAME.log`` holds each run's output.  Exit status: 0 every
mutation caught, 1 any escaped (or timed out), 2 usage error (unknown mutation or case,
an anchor that does not match exactly one line).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SCHEMA = "sdfiber.mutations/1"

#: the repository root of this checkout
REPO = Path(__file__).resolve().parents[1]

#: what the scratch copy holds (folders copied without caches or results)
COPIED = ("sd", "reference", "benchmarks", "report", "sdfiber_cli.py")

#: names never copied into the scratch folder
_IGNORED = ("__pycache__", "*.pyc", ".venv", "results", "mutation_results", "*.nbi", "*.nbc",
            ".pytest_cache", ".ruff_cache")

#: outcomes that count as caught
CAUGHT = ("caught", "broke")


@dataclass(frozen=True)
class Mutation:
    """One named one-line mutation of the physics code.

    ``anchor`` is the exact text of one source line of ``file`` (relative to the
    repository root), or a substring of it that occurs in no other line;
    ``replacement`` replaces that text.  ``breaks`` says, in one line, what physics the
    mutation breaks.
    """

    name: str
    file: str
    anchor: str
    replacement: str
    breaks: str


MUTATIONS: tuple[Mutation, ...] = (
    # --- sphere-plane functions and the exact plane correction (one and two planes) ----
    Mutation("blake_pair_s3_sign", "sd/farfield/blake.py",
             "+ s3*(-2*e0*e1 + 10*e0*e1**3)", "- s3*(-2*e0*e1 + 10*e0*e1**3)",
             "RPB wall correction: sign of the s^3 term of the U_x-F_y pair coupling "
             "(zero for a sphere's own image, so pairs only)"),
    Mutation("sphere_plane_Ts_scale", "sd/nearfield/sphere_plane.py",
             "fx[2] / (6 * math.pi * h), ty[2] / (4 * math.pi),",
             "fx[2] / (6 * math.pi * h), 1.003 * ty[2] / (4 * math.pi),",
             "exact sphere-plane solution: torque on a sphere held in shear, Ts x 1.003"),
    Mutation("walls_plane_Ts_scale", "sd/boundaries/walls.py",
             "ke[:, 2] = -math.sqrt(2) * (4 * pi * Ts",
             "ke[:, 2] = -math.sqrt(2) * (4 * pi * 1.003 * Ts",
             "plane model: Ts x 1.003 in the torque-strain column of the exact plane term"),
    Mutation("walls_upper_strain_sign", "sd/boundaries/walls.py",
             "ke[up] = -ke[up] * D[None, :]", "ke[up] = ke[up] * D[None, :]",
             "plane model: sign of the upper plane's strain column (mirror y -> -y)"),
    Mutation("walls_plane_Fn_scale", "sd/boundaries/walls.py",
             "kk[:, 1, 1] = 6 * pi * Fn", "kk[:, 1, 1] = 6 * pi * 1.003 * Fn",
             "plane model: normal (squeeze) resistance of a sphere near a plane x 1.003"),
    Mutation("plane_slab_pair_transpose", "sd/boundaries/planes.py",
             "big[b : b + 3, a : a + 3] = blk[k].T", "big[b : b + 3, a : a + 3] = blk[k]",
             "two planes: slab pair residual without the transpose (reciprocity M_ji = "
             "M_ij^T broken)"),
    Mutation("plane_upper_wall_stresslet_sign", "sd/boundaries/walls.py",
             "upper = np.sum(F_x * (y / H) - T_z / (2.0 * H) + s3 * e3)",
             "upper = np.sum(F_x * (y / H) - T_z / (2.0 * H) - s3 * e3)",
             "two planes: sign of the stresslet term in the upper wall's shear force"),
    Mutation("slab_pair_ry_sign", "sd/farfield/slab.py",
             'M[..., 0, 1] = f["ry"] * cx', 'M[..., 0, 1] = -f["ry"] * cx',
             "two planes: sign of the x-y entry of the slab pair residual"),
    # --- Ewald sums ---------------------------------------------------------------------
    Mutation("ewald_real_exp_scale", "sd/farfield/ewald_kernels.py",
             "E = math.exp(-q) * xi / _PI32", "E = 1.003 * math.exp(-q) * xi / _PI32",
             "Ewald real space: the Gaussian-screening terms x 1.003"),
    Mutation("ewald_recip_phi_scale", "sd/farfield/ewald_kernels.py",
             "phi = (1.0 + k2 / (4 * xi * xi)) * np.exp(-k2 / (4 * xi * xi))",
             "phi = 1.003 * (1.0 + k2 / (4 * xi * xi)) * np.exp(-k2 / (4 * xi * xi))",
             "Ewald reciprocal space: the Hasimoto splitting function x 1.003"),
    Mutation("ewald_recip_rotlet_sign", "sd/farfield/ewald_kernels.py",
             "amp[:, p, 3:6] = 0.5 * sw[:, None] * np.cross(ep, kvec)",
             "amp[:, p, 3:6] = -0.5 * sw[:, None] * np.cross(ep, kvec)",
             "Ewald reciprocal space: sign of the torque/rotation amplitudes (Omega-F)"),
    Mutation("ewald_self_rotation_scale", "sd/farfield/ewald.py",
             "ot = 5.0 * xi**3 / (12.0 * _PI32)", "ot = 1.003 * 5.0 * xi**3 / (12.0 * _PI32)",
             "Ewald: the rotational self term removed from M_recip(0) x 1.003"),
    # --- two-sphere resistance functions and lubrication -------------------------------
    Mutation("rf_YB_scale", "sd/nearfield/resistance_functions.py",
             "yb = _series_from(Qya, 1, kmax, 2.0)", "yb = _series_from(Qya, 1, kmax, 2.006)",
             "two-sphere functions: Y^B series x 1.003"),
    Mutation("rf_log_sign", "sd/nearfield/resistance_functions.py",
             "e2 = -l_e", "e2 = l_e",
             "two-sphere functions: sign of the log(1/xi) singular term (even functions)"),
    Mutation("lub_B_scale", "sd/nearfield/lubrication.py",
             "pB = 4.0 * math.pi", "pB = 4.0 * math.pi * 1.003",
             "lubrication assembly: the B (torque-translation) block prefactor x 1.003"),
    Mutation("lub_YG_sign", "sd/nearfield/lubrication.py",
             "+ 2.0 * yg * (q[m, k] - p[m] * e[k])", "- 2.0 * yg * (q[m, k] - p[m] * e[k])",
             "lubrication assembly: sign of the Y^G stresslet-translation term"),
    # --- far-field mobility -------------------------------------------------------------
    Mutation("mobility_RP_par_sign", "sd/farfield/mobility.py",
             "a_par = (2.0 / R - 4.0 / (3.0 * R * R2)) / (8.0 * pi)",
             "a_par = (2.0 / R + 4.0 / (3.0 * R * R2)) / (8.0 * pi)",
             "Rotne-Prager: sign of the parallel a^2/r^3 (Faxen) term"),
    Mutation("mobility_US_sign", "sd/farfield/mobility.py",
             "out[k, 6 + m] = -v[m]", "out[k, 6 + m] = v[m]",
             "far-field mobility: sign of the U-S block (US = -E(F)^T)"),
    Mutation("mobility_ES_m2_scale", "sd/farfield/mobility.py",
             "m2 = 3.0 / (10.0 * pi * R5)", "m2 = 1.003 * 3.0 / (10.0 * pi * R5)",
             "far-field mobility: the m2 strain-stresslet coefficient x 1.003"),
    # --- rigid constraint ---------------------------------------------------------------
    Mutation("rigid_monolayer_lever_sign", "sd/bodies/rigid.py",
             "-d[:, 1], d[:, 0], np.ones(n)", "d[:, 1], d[:, 0], np.ones(n)",
             "rigid constraint (monolayer): sign of the -Omega d_y lever arm"),
    Mutation("rigid_3d_levi_civita_sign", "sd/bodies/rigid.py",
             "sign = 1.0 if (k, l, m) in", "sign = -1.0 if (k, l, m) in",
             "rigid constraint (3D): Omega x d with the wrong orientation (both signs)"),
    # --- observables --------------------------------------------------------------------
    Mutation("observables_dipole_sign", "sd/bodies/stresslet.py",
             "dip = 0.5 * (d[:, :, None] * f[:, None, :]",
             "dip = -0.5 * (d[:, :, None] * f[:, None, :]",
             "body stresslet: sign of the force dipole of a fiber's spheres"),
    Mutation("solver_wall_stress_scale", "sd/boundaries/walls.py",
             "return float(0.5 * (wall_force[0, 0] - wall_force[1, 0]) / walls.area)",
             "return float(1.003 * 0.5 * (wall_force[0, 0] - wall_force[1, 0]) / walls.area)",
             "viscosity: wall shear stress (paper eq 9) x 1.003"),
    Mutation("solver_plane_stresslet_viscosity_scale", "sd/boundaries/planes.py",
             "state.viscosity_stresslet = 1.0 + ctx.stress_xy / (pw.gap * pw.area * pw.shear_rate)",
             "state.viscosity_stresslet = 1.0 + 1.003 * ctx.stress_xy / (pw.gap * pw.area "
             "* pw.shear_rate)",
             "plane model: particle-stress viscosity eta_r - 1 x 1.003"),
    # --- the one-body correction and the boundary interface ----------------------------
    Mutation("body_correction_rotation_transpose", "sd/bodies/body_correction.py",
             'T[6:, 6:] = np.einsum("mab,ac,ncd,bd->mn", BASIS, Q, BASIS, Q)',
             'T[6:, 6:] = np.einsum("mab,ca,ncd,db->mn", BASIS, Q, BASIS, Q)',
             "one-body correction: the strain block rotated by −θ instead of θ"),
    Mutation("body_correction_drops_strain_drive", "sd/bodies/body_correction.py",
             "db[c] += D[:nk, :nk] @ w[:nk] + D[:nk, nk:] @ w[nk:]",
             "db[c] += D[:nk, :nk] @ w[:nk]",
             "one-body correction: the ambient strain's force/torque on the body left out"),
    Mutation("body_correction_stresslet_sign", "sd/bodies/body_correction.py",
             'return -np.einsum("km,mij->kij", strain, BASIS[comps])',
             'return np.einsum("km,mij->kij", strain, BASIS[comps])',
             "one-body correction: its stresslet added with the fluid's sign"),
    Mutation("boundary_ambient_rotation_sign", "sd/boundaries/base.py",
             "full[3 * n : 6 * n] = np.tile(shear.omega, n)",
             "full[3 * n : 6 * n] = np.tile(-shear.omega, n)",
             "boundary interface: the ambient vorticity with the wrong sign"),
    Mutation("rows_prescribed_reference", "sd/boundaries/rows.py",
             "centers=np.array([[x_ref, -1.0], [x_ref, walls.gap + 1.0]]),",
             "centers=np.array([[x_ref, 1.0], [x_ref, walls.gap - 1.0]]),",
             "row cell: the walls' torque reference points moved onto the planes"),
    # --- Lees-Edwards, time integration, repulsion ------------------------------------
    Mutation("lees_edwards_offset_sign", "sd/boundaries/lees_edwards.py",
             "s = math.fmod(float(rate) * float(t) * float(ly), float(lx))",
             "s = math.fmod(-float(rate) * float(t) * float(ly), float(lx))",
             "Lees-Edwards: the image row above moves the wrong way (s -> -s)"),
    Mutation("integrate_rk4_stage_index", "sd/dynamics/integrate.py",
             "a_new = a + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])",
             "a_new = a + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k2[1] + k4[1])",
             "RK4: the angle update uses stage 2 twice instead of stages 2 and 3"),
    # --- the periodic plane cell (sd.farfield.periodic_slab) ---------------------------
    Mutation("periodic_k0_scale", "sd/farfield/periodic_slab_kernels.py",
             "g1 = lo * (H - hi) / (H * A)", "g1 = 1.003 * lo * (H - hi) / (H * A)",
             "periodic planes: the k = 0 mean flow of a net force x 1.003"),
    Mutation("periodic_upper_image_sign", "sd/farfield/periodic_slab_kernels.py",
             "g[3] += sg * k * (2.0 * k * s * u - s + u) * ex / 4.0",
             "g[3] += k * (2.0 * k * s * u - s + u) * ex / 4.0",
             "periodic planes: the upper plane's Blake image transform, sign of its L-y "
             "coupling (the reflection y -> H - y)"),
    Mutation("periodic_residual_sign", "sd/farfield/periodic_slab_kernels.py",
             "g[c] += wm[m] * ee * (d[0] + d[1] * u + d[2] * s + d[3] * us)",
             "g[c] -= wm[m] * ee * (d[0] + d[1] * u + d[2] * s + d[3] * us)",
             "periodic planes: sign of the two-wall residual's closed-form Fourier modes"),
    Mutation("periodic_nearest_image", "sd/farfield/periodic_slab.py",
             "ok &= np.abs(d) <= 0.5 * L[ax] + 1e-12 * L[ax]",
             "ok &= np.abs(d) <= 1.0 * L[ax] + 1e-12 * L[ax]",
             "periodic planes: a pair's RPB block taken from the first copy, not its nearest "
             "image"),
    Mutation("periodic_table_reciprocity", "sd/farfield/periodic_table.py",
             "values[:, ic, ib, 1] = -upper[:, :, 2]", "values[:, ic, ib, 1] = upper[:, :, 2]",
             "periodic table: the lower triangle's xy from reciprocity without the reflection "
             "sign"),
    Mutation("periodic_table_k0", "sd/farfield/periodic_table.py",
             "mean = lo * (H - hi) / (H * A)  # k = 0",
             "mean = 1.003 * lo * (H - hi) / (H * A)  # k = 0",
             "periodic table: the k = 0 mean flow of the grid values x 1.003"),
    Mutation("mixed_route_residual", "sd/dynamics/solver.py",
             "r1 = v - M @ g", "r1 = v - 1.003 * (M @ g)",
             "mixed-precision route: the far-field residual of a mobility 0.3 % too large "
             "(the refinement converges to the wrong system)"),
    Mutation("integrate_ab2_sign", "sd/dynamics/integrate.py",
             "b0, b1 = 1.0 + 0.5 * h / h_prev, -0.5 * h / h_prev",
             "b0, b1 = 1.0 + 0.5 * h / h_prev, 0.5 * h / h_prev",
             "AB2: sign of the previous-step weight"),
    Mutation("forces_reaction_sign", "sd/dynamics/forces.py",
             "np.add.at(f, pairs[:, 1], -fij)", "np.add.at(f, pairs[:, 1], fij)",
             "repulsion: the partner sphere gets +F (no action-reaction)"),
    Mutation("forces_virial_sign", "sd/dynamics/forces.py",
             "W = d.T @ fij", "W = -d.T @ fij",
             "repulsion: sign of the pair virial in the particle stress"),
)


class AnchorError(ValueError):
    """A mutation's anchor does not match exactly one line of its file."""


# ----------------------------------------------------------------------------------------
# applying mutations
# ----------------------------------------------------------------------------------------
def anchor_lines(mutation: Mutation, root: Path = REPO) -> list[int]:
    """1-based numbers of the lines of ``root/mutation.file`` that contain the anchor."""
    path = root / mutation.file
    if not path.is_file():
        raise AnchorError(f"{mutation.name}: {mutation.file} does not exist under {root}")
    lines = path.read_text(encoding="utf-8").splitlines()
    return [i + 1 for i, line in enumerate(lines) if mutation.anchor in line]


def check_anchor(mutation: Mutation, root: Path = REPO) -> int:
    """The line number the anchor matches; :class:`AnchorError` unless exactly one line
    matches, the anchor occurs once in it, and the replacement changes it."""
    if not mutation.anchor.strip():
        raise AnchorError(f"{mutation.name}: empty anchor")
    if mutation.anchor == mutation.replacement:
        raise AnchorError(f"{mutation.name}: the replacement equals the anchor")
    hits = anchor_lines(mutation, root)
    if len(hits) != 1:
        raise AnchorError(f"{mutation.name}: anchor {mutation.anchor!r} matches {len(hits)} "
                          f"lines of {mutation.file} ({hits[:5]}); it must match exactly one")
    line = (root / mutation.file).read_text(encoding="utf-8").splitlines()[hits[0] - 1]
    if line.count(mutation.anchor) != 1:
        raise AnchorError(f"{mutation.name}: anchor occurs {line.count(mutation.anchor)} "
                          f"times in line {hits[0]} of {mutation.file}")
    return hits[0]


def apply_mutation(mutation: Mutation, root: Path) -> tuple[int, str, str]:
    """Apply ``mutation`` to the copy at ``root`` in place; (line number, old, new line)."""
    lineno = check_anchor(mutation, root)
    path = root / mutation.file
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines(keepends=True)
    old = lines[lineno - 1]
    new = old.replace(mutation.anchor, mutation.replacement, 1)
    lines[lineno - 1] = new
    path.write_text("".join(lines), encoding="utf-8")
    return lineno, old.rstrip("\n"), new.rstrip("\n")


def copy_tree(dest: Path, root: Path = REPO) -> None:
    """Copy :data:`COPIED` from ``root`` into ``dest`` (no caches, no results)."""
    dest.mkdir(parents=True, exist_ok=True)
    ignore = shutil.ignore_patterns(*_IGNORED)
    for name in COPIED:
        src = root / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        elif src.is_file():
            shutil.copy2(src, dest / name)
        else:
            raise FileNotFoundError(f"{src} missing: the scratch copy needs {COPIED}")


# ----------------------------------------------------------------------------------------
# the quick suite and its order
# ----------------------------------------------------------------------------------------
def quick_cases() -> list[str]:
    """Names of the quick suite's cases, in registry order (from this checkout)."""
    from benchmarks.runner import select_cases

    return [c.name for c in select_cases("quick")]


def read_timings(path: Path | None) -> dict[str, float]:
    """{case: wall time (s)} from a ``results.json`` (``{}`` when ``path`` is None)."""
    if path is None:
        return {}
    doc = json.loads(Path(path).read_text())
    return {c["name"]: float(c["wall_time_s"]) for c in doc.get("cases", [])
            if c.get("wall_time_s") is not None}


def order_cases(names: list[str], timings: dict[str, float]) -> list[str]:
    """Fastest first; cases without a timing last, in their given order."""
    timed = sorted((n for n in names if n in timings), key=lambda n: timings[n])
    return timed + [n for n in names if n not in timings]


#: Quick cases that exercise a module most directly, run first for mutations of that
#: module.  Only the order changes (every quick case still runs until one fails), but
#: each mutation pays a cold numba compile per kernel it reaches, so the likely catcher
#: first saves most of a run.
FIRST_BY_FILE: dict[str, tuple[str, ...]] = {
    "sd/farfield/blake.py": ("plane_blake_blocks", "plane_sphere_wall"),
    "sd/nearfield/sphere_plane.py": ("sphere_plane_functions", "free_sphere_wall"),
    "sd/boundaries/walls.py": ("free_sphere_wall", "plane_sphere_wall", "wall_cell_empty",
                               "plane_cell_viscosity"),
    "sd/boundaries/planes.py": ("plane_spd", "plane_cell_viscosity", "plane_two_walls",
                                "plane_sphere_wall"),
    "sd/farfield/slab.py": ("plane_slab_reciprocity", "plane_two_walls", "plane_spd"),
    "sd/farfield/ewald.py": ("ewald_hasimoto", "ewald_splitting", "lees_edwards_supercell"),
    "sd/farfield/ewald_kernels.py": ("ewald_hasimoto", "ewald_splitting"),
    "sd/nearfield/resistance_functions.py": ("bispherical_two_sphere", "two_sphere_resistance"),
    "sd/nearfield/lubrication.py": ("rigid_doublet", "two_sphere_resistance", "free_pair_shear"),
    "sd/farfield/mobility.py": ("mobility_pair_blocks", "two_sphere_mobility", "jeffery_unbounded"),
    "sd/bodies/rigid.py": ("monolayer_reduction", "rigid_doublet", "jeffery_unbounded"),
    "sd/runs/observables.py": ("timestep_convergence", "jeffery_unbounded"),
    "sd/bodies/stresslet.py": ("plane_cell_viscosity", "suspension_bulk_vs_walls"),
    "sd/dynamics/forces.py": ("repulsion_pair_forces",),
    "sd/boundaries/lees_edwards.py": ("lees_edwards_supercell",),
    "sd/dynamics/integrate.py": ("timestep_convergence",),
    "sd/bodies/body_correction.py": ("body_correction_bem", "plane_cell_viscosity"),
    "sd/boundaries/base.py": ("jeffery_unbounded", "rigid_doublet"),
    "sd/boundaries/rows.py": ("wall_cell_empty", "free_sphere_wall"),
}


def cases_for(mutation: Mutation | None, cases: list[str]) -> list[str]:
    """``cases`` with the likely catchers of ``mutation`` (FIRST_BY_FILE) moved first."""
    first = [c for c in FIRST_BY_FILE.get(mutation.file, ()) if c in cases] if mutation else []
    return first + [c for c in cases if c not in first]


# ----------------------------------------------------------------------------------------
# one run
# ----------------------------------------------------------------------------------------
def _git_dir(root: Path) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "--absolute-git-dir"],
                             capture_output=True, text=True, check=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def _commit(root: Path) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"],
                             capture_output=True, text=True, check=True, timeout=30)
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--", *COPIED],
                               capture_output=True, text=True, check=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _environment(scratch: Path, root: Path, data_cache: Path | None = None) -> dict[str, str]:
    """The run's environment: the scratch copy first on the path, a fresh numba cache
    (numba's cache does not see edits of the modules a kernel calls into, so it is never
    shared), and the data caches of :mod:`sd.cache` in ``data_cache`` when given (they
    are keyed by the source that computes them, so a mutated module gets its own key and
    one folder can serve every mutation), else in the scratch copy."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(scratch)
    env["NUMBA_CACHE_DIR"] = str(scratch / ".numba_cache")
    env["SDFIBER_CACHE_DIR"] = str(data_cache if data_cache else scratch / ".sdfiber_cache")
    env.pop("SDFIBER_NO_COEFF_CACHE", None)
    gd = _git_dir(root)
    if gd:
        env["GIT_DIR"] = gd
    return env


def _first_failure(doc: dict[str, Any]) -> tuple[str | None, list[str], str]:
    """(first failing case, its failing metric names, its error's last line)."""
    for c in doc.get("cases", []):
        bad = [m["name"] for m in c.get("metrics", []) if m.get("passed") is False]
        if c.get("status") != "ok":
            err = (c.get("error") or "").strip().splitlines()
            return c["name"], bad + ["ERROR"], err[-1] if err else ""
        if bad:
            return c["name"], bad, ""
    return None, [], ""


def run_mutation(
    mutation: Mutation | None,
    cases: list[str],
    root: Path = REPO,
    log: Path | None = None,
    timeout: float | None = None,
    python: str = sys.executable,
    keep: Path | None = None,
    data_cache: Path | None = None,
) -> dict[str, Any]:
    """Run the cases ``cases`` (in this order, ``--stop-on-failure``) on a mutated copy.

    ``mutation=None`` runs the unmutated copy (the baseline).  ``log``: file for the
    run's output; ``keep``: use this folder as the scratch copy and leave it (else a
    temporary folder, removed).  Returns the record written to ``mutations.json``.
    """
    rec: dict[str, Any] = {"name": mutation.name if mutation else "(baseline)"}
    if mutation is not None:
        rec.update(file=mutation.file, breaks=mutation.breaks)
    t0 = time.perf_counter()
    tmp = None
    if keep is None:
        tmp = tempfile.mkdtemp(prefix="sdfiber_mutate_")
        scratch = Path(tmp)
    else:
        scratch = Path(keep)
        if scratch.exists():
            shutil.rmtree(scratch)
    try:
        copy_tree(scratch, root)
        if mutation is not None:
            lineno, old, new = apply_mutation(mutation, scratch)
            rec.update(line=lineno, original=old.strip(), mutated=new.strip())
        env = _environment(scratch, root, data_cache)
        out = scratch / ".bench_out"
        # import check first: a mutation that breaks the import is "broke", not a failure
        try:
            imp = subprocess.run(
                [python, "-c", "import sd, sdfiber_cli; from benchmarks.registry import "
                 "load_cases; load_cases()"],
                cwd=scratch, env=env, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            rec.update(outcome="timeout", returncode=None, caught_by=None, failed_metrics=[],
                       cases_run=0)
            return rec
        if imp.returncode != 0:
            tail = imp.stderr.strip().splitlines()
            rec.update(outcome="broke", returncode=imp.returncode, caught_by=None,
                       failed_metrics=[], error=tail[-1] if tail else "", cases_run=0)
            if log is not None:
                log.parent.mkdir(parents=True, exist_ok=True)
                log.write_text(imp.stdout + imp.stderr)
            return rec
        cmd = [python, "-m", "sdfiber_cli", "bench", "run", "--suite", "quick",
               "--stop-on-failure", "--out", str(out)]
        for c in cases:
            cmd += ["--case", c]
        fh = None
        if log is not None:
            log.parent.mkdir(parents=True, exist_ok=True)
            fh = open(log, "w")  # noqa: SIM115  (closed below)
        try:
            proc = subprocess.run(cmd, cwd=scratch, env=env, timeout=timeout,
                                  stdout=fh if fh else subprocess.DEVNULL,
                                  stderr=subprocess.STDOUT)
            rc: int | None = proc.returncode
        except subprocess.TimeoutExpired:
            rc = None
        finally:
            if fh is not None:
                fh.close()
        doc: dict[str, Any] = {}
        res = out / "results.json"
        if res.exists():
            try:
                doc = json.loads(res.read_text())
            except ValueError:
                doc = {}
        first, metrics, err = _first_failure(doc)
        rec.update(returncode=rc, caught_by=first, failed_metrics=metrics,
                   cases_run=len(doc.get("cases", [])))
        if err:
            rec["error"] = err
        if rc is None:
            rec["outcome"] = "timeout"
        elif rc == 0:
            rec["outcome"] = "escaped"
        elif rc == 1:
            rec["outcome"] = "caught"
        else:  # 2: the CLI refused (usage) -- nothing was tested
            rec["outcome"] = "error"
        return rec
    finally:
        rec["wall_time_s"] = round(time.perf_counter() - t0, 2)
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


# ----------------------------------------------------------------------------------------
# output
# ----------------------------------------------------------------------------------------
def markdown_table(doc: dict[str, Any]) -> str:
    """The ``mutations.md`` text: one row per mutation."""
    lines = [
        f"# Mutation table ({doc['created']}, commit {doc.get('commit')})",
        "",
        f"Suite: {doc['suite']} ({len(doc['cases'])} cases, fastest first, "
        "`--stop-on-failure`).  A mutation must be caught (the suite exits 1).",
        "",
        "| mutation | file | breaks | outcome | first catching case | failing metrics | "
        "cases run | time (s) |",
        "|---|---|---|---|---|---|---:|---:|",
    ]
    for r in doc["records"]:
        mets = ", ".join(r.get("failed_metrics", [])[:4])
        if len(r.get("failed_metrics", [])) > 4:
            mets += f", … ({len(r['failed_metrics'])})"
        outcome = r["outcome"].upper() if r["outcome"] not in CAUGHT else r["outcome"]
        lines.append(
            f"| `{r['name']}` | {r.get('file', '')} | {r.get('breaks', '')} | {outcome} | "
            f"{r.get('caught_by') or ''} | {mets.replace('|', '/')} | {r.get('cases_run', '')} "
            f"| {r.get('wall_time_s', 0):.0f} |")
    n = len(doc["records"])
    caught = sum(r["outcome"] in CAUGHT for r in doc["records"])
    lines += ["", f"{caught} of {n} caught."]
    return "\n".join(lines) + "\n"


def _write(outdir: Path, doc: dict[str, Any]) -> None:
    outdir.mkdir(parents=True, exist_ok=True)
    tmp = outdir / "mutations.json.tmp"
    tmp.write_text(json.dumps(doc, indent=1))
    os.replace(tmp, outdir / "mutations.json")
    (outdir / "mutations.md").write_text(markdown_table(doc))


# ----------------------------------------------------------------------------------------
# command line
# ----------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m benchmarks.mutate`` (``sdfiber bench mutate``)."""
    p = argparse.ArgumentParser(
        prog="sdfiber bench mutate",
        description="Run the quick suite once per one-line mutation of the physics code; "
                    "every mutation must be caught.",
        epilog="exit status: 0 every mutation caught, 1 any escaped or timed out, 2 usage "
               "error (unknown name, an anchor that does not match exactly one line)")
    p.add_argument("--only", action="append", metavar="NAME",
                   help="run only this mutation (repeat)")
    p.add_argument("--cases", nargs="+", metavar="NAME",
                   help="restrict the suite to these cases (development only: the real "
                        "table uses the whole quick suite)")
    p.add_argument("--timings", metavar="PATH",
                   help="results.json whose wall times order the cases fastest first "
                        "(default: results/results.json of the checkout, if present)")
    p.add_argument("--out", metavar="DIR", help="write DIR/mutations.json, DIR/mutations.md "
                   "and DIR/logs/")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="seconds per mutation run (default: none); a timeout is not caught")
    p.add_argument("--baseline", action="store_true",
                   help="first run the unmutated copy (it must pass, else every mutation "
                        "would look caught)")
    p.add_argument("--fresh-data-cache", action="store_true",
                   help="a fresh sd.cache folder per mutation (default: one folder under "
                        "--out shared by all; safe, its files are keyed by their source)")
    p.add_argument("--resume", action="store_true",
                   help="keep the records of --out DIR/mutations.json and run only the "
                        "mutations it lacks")
    p.add_argument("--list", action="store_true", help="list the mutations and exit")
    p.add_argument("--check", action="store_true",
                   help="check that every anchor matches exactly one line, and exit")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point; see the module docstring for the exit status."""
    args = build_parser().parse_args(argv)
    by_name = {m.name: m for m in MUTATIONS}
    if args.only:
        unknown = [n for n in args.only if n not in by_name]
        if unknown:
            print(f"mutate: unknown mutation(s) {unknown}; --list shows them", file=sys.stderr)
            return 2
        selected = [by_name[n] for n in args.only]
    else:
        selected = list(MUTATIONS)
    if args.list:
        for m in selected:
            print(f"{m.name:<40} {m.file:<28} {m.breaks}")
        return 0
    bad = []
    for m in selected:
        try:
            check_anchor(m)
        except AnchorError as exc:
            bad.append(str(exc))
    if bad:
        print("mutate: the mutation list has rotted:\n  " + "\n  ".join(bad), file=sys.stderr)
        return 2
    if args.check:
        print(f"{len(selected)} anchors each match exactly one line")
        return 0

    all_quick = quick_cases()
    if args.cases:
        unknown = [c for c in args.cases if c not in all_quick]
        if unknown:
            print(f"mutate: {unknown} not in the quick suite", file=sys.stderr)
            return 2
        names = list(args.cases)
    else:
        names = all_quick
    tpath = Path(args.timings) if args.timings else None
    if tpath is None and (REPO / "results" / "results.json").exists():
        tpath = REPO / "results" / "results.json"
    try:
        timings = read_timings(tpath)
    except (OSError, ValueError, KeyError) as exc:
        print(f"mutate: cannot read timings from {tpath}: {exc}", file=sys.stderr)
        return 2
    cases = order_cases(names, timings)

    outdir = Path(args.out) if args.out else None
    doc: dict[str, Any] = {
        "schema": SCHEMA,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "commit": _commit(REPO),
        "suite": "quick" if not args.cases else "quick (restricted: " + ", ".join(names) + ")",
        "cases": cases,
        "timings_from": str(tpath) if tpath else None,
        "records": [],
    }
    logs = outdir / "logs" if outdir else None
    data_cache = None
    if not args.fresh_data_cache:
        data_cache = (outdir / "data_cache") if outdir else Path(
            tempfile.mkdtemp(prefix="sdfiber_mutate_cache_"))
    if args.resume and outdir and (outdir / "mutations.json").exists():
        old_doc = json.loads((outdir / "mutations.json").read_text())
        keep = {r["name"]: r for r in old_doc.get("records", [])}
        doc["records"] = [keep[m.name] for m in selected if m.name in keep]
        selected = [m for m in selected if m.name not in keep]
        print(f"resuming: {len(doc['records'])} records kept, {len(selected)} to run",
              flush=True)
    if args.baseline:
        print("baseline (unmutated) ...", flush=True)
        base = run_mutation(None, cases, log=logs / "baseline.log" if logs else None,
                            timeout=args.timeout, data_cache=data_cache)
        doc["baseline"] = base
        print(f"  {base['outcome']} in {base['wall_time_s']:.0f} s", flush=True)
        if outdir:
            _write(outdir, doc)
        if base["outcome"] != "escaped":
            print(f"mutate: the unmutated suite does not pass ({base['outcome']}, "
                  f"{base.get('caught_by')}: {base.get('failed_metrics')}); fix it first",
                  file=sys.stderr)
            return 1
    for i, m in enumerate(selected, 1):
        print(f"[{i}/{len(selected)}] {m.name} ({m.file}) ...", flush=True)
        rec = run_mutation(m, cases_for(m, cases), log=logs / f"{m.name}.log" if logs else None,
                           timeout=args.timeout, data_cache=data_cache)
        doc["records"].append(rec)
        how = f" by {rec['caught_by']}: {', '.join(rec['failed_metrics'][:3])}" \
            if rec.get("caught_by") else ""
        print(f"    {rec['outcome']}{how} ({rec.get('cases_run', 0)} cases, "
              f"{rec['wall_time_s']:.0f} s)", flush=True)
        if outdir:
            _write(outdir, doc)
    missed = [r["name"] for r in doc["records"] if r["outcome"] not in CAUGHT]
    n_all = len(doc["records"])
    print(f"\n{n_all - len(missed)} of {n_all} mutations caught")
    if missed:
        print("not caught: " + ", ".join(missed))
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
