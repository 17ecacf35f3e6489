#!/usr/bin/env python3
"""tests/validate_numpy.py: an independent implementation of the model in
numpy, the worked candidate of `shellbd validate` (docs/validating.md).

It shares no code with shellbd: it reads the network format
(docs/formats.md) and the inputs `shellbd validate --init DIR` wrote, and
writes back what DIR/README.md asks for:

  level 1  energy-NET.csv, forces-NET.csv, hv-NET.csv at the states of
           inputs/NET-states.csv (energy, forces and the Hessian-vector
           product of the pair sums below);
  level 2  tzero-NET.csv: from inputs/NET-start.net (shellbd's F = 0
           equilibrium), equilibria at each tension of
           inputs/tzero-NET-points.csv in turn, each from the previous one
           in sub-steps of at most 0.1 f0, by Newton's method on the force
           balance with the exact Hessian (damped gradient-flow steps when a
           Newton step does not lower the residual), to max_i |f_i| <= 1e-9.
  level 3  for each inputs/CHECK-points.csv with a "# validate.steps" line:
           the documented noise (docs/model.md, "Counter-based noise"; the
           numpy code of tests/numpy_noise.py, imported) at those steps,
           or, when the file has a kT, the Euler-Maruyama steps
           r' = r + (dt/zeta) f + sqrt(2 kT dt/zeta) xi (em_step() below,
           the forces of this file) from the network's positions, written
           at those steps, into the file its "# validate.candidate" names.

    U = sum_bonds k (d - l)^2 / 2              (pull bonds: d > l only)
      + sum_{pairs i<j, d < c_ij} k_ij (d - c_ij)^2 / 2   (Eq. 1, bonded too)
      - F (x_pole_max - x_pole_min)

  --wrong half-bond       the bond energy k (d - l)^2, without the 1/2
                          (LAMMPS's bond_style harmonic with K = k)
  --wrong exclude-bonded  bonded pairs left out of Eq. 1 (LAMMPS's default
                          special_bonds lj 0 0 0)
make a deliberately wrong candidate, which level 1 must reject;

  --wrong noise-ulp       the Gaussian xi_x of bead 0 at step 1 moved by one
                          ulp (in the noise and in the trajectories)
  --wrong seed            the noise of seed + 1
make one that level 3 must reject.

usage: validate_numpy.py DIR [--levels 1,2,3] [--wrong KIND]
"""
import argparse
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy_noise  # noqa: E402  (the noise of docs/model.md, in numpy)


# ---- the network format --------------------------------------------------

class Network:
    pass


def read_network(path):
    """docs/formats.md, "Network format", version 1."""
    net = Network()
    header, positions, bonds = {}, [], []
    section = "header"
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            if s in ("[positions]", "[bonds]", "[end]"):
                section = s
                continue
            if section == "header":
                key, _, value = s.partition("=")
                header[key.strip()] = value.strip()
            elif section == "[positions]":
                positions.append(s.split())
            elif section == "[bonds]":
                bonds.append(s.split())
    net.n = int(header["beads"])
    net.r = np.array([[float(p[0]), float(p[1]), float(p[2])]
                      for p in positions])
    net.species = np.array([int(p[3]) for p in positions])
    diameter, kexc = [], []
    for s in range(int(header["species"])):
        _, d, k = header["species.%d" % s].split()
        diameter.append(float(d))
        kexc.append(float(k))
    diameter, kexc = np.array(diameter), np.array(kexc)
    ki, kj = kexc[:, None], kexc[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        if header["mixing"] == "code":
            kmix = 2 * ki * kj / (ki + kj)
        else:
            kmix = np.where(np.eye(len(kexc), dtype=bool), ki + 0 * kj,
                            ki * kj / (ki + kj))
    kmix = np.nan_to_num(kmix)
    net.pole_min, net.pole_max = int(header["pole_min"]), int(header["pole_max"])
    net.bi = np.array([int(b[0]) for b in bonds])
    net.bj = np.array([int(b[1]) for b in bonds])
    net.brest = np.array([float(b[2]) for b in bonds])
    net.bk = np.array([float(b[3]) for b in bonds])
    net.bpull = np.array([b[4] == "pull" for b in bonds])
    iu, ju = np.triu_indices(net.n, 1)
    si, sj = net.species[iu], net.species[ju]
    net.pi, net.pj = iu, ju
    net.pk = kmix[si, sj]
    net.pc = 0.5 * (diameter[si] + diameter[sj])
    keep = net.pk > 0
    net.pi, net.pj, net.pk, net.pc = (net.pi[keep], net.pj[keep],
                                      net.pk[keep], net.pc[keep])
    net.bonded = np.zeros(len(net.pi), dtype=bool)
    return net


def exclude_bonded(net):
    """LAMMPS's default special_bonds: no Eq. 1 between bonded beads."""
    code = np.minimum(net.bi, net.bj) * net.n + np.maximum(net.bi, net.bj)
    keep = ~np.isin(net.pi * net.n + net.pj, code)
    net.pi, net.pj, net.pk, net.pc = (net.pi[keep], net.pj[keep],
                                      net.pk[keep], net.pc[keep])


# ---- energy, forces, H v -------------------------------------------------

def active_terms(net, r):
    """Every harmonic term in force: (i, j, k, rest, d, u) for the bonds
    (pull bonds only when stretched) and the overlapping pairs."""
    dr = r[net.pi] - r[net.pj]
    d = np.sqrt(np.einsum("ij,ij->i", dr, dr))
    on = d < net.pc
    i1, j1, k1, l1, d1, dr1 = (net.pi[on], net.pj[on], net.pk[on],
                               net.pc[on], d[on], dr[on])
    db = r[net.bi] - r[net.bj]
    dbn = np.sqrt(np.einsum("ij,ij->i", db, db))
    bon = ~net.bpull | (dbn > net.brest)
    i2, j2, k2, l2, d2, dr2 = (net.bi[bon], net.bj[bon], net.bk[bon] * net.bond_factor,
                               net.brest[bon], dbn[bon], db[bon])
    return (np.concatenate([i1, i2]), np.concatenate([j1, j2]),
            np.concatenate([k1, k2]), np.concatenate([l1, l2]),
            np.concatenate([d1, d2]), np.concatenate([dr1, dr2]))


def energy_forces(net, r, tension):
    i, j, k, l, d, dr = active_terms(net, r)
    energy = np.sum(0.5 * k * (d - l) ** 2)
    energy -= tension * (r[net.pole_max, 0] - r[net.pole_min, 0])
    g = (k * (d - l) / d)[:, None] * dr          # dU/dr_i of each term
    f = np.zeros_like(r)
    np.add.at(f, i, -g)
    np.add.at(f, j, g)
    f[net.pole_max, 0] += tension
    f[net.pole_min, 0] -= tension
    return energy, f


def blocks(net, r):
    """3x3 Hessian blocks B = k [(l/d) u u^T + (1 - l/d) I] of each term."""
    i, j, k, l, d, dr = active_terms(net, r)
    u = dr / d[:, None]
    b = (k * l / d)[:, None, None] * np.einsum("ni,nj->nij", u, u)
    b += (k * (1 - l / d))[:, None, None] * np.eye(3)[None]
    return i, j, b


def hessian_vector(net, r, v):
    i, j, b = blocks(net, r)
    w = np.einsum("nij,nj->ni", b, v[i] - v[j])
    hv = np.zeros_like(r)
    np.add.at(hv, i, w)
    np.add.at(hv, j, -w)
    return hv


def hessian(net, r):
    n = net.n
    i, j, b = blocks(net, r)
    h = np.zeros((n, n, 3, 3))
    np.add.at(h, (i, i), b)
    np.add.at(h, (j, j), b)
    np.add.at(h, (i, j), -b)
    np.add.at(h, (j, i), -b)
    return h.transpose(0, 2, 1, 3).reshape(3 * n, 3 * n)


# ---- T = 0: Newton on the force balance ---------------------------------

def zero_modes(net, r, tension):
    """Exact symmetries of U: the translations and the rotations about the
    centroid that leave the load unchanged (about x for F > 0, all three at
    F = 0)."""
    n = net.n
    c = r - r.mean(axis=0)
    modes = []
    for a in range(3):
        t = np.zeros((n, 3))
        t[:, a] = 1
        modes.append(t.ravel())
    axes = [0] if tension > 0 else [0, 1, 2]
    for a in axes:
        e = np.zeros(3)
        e[a] = 1
        modes.append(np.cross(e, c).ravel())
    q, _ = np.linalg.qr(np.array(modes).T)
    return q


def max_force(f):
    return np.max(np.sqrt(np.einsum("ij,ij->i", f, f)))


def minimise(net, r, tension, tol=1e-9, max_iter=100):
    """Newton steps, each the solution of [H U; U^T 0] [dx; mu] = [f; 0]
    (U: the zero modes, so that no step is a rigid motion), accepted when
    max |f_i| drops; else a damped gradient-flow step."""
    _, f = energy_forces(net, r, tension)
    for _ in range(max_iter):
        res = max_force(f)
        if res <= tol:
            return r, res
        u = zero_modes(net, r, tension)
        m = u.shape[1]
        h = hessian(net, r)
        kkt = np.zeros((3 * net.n + m, 3 * net.n + m))
        kkt[:3 * net.n, :3 * net.n] = h
        kkt[:3 * net.n, 3 * net.n:] = u
        kkt[3 * net.n:, :3 * net.n] = u.T
        rhs = np.concatenate([f.ravel(), np.zeros(m)])
        dx = np.linalg.solve(kkt, rhs)[:3 * net.n].reshape(-1, 3)
        step = 1.0
        while step > 1e-4:
            trial = r + step * dx
            _, ft = energy_forces(net, trial, tension)
            if max_force(ft) < res:
                r, f = trial, ft
                break
            step /= 2
        else:
            # Damped gradient flow: dt below 1/lambda_max.
            dt = 0.5 / np.max(np.abs(np.linalg.eigvalsh(h)))
            for _ in range(200):
                r = r + dt * f
                _, f = energy_forces(net, r, tension)
    raise RuntimeError("no equilibrium at F = %g: max |f_i| = %g" %
                       (tension, max_force(f)))


def observables(net, r):
    shell = r[net.species == 0]
    ext = shell.max(axis=0) - shell.min(axis=0)
    pole = np.linalg.norm(r[net.pole_max] - r[net.pole_min])
    return ext[0], pole, ext[1], ext[2]


# ---- level 3: one Euler-Maruyama step of Eq. 2 ----------------------------

def em_step(net, r, tension, dt, kT, zeta, xi):
    """r + (dt / zeta) f + sqrt(2 kT dt / zeta) xi, xi the (N, 3) standard
    Gaussians of the documented noise for this step (noise() above)."""
    _, f = energy_forces(net, r, tension)
    return r + (dt / zeta) * f + np.sqrt(2 * kT * dt / zeta) * xi


def noise(seed, stage, step, n, wrong):
    """(words (n, 4), Gaussians (n, 3)) of (seed, stage, step): shellbd's
    counter-based noise, or a deliberately wrong one."""
    if wrong == "seed":
        seed += 1
    w = numpy_noise.philox_words(seed, stage, step, n)
    xi = numpy_noise.gaussians(w)
    if wrong == "noise-ulp" and step == 1:
        xi[0, 0] = np.nextafter(xi[0, 0], np.inf)
    return w, xi


# ---- the candidate's files ------------------------------------------------

def read_csv(path):
    with open(path) as f:
        lines = [s for s in f if s.strip() and not s.startswith("#")]
    names = lines[0].strip().split(",")
    rows = [s.strip().split(",") for s in lines[1:]]
    return names, rows


def write_csv(path, header, rows):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("# program = tests/validate_numpy.py (numpy %s)\n"
                % np.__version__)
        f.write(header + "\n")
        for row in rows:
            f.write(",".join(x if isinstance(x, str) else
                             ("%d" % x if isinstance(x, (int, np.integer))
                              else "%.17g" % x) for x in row) + "\n")
    os.replace(tmp, path)


def load(path, wrong):
    net = read_network(path)
    net.bond_factor = 2.0 if wrong == "half-bond" else 1.0
    if wrong == "exclude-bonded":
        exclude_bonded(net)
    return net


def level1(d, wrong):
    for states in sorted(glob.glob(os.path.join(d, "inputs", "*-states.csv"))):
        base = os.path.basename(states)[:-len("-states.csv")]
        net = load(os.path.join(d, "inputs", base + ".net"), wrong)
        names, rows = read_csv(states)
        col = {name: k for k, name in enumerate(names)}
        data = np.array([[float(x) for x in row] for row in rows])
        energies, forces, hvs = [], [], []
        for state in np.unique(data[:, col["state"]]).astype(int):
            sel = data[data[:, col["state"]] == state]
            sel = sel[np.argsort(sel[:, col["bead"]])]
            r = sel[:, [col["x"], col["y"], col["z"]]]
            v = sel[:, [col["vx"], col["vy"], col["vz"]]]
            tension = sel[0, col["tension"]]
            e, f = energy_forces(net, r, tension)
            hv = hessian_vector(net, r, v)
            energies.append((int(state), e))
            forces += [(int(state), b, *f[b]) for b in range(net.n)]
            hvs += [(int(state), b, *hv[b]) for b in range(net.n)]
        write_csv(os.path.join(d, "energy-%s.csv" % base), "state,energy",
                  energies)
        write_csv(os.path.join(d, "forces-%s.csv" % base),
                  "state,bead,fx,fy,fz", forces)
        write_csv(os.path.join(d, "hv-%s.csv" % base),
                  "state,bead,hvx,hvy,hvz", hvs)
        print("level 1: %s: %d states" % (base, len(energies)))


def level2(d, wrong):
    pattern = os.path.join(d, "inputs", "tzero-*-points.csv")
    for points in sorted(glob.glob(pattern)):
        base = os.path.basename(points)[len("tzero-"):-len("-points.csv")]
        net = load(os.path.join(d, "inputs", base + "-start.net"), wrong)
        _, rows = read_csv(points)
        tensions = [float(row[0]) for row in rows]
        r, at, out = net.r.copy(), 0.0, []
        for tension in tensions:
            # Sub-steps of at most 0.1 f0 from the previous equilibrium.
            count = max(1, int(np.ceil((tension - at) / 0.1 - 1e-9)))
            for k in range(1, count + 1):
                r, res = minimise(net, r, at + (tension - at) * k / count)
            at = tension
            e, _ = energy_forces(net, r, tension)
            out.append((tension, *observables(net, r), e))
        write_csv(os.path.join(d, "tzero-%s.csv" % base),
                  "tension,extension,pole_distance,transverse_y,transverse_z,"
                  "energy", out)
        print("level 2: %s: %d tensions" % (base, len(out)))


def read_meta(path):
    meta = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                key, _, value = line[1:].partition("=")
                meta[key.strip()] = value.strip()
    return meta


def level3(d, wrong):
    for points in sorted(glob.glob(os.path.join(d, "inputs", "*-points.csv"))):
        meta = read_meta(points)
        if "validate.steps" not in meta:
            continue
        seed, stage = int(meta["seed"]), int(meta["stage"])
        steps_out = [int(x) for x in meta["validate.steps"].split()]
        net = load(os.path.join(d, "inputs", meta["validate.network"]), None)
        out = os.path.join(d, meta["validate.candidate"])
        rows = []
        if "kT" not in meta:
            for step in steps_out:
                w, xi = noise(seed, stage, step, net.n, wrong)
                rows += [(step, b, *[int(x) for x in w[b]], *xi[b])
                         for b in range(net.n)]
            write_csv(out, "step,bead,w0,w1,w2,w3,xi_x,xi_y,xi_z", rows)
            print("level 3: %s: noise at steps %s"
                  % (meta["validate.candidate"], meta["validate.steps"]))
            continue
        kT, zeta, dt = float(meta["kT"]), float(meta["drag"]), float(meta["dt"])
        tension, steps = float(meta["tension"]), int(meta["steps"])
        r = net.r.copy()
        for step in range(steps + 1):
            if step in steps_out:
                rows += [(step, b, *r[b]) for b in range(net.n)]
            if step < steps:
                _, xi = noise(seed, stage, step, net.n, wrong)
                r = em_step(net, r, tension, dt, kT, zeta, xi)
        write_csv(out, "step,bead,x,y,z", rows)
        print("level 3: %s: %d steps at kT = %g"
              % (meta["validate.candidate"], steps, kT))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("dir")
    p.add_argument("--levels", default="1,2,3")
    p.add_argument("--wrong", choices=["half-bond", "exclude-bonded",
                                       "noise-ulp", "seed"])
    a = p.parse_args()
    levels = a.levels.split(",")
    if "1" in levels:
        level1(a.dir, a.wrong)
    if "2" in levels:
        level2(a.dir, a.wrong)
    if "3" in levels:
        level3(a.dir, a.wrong)
    return 0


if __name__ == "__main__":
    sys.exit(main())
