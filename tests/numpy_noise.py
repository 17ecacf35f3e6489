"""tests/numpy_noise.py: a second implementation of shellbd's counter-based
noise and of its Euler-Maruyama step, in numpy, written from docs/model.md
("Counter-based noise") and docs/validating.md ("Same noise, same
trajectory"), not from the C code.

    python3 numpy_noise.py noise NOISE.csv
        the Philox words and Gaussians `shellbd reference bd --noise-output`
        wrote: the words from numpy.random.Philox, the Gaussians from the
        documented transform, both compared bit for bit;
    python3 numpy_noise.py trajectory NET TRAJ.csv
        the positions of `shellbd reference bd`, re-integrated here with the
        same noise and forces of Eq. 1 summed in another order; the largest
        difference must stay below the bound on round-off growth computed
        along the trajectory (docs/validating.md).

Prints one "ok: ..." or "FAIL: ..." line per check; exit 1 on a failure.
"""
import math
import sys

import numpy as np

EPS = 2.0 ** -53  # unit round-off of binary64

# ---- the noise (docs/model.md, "Counter-based noise") -----------------------

STREAM_BD_NOISE = 1
LN2_HI = float.fromhex("0x1.62e42fee00000p-1")
LN2_LO = float.fromhex("0x1.a39ef35793c76p-33")
SQRT_HALF = float.fromhex("0x1.6a09e667f3bcdp-1")
LOG_C = [2.0 / (2 * k + 1) for k in range(1, 11)]
SIN_C = [(-1) ** k / math.factorial(2 * k + 1) for k in range(1, 9)]
COS_C = [(-1) ** k / math.factorial(2 * k) for k in range(1, 10)]
PI_2_52 = math.pi * 2.0 ** -52


def philox_words(seed, stage, step, n):
    """The four words of beads 0..n-1 at (seed, stage, step): counter
    (bead, step, stage, 0), key (seed, stream).  numpy's Philox adds one to
    its counter before each block, so it starts one below bead 0."""
    counter = (step << 64) | (stage << 128)
    key = seed | (STREAM_BD_NOISE << 64)
    bg = np.random.Philox(key=key, counter=(counter - 1) % 2 ** 256)
    return bg.random_raw(4 * n).reshape(n, 4)


def ln(u):
    m, e = np.frexp(u)
    small = m < SQRT_HALF
    m = np.where(small, 2.0 * m, m)
    e = np.where(small, e - 1, e).astype(np.float64)
    f = m - 1.0
    s = f / (m + 1.0)
    z = s * s
    p = np.full_like(z, LOG_C[9])
    for c in LOG_C[8::-1]:
        p = p * z + c
    return e * LN2_HI + (e * LN2_LO + (2.0 * s + s * (z * p)))


def sincos(y):
    z = y * y
    ps = np.full_like(z, SIN_C[7])
    for c in SIN_C[6::-1]:
        ps = ps * z + c
    pc = np.full_like(z, COS_C[8])
    for c in COS_C[7::-1]:
        pc = pc * z + c
    return y + y * (z * ps), 1.0 + z * pc


def angle(w):
    j = w >> np.uint64(11)
    q = (j >> np.uint64(51)).astype(np.int64)
    t = (j & np.uint64((1 << 51) - 1)).astype(np.int64) - (1 << 50)
    s, c = sincos(t.astype(np.float64) * PI_2_52)
    cos_t = np.choose(q, [c, -s, -c, s])
    sin_t = np.choose(q, [s, c, -s, -c])
    return cos_t, sin_t


def uniform(w):
    return ((w >> np.uint64(11)) + np.uint64(1)).astype(np.float64) * 2.0 ** -53


def gaussians(w):
    """(n, 4) words -> (n, 3) Gaussians x, y, z."""
    rho0 = np.sqrt(-2.0 * ln(uniform(w[:, 0])))
    rho2 = np.sqrt(-2.0 * ln(uniform(w[:, 2])))
    c1, s1 = angle(w[:, 1])
    c3, _ = angle(w[:, 3])
    return np.stack([rho0 * c1, rho0 * s1, rho2 * c3], axis=1)


# ---- input ------------------------------------------------------------------

failures = 0


def report(ok, text):
    global failures
    print(("ok: " if ok else "FAIL: ") + text)
    if not ok:
        failures += 1


def read_csv(path):
    header, rows = {}, []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                key, _, value = line[1:].partition("=")
                header[key.strip()] = value.strip()
            elif not rows and not line[0].isdigit():
                names = line.strip().split(",")
                rows.append(names)
            else:
                rows.append(line.strip().split(","))
    return header, rows[0], rows[1:]


def ulps(a, b):
    return np.abs(a - b) / np.spacing(np.maximum(np.abs(a), np.abs(b)))


def check_noise(path):
    header, names, rows = read_csv(path)
    seed, stage = int(header["seed"]), int(header["stage"])
    step = np.array([int(r[0]) for r in rows])
    bead = np.array([int(r[1]) for r in rows])
    words = np.array([[int(x) for x in r[2:6]] for r in rows], dtype=np.uint64)
    xi = np.array([[float(x) for x in r[6:9]] for r in rows])
    n = int(bead.max()) + 1
    same_words = same_xi = True
    for s in np.unique(step):
        sel = step == s
        w = philox_words(seed, stage, int(s), n)[bead[sel]]
        same_words &= bool(np.array_equal(w, words[sel]))
        g = gaussians(w)
        same_xi &= bool(np.array_equal(g.view(np.uint64), xi[sel].view(np.uint64)))
    report(same_words, "%d Philox blocks (%d steps, seed %d): numpy.random.Philox "
           "gives the same words" % (len(rows), len(np.unique(step)), seed))
    report(same_xi, "%d x 3 Gaussians: the documented transform in numpy gives "
           "the same bits" % len(rows))
    # The polynomials against numpy's ln, sin, cos (libm's or numpy's own):
    # a few ulp apart (each is within ~2 ulp of the exact value).
    u = uniform(words.ravel())
    e_ln = ulps(ln(u), np.log(u))
    e_ln = e_ln[np.isfinite(e_ln) & (u < 1)]
    y = (np.arange(-4096, 4096) + 0.5) * (math.pi / 4 / 4096)
    s, c = sincos(y)
    e_s, e_c = ulps(s, np.sin(y)).max(), ulps(c, np.cos(y)).max()
    report(e_ln.max() <= 4 and e_s <= 4 and e_c <= 4,
           "ln, sin, cos polynomials within 4 ulp of numpy's (measured %.2f, "
           "%.2f, %.2f ulp)" % (e_ln.max(), e_s, e_c))
    # A sanity check of the distribution: 3 x rows standard Gaussians have
    # mean 0 and variance 1 within 5 standard errors.
    g = xi.ravel()
    m, v, k = g.mean(), g.var(), g.size
    report(abs(m) < 5 / math.sqrt(k) and abs(v - 1) < 5 * math.sqrt(2.0 / k),
           "%d Gaussians: mean %.4f, variance %.4f (5 SE: %.4f, %.4f)"
           % (k, m, v, 5 / math.sqrt(k), 5 * math.sqrt(2.0 / k)))


# ---- the trajectory (docs/validating.md, "Same noise, same trajectory") -----


def read_network(path):
    meta, pos, bonds, section = {}, [], [], None
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("#") or not line:
                continue
            if line.startswith("["):
                section = line
                continue
            if section is None:
                key, _, value = line.partition("=")
                meta[key.strip()] = value.strip()
            elif section == "[positions]":
                x, y, z, s = line.split()
                pos.append((float(x), float(y), float(z), int(s)))
            elif section == "[bonds]":
                i, j, l, k, kind = line.split()[:5]
                bonds.append((int(i), int(j), float(l), float(k), kind == "pull"))
    return meta, pos, bonds


SKIN = 1.0  # a, of the candidate pairs of Model.forces


class Model:
    """Eq. 1 (bonds, soft repulsion between all pairs) and the load."""

    def __init__(self, path):
        meta, pos, bonds = read_network(path)
        self.r0 = np.array([p[:3] for p in pos]).T.copy()  # (3, n)
        species = np.array([p[3] for p in pos])
        n_species = int(meta["species"])
        diam = np.empty(n_species)
        kexc = np.empty(n_species)
        for s in range(n_species):
            _, d, k = meta["species.%d" % s].split()
            diam[s], kexc[s] = float(d), float(k)
        ki, kj = kexc[species][:, None], kexc[species][None, :]
        like = species[:, None] == species[None, :]
        if meta["mixing"] == "code":
            kij = 2 * ki * kj / (ki + kj)
        else:
            kij = np.where(like, ki, ki * kj / (ki + kj))
        n = len(pos)
        iu, ju = np.triu_indices(n, 1)
        self.all_i, self.all_j = iu, ju
        self.all_k = kij[iu, ju]
        self.all_c = 0.5 * (diam[species][iu] + diam[species][ju])
        self.reference = None
        b = np.array(bonds, dtype=object)
        self.bi = b[:, 0].astype(np.int64)
        self.bj = b[:, 1].astype(np.int64)
        self.bl = b[:, 2].astype(np.float64)
        self.bk = b[:, 3].astype(np.float64)
        self.bpull = b[:, 4].astype(bool)
        self.pole_min, self.pole_max = int(meta["pole_min"]), int(meta["pole_max"])
        self.n = n

    def forces(self, r, tension, with_scale=True):
        """f (3, n) = -grad U; with_scale: also, per component, the sum S
        over its terms of |k| (d + rest) |dx| / d (a term's size, the
        cancellation in d - rest included) and the number m of terms."""
        n = self.n
        f = np.zeros((3, n))
        scale = np.zeros((3, n))
        count = np.zeros(n)
        parts = []
        # bonds
        dv = r[:, self.bi] - r[:, self.bj]
        d = np.sqrt((dv * dv).sum(axis=0))
        stretch = d - self.bl
        acts = ~(self.bpull & (stretch <= 0))
        parts.append((self.bi, self.bj, dv, d, np.where(acts, self.bk * stretch, 0.0),
                      np.where(acts, self.bk * (d + self.bl), 0.0)))
        # repulsion, all pairs in contact (bonded ones too), from a list of
        # the pairs closer than c + SKIN, kept while no bead has moved more
        # than SKIN / 2 (any pair in contact is then in it)
        if self.reference is None or np.abs(r - self.reference).max() > 0.25 * SKIN:
            dv = r[:, self.all_i] - r[:, self.all_j]
            near = (dv * dv).sum(axis=0) < (self.all_c + SKIN) ** 2
            self.pi, self.pj = self.all_i[near], self.all_j[near]
            self.pk, self.pc = self.all_k[near], self.all_c[near]
            self.reference = r.copy()
        dv = r[:, self.pi] - r[:, self.pj]
        d2 = (dv * dv).sum(axis=0)
        sel = d2 < self.pc * self.pc
        d = np.sqrt(d2[sel])
        c, k = self.pc[sel], self.pk[sel]
        parts.append((self.pi[sel], self.pj[sel], dv[:, sel], d, k * (d - c), k * (d + c)))
        for i, j, dv, d, slope, size in parts:
            ok = d > 0
            i, j, dv, d = i[ok], j[ok], dv[:, ok], d[ok]
            s = -(slope[ok] / d)
            for a in range(3):
                f[a] += np.bincount(i, s * dv[a], n) - np.bincount(j, s * dv[a], n)
                if with_scale:
                    t = size[ok] * np.abs(dv[a]) / d
                    scale[a] += np.bincount(i, t, n) + np.bincount(j, t, n)
            if with_scale:
                count += np.bincount(i, None, n) + np.bincount(j, None, n)
        # the load
        f[0, self.pole_max] += tension
        f[0, self.pole_min] -= tension
        scale[0, self.pole_max] += abs(tension)
        scale[0, self.pole_min] += abs(tension)
        count[self.pole_max] += 1
        count[self.pole_min] += 1
        return f, scale, count


def check_trajectory(network, path):
    header, names, rows = read_csv(path)
    seed, stage = int(header["seed"]), int(header["stage"])
    kT, drag, dt = float(header["kT"]), float(header["drag"]), float(header["dt"])
    tension, steps = float(header["tension"]), int(header["steps"])
    model = Model(network)
    n = model.n
    stored = {}
    for row in rows:
        stored.setdefault(int(row[0]), []).append([float(x) for x in row[2:5]])
    stored = {s: np.array(v).T for s, v in stored.items()}
    r = model.r0.copy()
    same_start = np.array_equal(r, stored[0])
    report(same_start, "%s: step 0 equals the network's positions" % path)
    mobility_dt = dt / drag
    noise = math.sqrt(2 * kT * dt / drag)
    # Round-off growth (docs/validating.md): a twin trajectory from r0
    # moved by one unit round-off per coordinate, with the same noise,
    # measures how the step amplifies a difference of that size; G is the
    # largest amplification seen up to each step.
    rng = np.random.default_rng(2385)
    twin = r * (1 + EPS * rng.choice([-1.0, 1.0], size=r.shape))
    delta0 = math.sqrt(((twin - r) ** 2).sum())
    injected = 0.0     # sum over steps of ||e_n||_2, this step's round-off
    growth = 1.0
    worst, worst_bound, worst_ratio = 0.0, 0.0, 0.0
    worst_step, worst_growth, worst_injected, bound = 0, 1.0, 0.0, 0.0
    for step in range(steps):
        f, scale, count = model.forces(r, tension)
        xi = gaussians(philox_words(seed, stage, step, n)).T
        r_new = r + f * mobility_dt + noise * xi
        # each force component within 2 (10 + m) eps S of the exact one in
        # either order of summation; the update's three roundings within
        # 4 eps of its magnitudes
        e = (2 * (10 + count) * EPS * scale * mobility_dt
             + 4 * EPS * (np.abs(r) + np.abs(f * mobility_dt) + np.abs(noise * xi)))
        injected += math.sqrt((e * e).sum())
        ft, _, _ = model.forces(twin, tension, with_scale=False)
        twin = twin + ft * mobility_dt + noise * xi
        r = r_new
        growth = max(growth, math.sqrt(((twin - r) ** 2).sum()) / delta0)
        if step + 1 in stored:
            bound = SAFETY * growth * injected
            diff = np.abs(r - stored[step + 1]).max()
            if diff > worst:
                worst, worst_bound = diff, bound
                worst_step, worst_growth, worst_injected = step + 1, growth, injected
            worst_ratio = max(worst_ratio, diff / bound)
    report(worst_ratio <= 1,
           "%s: kT = %g, %d steps: max |r_numpy - r_shellbd| = %.3g a at step "
           "%d, within the round-off tolerance there, %.3g a (%g x growth %.3g "
           "x injected round-off %.3g a; largest ratio %.2g); at step %d the "
           "tolerance is %.3g a (growth %.3g, injected %.3g a)"
           % (path, kT, steps, worst, worst_step, worst_bound, SAFETY,
              worst_growth, worst_injected, worst_ratio, steps, bound, growth,
              injected))
    # The tolerance must tell a wrong noise from round-off: one step's
    # noise moves a bead by ~sqrt(2 kT dt / drag).
    report(kT == 0 or max(worst_bound, bound) < 1e-3 * noise,
           "%s: the tolerance (%.3g a at most) is below 1e-3 of one step's "
           "noise (%.3g a)" % (path, max(worst_bound, bound), noise))


# The twin follows one direction of perturbation; round-off excites all of
# them.  A factor 10, fixed before the comparison, covers the difference
# between the dominant direction's growth and that of the twin's.
SAFETY = 10.0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "noise":
        check_noise(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "trajectory":
        check_trajectory(sys.argv[2], sys.argv[3])
    else:
        sys.exit("usage: numpy_noise.py noise NOISE.csv | trajectory NET TRAJ.csv")
    sys.exit(1 if failures else 0)
