# verify/bootstrap.awk: bootstrap CIs over shells for the claims of the
# paper that combine several fits or shells (verify/paper_claims.sh).
# mode = "law" (-v quantity=k1_scaled | k2_scaled | l1 | l2 | l2_over_l1),
# input: fits.csv (of shellbd fit), then its --replicates file:
#   the power law y ~ R^alpha by ordinary least squares of ln y on ln R over
#   the fitted radii (each radius one point: the shells are the unit, and
#   a radius's fit SE is not an independent weight), alpha of the fits and
#   of every replicate, replicate r of each radius drawn independently;
#   l2_over_l1: 4 k2^2 / (k1 + k2)^2 (Eqs. 4-5) averaged over the radii.
# mode = "modes", input: the sweep's shells.csv:
#   f_n(0) ~ n^alpha over n = 2..8 at F = 0, OLS of ln f_n on ln n of the
#   shells' mean f_n at each radius, alpha averaged over radii; B replicates
#   resample the shells of each radius (an LCG seeded with -v seed).
# A replicate whose fit failed, or with a non-positive value to take the
# log of, is a failure; the percentile interval counts failures as -inf for
# its lower end and +inf for its upper end, so failures widen the CI (more
# than 2.5 % of them make it unbounded, printed "-").
# With fewer than min_shells (default 5) shells at a radius there is no CI
# ("-"): a percentile bootstrap of m shells covers far less than 95 % when
# m is that small (3 shells have 10 distinct resamples).
# Output: "estimate ci_low ci_high failures replicates points".
BEGIN { FS = ","; if (mode == "") mode = "law"; x = seed + 0; if (min_shells == "") min_shells = 5; fewest = 1e9 }
function q_of(k1, k2, l1, l2, sigma, kbond) {
  if (quantity == "k1_scaled") return k1 / (sigma * sqrt(kbond))
  if (quantity == "k2_scaled") return k2 / kbond
  if (quantity == "l1") return l1
  if (quantity == "l2") return l2
  return 4 * k2 * k2 / ((k1 + k2) * (k1 + k2))
}
function isnum(v) { return v ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
# the slope of ln y on ln x over points 1..np (ax[], ay[] already logs)
function ols(np,    i, mx, my, sxx, sxy) {
  mx = my = 0; for (i = 1; i <= np; i++) { mx += ax[i]; my += ay[i] }
  mx /= np; my /= np; sxx = sxy = 0
  for (i = 1; i <= np; i++) { sxx += (ax[i] - mx) ^ 2; sxy += (ax[i] - mx) * (ay[i] - my) }
  return sxy / sxx
}
function lcg() { x = (1103515245 * x + 12345) % 2147483648; return x / 2147483648 }
FNR == 1 { file++; header = 0 }
/^#/ { next }
!header { delete col; for (i = 1; i <= NF; i++) col[$i] = i; header = 1; next }
mode == "law" && file == 1 {
  key = $col["radius"]; radius[++nr] = key + 0; rkey[nr] = key
  sig[key] = $col["beads"] / ($col["radius"] ^ 2); kb[key] = $col["kbond"]
  if ($col["shells"] + 0 < fewest) fewest = $col["shells"] + 0
  v[key] = q_of($col["k1"], $col["k2"], $col["l1"], $col["l2"], sig[key], kb[key]); next
}
mode == "law" && file == 2 {
  key = $col["radius"]; r = $col["replicate"] + 0; if (r + 1 > B) B = r + 1
  ok = isnum($col["k1"]) && isnum($col["k2"]) && isnum($col["l1"]) && isnum($col["l2"])
  rv[key, r] = ok ? q_of($col["k1"], $col["k2"], $col["l1"], $col["l2"], sig[key], kb[key]) : "fail"
  next
}
mode == "modes" && $col["force"] + 0 == 0 {
  key = $col["radius"]; if (!(key in seenr)) { seenr[key] = 1; rkey[++nr] = key }
  s = ++ns[key]
  for (n = 2; n <= 8; n++) fm[key, s, n] = $col["f" n]
}
function estimate_law(src, r,    i, np, val, sum) {   # src "fit" or replicate r
  np = 0; sum = 0
  for (i = 1; i <= nr; i++) {
    val = src == "fit" ? v[rkey[i]] : rv[rkey[i], r]
    if (val == "fail" || val == "" || !(val > 0)) return "fail"
    np++; ax[np] = log(radius[i]); ay[np] = log(val); sum += val
  }
  if (quantity == "l2_over_l1") return sum / np
  return np >= 3 ? ols(np) : "fail"
}
function estimate_modes(pick,    i, key, s, n, np, mean, sum, count) {
  sum = count = 0
  for (i = 1; i <= nr; i++) {
    key = rkey[i]; np = 0
    for (n = 2; n <= 8; n++) {
      mean = 0
      for (s = 1; s <= ns[key]; s++) mean += fm[key, pick ? draw[key, s] : s, n]
      mean /= ns[key]
      if (!(mean > 0)) return "fail"
      np++; ax[np] = log(n); ay[np] = log(mean)
    }
    sum += ols(np); count++
  }
  return count > 0 ? sum / count : "fail"
}
END {
  if (mode == "modes") {
    B = replicates + 0
    est = estimate_modes(0)
    for (r = 0; r < B; r++) {
      for (i = 1; i <= nr; i++) { key = rkey[i]; for (s = 1; s <= ns[key]; s++) draw[key, s] = 1 + int(lcg() * ns[key]) }
      rep[r] = estimate_modes(1)
    }
    points = nr
    for (i = 1; i <= nr; i++) if (ns[rkey[i]] < fewest) fewest = ns[rkey[i]]
  } else {
    est = estimate_law("fit"); for (r = 0; r < B; r++) rep[r] = estimate_law("rep", r)
    points = nr
  }
  good = fails = 0
  for (r = 0; r < B; r++) if (rep[r] == "fail") fails++; else vals[++good] = rep[r]
  # sort the successful replicates
  for (i = 2; i <= good; i++) { t = vals[i]; for (j = i - 1; j >= 1 && vals[j] > t; j--) vals[j + 1] = vals[j]; vals[j + 1] = t }
  # percentile ends with the failures at -inf (low) and +inf (high):
  # the 2.5 % point of B values is the ceil(0.025 B)-th smallest
  kl = int(0.025 * B); if (kl < 0.025 * B) kl++; if (kl < 1) kl = 1
  kh = B + 1 - kl
  lo = kl - fails >= 1 ? vals[kl - fails] : "-"
  hi = kh <= good ? vals[kh] : "-"
  if (est == "fail" || B == 0) { est = "none"; lo = hi = "-" }
  if (fewest < min_shells) lo = hi = "-"
  printf "%s %s %s %d %d %d\n", est == "none" ? est : sprintf("%.6g", est), lo == "-" ? lo : sprintf("%.6g", lo), hi == "-" ? hi : sprintf("%.6g", hi), fails, B, points
}
