# verify/jumps.awk: the strain jump of each branch of a sweep's per-shell
# table (shells.csv), as a claim of the paper needs it tested.  Run by
# verify_jumps (verify/lib.sh), which prepends the t quantiles of
# verify_t_awk.
#
# The jump of interval i is buckling's contrast (shellbd/buckling.h):
#   J_i = (e_{i+1} - e_i) - h_i (s_{i-1} + s_{i+1}) / 2,
# e the strain, s the neighbouring slopes, here of each shell's own strains
# e_s(F) = (L_s(F) - L_s(0)) / L_s(0), so that every SE is paired over the
# shells (the shells are the independent unit).  Two tests, each free of the
# look-elsewhere effect:
#   all:   the interval of the largest mean J over all shells, with a
#          simultaneous interval over the m intervals scanned (Bonferroni:
#          t at 1 - 0.05/m two-sided, shells - 1 dof), for J and for the raw
#          step e_{i+1} - e_i (the paper's "~20 % in strain" is a raw step);
#   split: the interval located on the even-numbered shells (A) and every
#          change measured on the odd-numbered ones (B) with an ordinary 95 %
#          t interval, since B did not choose it: J, the raw step, and the
#          same contrast of L_perp, of F_0 and of F_2 + ... + F_8 (Eq. 8,
#          F_n = f_n / (L_perp f_n(0)), f_n(0) the mean of B at F = 0).
# Output: one line per branch, "key=value" words; the SE and interval "-"
# where a half has fewer than 2 shells (the mean "-" where it has none).
BEGIN { FS = "," }
/^#/ { next }
!header { for (i = 1; i <= NF; i++) col[$i] = i; header = 1; next }
{
  key = $col["beads"] "/" $col["radius"] "/" $col["kT"] "/" $col["preset"] "/" $col["direction"]
  if (!(key in seen)) { seen[key] = 1; keys[++nkeys] = key }
  F = $col["force"] + 0; s = $col["shell"] + 0
  if (!((key, F) in hasF)) { hasF[key, F] = 1; forces[key, ++nF[key]] = F }
  if (!((key, s) in hasS)) { hasS[key, s] = 1; shells[key, ++nS[key]] = s }
  L[key, s, F] = $col["extension"]; T[key, s, F] = $col["transverse"]
  for (n = 0; n <= 8; n++) f[key, s, F, n] = $col["f" n]
}
function coefficients(k, i,    h, left, right) {   # c[0..3] on e_{i-1..i+2}
  h = x[i + 1] - x[i]
  left = h / (2 * (x[i] - x[i - 1])); right = h / (2 * (x[i + 2] - x[i + 1]))
  c[0] = left; c[1] = -1 - left; c[2] = 1 + right; c[3] = -right
}
function contrast(v, s, i,    k, sum) {   # v[s, j]: sum_k c_k v_{i-1+k}
  sum = 0; for (k = 0; k < 4; k++) sum += c[k] * v[s, i - 1 + k]; return sum
}
# mean, paired SE and interval of the values w[1..nw] at two-sided level lev
function summary(name, lev,    k, m, ss, se, q) {
  if (nw < 1) { out = out " " name "=- " name "_se=- " name "_lo=- " name "_hi=-"; return }
  m = 0; for (k = 1; k <= nw; k++) m += w[k]; m /= nw
  if (nw < 2) { out = out sprintf(" %s=%.6g %s_se=- %s_lo=- %s_hi=-", name, m, name, name, name); return }
  ss = 0; for (k = 1; k <= nw; k++) ss += (w[k] - m) ^ 2
  se = sqrt(ss / (nw - 1) / nw); q = tquantile(nw - 1, lev)
  out = out sprintf(" %s=%.6g %s_se=%.4g %s_lo=%.6g %s_hi=%.6g", name, m, name, se, name, m - q * se, name, m + q * se)
}
END {
  for (b = 1; b <= nkeys; b++) {
    key = keys[b]; n = nF[key]
    for (j = 1; j <= n; j++) xs[j] = forces[key, j]
    # ascending tensions x[0..n-1]
    for (j = 1; j <= n; j++) for (k = j + 1; k <= n; k++) if (xs[k] < xs[j]) { t = xs[j]; xs[j] = xs[k]; xs[k] = t }
    for (j = 0; j < n; j++) x[j] = xs[j + 1]
    delete e; delete lp; delete fn
    nA = nB = 0
    for (q = 1; q <= nS[key]; q++) {
      s = shells[key, q]
      if (s % 2 == 0) A[++nA] = s; else B[++nB] = s
      L0 = L[key, s, x[0]]
      for (j = 0; j < n; j++) { e[s, j] = (L[key, s, x[j]] - L0) / L0; lp[s, j] = T[key, s, x[j]] }
    }
    m = n - 3
    out = "branch=" key " tensions=" n " intervals=" m " shells=" nS[key] " A=" nA " B=" nB
    if (m < 1) { print out; continue }
    # all shells: the largest mean J, Bonferroni over the m intervals
    best = -1e300
    for (i = 1; i + 2 < n; i++) {
      coefficients(key, i); sum = 0
      for (q = 1; q <= nS[key]; q++) sum += contrast(e, shells[key, q], i)
      if (sum > best) { best = sum; bi = i }
    }
    coefficients(key, bi)
    out = out sprintf(" all_F_low=%g all_F_high=%g", x[bi], x[bi + 1])
    nw = 0; for (q = 1; q <= nS[key]; q++) w[++nw] = contrast(e, shells[key, q], bi)
    summary("all_jump", 1 - 0.05 / m)
    nw = 0; for (q = 1; q <= nS[key]; q++) { s = shells[key, q]; w[++nw] = e[s, bi + 1] - e[s, bi] }
    summary("all_raw", 1 - 0.05 / m)
    # split: located on A, measured on B
    best = -1e300
    for (i = 1; i + 2 < n; i++) {
      coefficients(key, i); sum = 0
      for (q = 1; q <= nA; q++) sum += contrast(e, A[q], i)
      if (sum > best) { best = sum; ai = i }
    }
    coefficients(key, ai)
    out = out sprintf(" split_F_low=%g split_F_high=%g", x[ai], x[ai + 1])
    nw = 0; for (q = 1; q <= nB; q++) w[++nw] = contrast(e, B[q], ai)
    summary("split_jump", 0.95)
    nw = 0; for (q = 1; q <= nB; q++) { s = B[q]; w[++nw] = e[s, ai + 1] - e[s, ai] }
    summary("split_raw", 0.95)
    nw = 0; for (q = 1; q <= nB; q++) w[++nw] = contrast(lp, B[q], ai)
    summary("split_Lperp", 0.95)
    for (k = 0; k <= 8; k++) { ref[k] = 0; for (q = 1; q <= nB; q++) ref[k] += f[key, B[q], x[0], k] / nB }
    for (q = 1; q <= nB; q++) for (j = 0; j < n; j++) {
      s = B[q]
      fn0[s, j] = ref[0] > 0 ? f[key, s, x[j], 0] / (lp[s, j] * ref[0]) : 0
      rise = 0; for (k = 2; k <= 8; k++) if (ref[k] > 0) rise += f[key, s, x[j], k] / (lp[s, j] * ref[k])
      fr[s, j] = rise
    }
    nw = 0; for (q = 1; q <= nB; q++) w[++nw] = contrast(fn0, B[q], ai)
    summary("split_F0", 0.95)
    nw = 0; for (q = 1; q <= nB; q++) w[++nw] = contrast(fr, B[q], ai)
    summary("split_rise", 0.95)
    print out
  }
}
