"""An independent numpy statement of SPEC sections 2-6 (and 11's specific informations),
for cross-checking the plugin.

Written from the SPEC, not from the C++: plain loops over numpy arrays, float64
throughout. Slow but obvious.
"""
import numpy as np

# Every strategy decided by a rule on two maps: SPEC 6's 16 and SPEC 11's MI2 NMI2 MI3 NMI3
# (indices 0-19). AUTO (index 20) is decided otherwise and is not listed here.
STRATEGIES = ["MCE", "NMCE", "MMI", "NMMI", "MER", "NMER", "MEE", "NMEE",
              "CEMTT", "CELTT", "MIMTT", "MILTT", "ERMTT", "ERLTT", "EEMTT", "EELTT",
              "MI2", "NMI2", "MI3", "NMI3"]


def is_asymmetric(strategy):
    return strategy.endswith("MTT") or strategy.endswith("LTT")


def measure_of(strategy):
    """CE, MI, ER, EE, I2 or I3: MCE/NMCE (MI2/NMI2) name it after the M or NM, CEMTT/CELTT
    first."""
    if is_asymmetric(strategy):
        return strategy[:2]
    return strategy[2:] if strategy.startswith("NM") else strategy[1:]


def quantize(values, bins, valid=None):
    """SPEC 2: bin = min(N-1, floor((v-lo)/(hi-lo)*N)); -1 where invalid."""
    v = values.astype(np.float64)
    ok = np.isfinite(v) if valid is None else (valid & np.isfinite(v))
    lo, hi = v[ok].min(), v[ok].max()
    out = np.full(v.shape, -1, dtype=np.int64)
    if hi == lo:
        out[ok] = 0
    else:
        out[ok] = np.minimum(bins - 1, np.floor((v[ok] - lo) / (hi - lo) * bins)).astype(np.int64)
    return out


def channel_maps(qa, qb, bins):
    """SPEC 3: per-voxel CE_A, CE_B, MI_A, MI_B (NaN where either model is invalid) and globals."""
    both = (qa >= 0) & (qb >= 0)
    joint = np.bincount(qa[both] * bins + qb[both], minlength=bins * bins).reshape(bins, bins).astype(np.float64)
    p = joint / joint.sum()
    pa, pb = p.sum(axis=1), p.sum(axis=0)

    def conditional_rows(pj):
        """Each non-empty row i of pj as (i, p(.|i), where p(.|i) > 0)."""
        for i in range(pj.shape[0]):
            row = pj[i]
            if row.sum() == 0:
                continue
            cond = row / row.sum()
            yield i, cond, cond > 0

    def per_row(pj, marg_other):
        ce = np.full(pj.shape[0], np.nan)
        mi = np.full(pj.shape[0], np.nan)
        for i, cond, nz in conditional_rows(pj):
            ce[i] = -np.sum(cond[nz] * np.log2(cond[nz]))
            mi[i] = np.sum(cond[nz] * np.log2(cond[nz] / marg_other[nz]))
        return ce, mi

    ce_a, mi_a = per_row(p, pb)
    ce_b, mi_b = per_row(p.T, pa)

    def entropy(q):
        q = q[q > 0]
        return -np.sum(q * np.log2(q))

    g = {"H_A": entropy(pa), "H_B": entropy(pb), "H_AB": entropy(p.ravel())}
    g["H_B_given_A"] = g["H_AB"] - g["H_A"]
    g["H_A_given_B"] = g["H_AB"] - g["H_B"]
    g["MI_AB"] = g["H_A"] + g["H_B"] - g["H_AB"]

    # SPEC 11: I2(x) = H(Y) - H(Y|x) (H(Y|x) is CE above), I3(x) = sum_y p(y|x) I2(y).
    i2_a = g["H_B"] - ce_a
    i2_b = g["H_A"] - ce_b

    def specific3(pj, i2_other):
        out = np.full(pj.shape[0], np.nan)
        for i, cond, nz in conditional_rows(pj):
            out[i] = np.sum(cond[nz] * i2_other[nz])
        return out

    i3_a = specific3(p, i2_b)
    i3_b = specific3(p.T, i2_a)

    def to_voxels(table, q):
        out = np.full(q.shape, np.nan)
        out[both] = table[q[both]]
        return out

    return {"CE_A": to_voxels(ce_a, qa), "CE_B": to_voxels(ce_b, qb),
            "MI_A": to_voxels(mi_a, qa), "MI_B": to_voxels(mi_b, qb),
            "I2_A": to_voxels(i2_a, qa), "I2_B": to_voxels(i2_b, qb),
            "I3_A": to_voxels(i3_a, qa), "I3_B": to_voxels(i3_b, qb)}, g


def higher_order_maps(q, dims, bins):
    """SPEC 4: ER and EE maps of one model; q is flat (x fastest), dims = (nx, ny, nz)."""
    nx, ny, nz = dims
    vol = q.reshape(nz, ny, nx)  # [z, y, x]
    codes, lows = [], []
    blocks = []  # per axis: (x1, x2, x3, ok) arrays of the forward blocks
    for axis in (2, 1, 0):  # x, y, z in [z,y,x] indexing
        n = vol.shape[axis]
        if n < 3:
            blocks.append(None)
            continue
        take = lambda s: np.take(vol, np.arange(s, s + n - 2), axis=axis)
        x1, x2, x3 = take(0), take(1), take(2)
        ok = (x1 >= 0) & (x2 >= 0) & (x3 >= 0)
        blocks.append((x1, x2, x3, ok))
        f = ((x1 * bins + x2) * bins + x3)[ok]
        r = ((x3 * bins + x2) * bins + x1)[ok]
        codes.extend([f, r])
    ER_sum = np.zeros(vol.shape)
    ER_n = np.zeros(vol.shape)
    EE_sum = np.zeros(vol.shape)
    EE_n = np.zeros(vol.shape)
    if not codes:
        nan = np.full(q.shape, np.nan)
        return nan, nan.copy()
    all3 = np.concatenate(codes)
    keys3, counts3 = np.unique(all3, return_counts=True)
    keys12, counts12 = np.unique(all3 // bins, return_counts=True)  # (x1, x2)
    keys13, counts13 = np.unique((all3 // (bins * bins)) * bins + all3 % bins, return_counts=True)
    keys23, counts23 = np.unique(all3 % (bins * bins), return_counts=True)

    def look(keys, counts, c):
        return counts[np.searchsorted(keys, c)].astype(np.float64)

    for axis, blk in zip((2, 1, 0), blocks):
        if blk is None:
            continue
        x1, x2, x3, ok = blk
        n = vol.shape[axis]
        fwd = (x1 * bins + x2) * bins + x3
        rev = (x3 * bins + x2) * bins + x1
        p3 = np.where(ok, look(keys3, counts3, np.where(ok, fwd, keys3[0])), np.nan)
        p12f = np.where(ok, look(keys12, counts12, np.where(ok, x1 * bins + x2, keys12[0])), np.nan)
        p12r = np.where(ok, look(keys12, counts12, np.where(ok, x3 * bins + x2, keys12[0])), np.nan)
        p13 = np.where(ok, look(keys13, counts13, np.where(ok, x1 * bins + x3, keys13[0])), np.nan)
        p23 = np.where(ok, look(keys23, counts23, np.where(ok, x2 * bins + x3, keys23[0])), np.nan)
        er_end = -np.log2(p3 / p12f)  # block ends at x3's voxel
        er_start = -np.log2(p3 / p12r)  # reversed block ends at x1's voxel
        ee = -np.log2(p3 ** 3 / (p12f * p13 * p23))

        def add(acc, cnt, values, start):
            sl = [slice(None)] * 3
            sl[axis] = slice(start, start + n - 2)
            good = np.isfinite(values)
            acc[tuple(sl)] += np.where(good, values, 0.0)
            cnt[tuple(sl)] += good

        add(ER_sum, ER_n, er_end, 2)
        add(ER_sum, ER_n, er_start, 0)
        add(EE_sum, EE_n, ee, 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        er = np.where(ER_n > 0, ER_sum / ER_n, np.nan)
        ee = np.where(EE_n > 0, EE_sum / EE_n, np.nan)
    return er.reshape(-1), ee.reshape(-1)


def quantile_rank(q, n):
    """k = ceil(q/100 * n), with floating error snapped away (10% of 1000 is 100)."""
    x = q * n / 100.0
    r = round(x)
    k = r if abs(x - r) <= 1e-12 * max(1.0, abs(x)) else int(np.ceil(x))
    return int(min(max(k, 0), n))


def normalize_collapse(m, cmin, cmax):
    """SPEC 5. The q% quantile is the k-th smallest value, k = ceil(q/100 * n); values at or
    below the CollapseMin quantile become 0, at or above the (100 - CollapseMax) quantile 1."""
    out = np.full(m.shape, np.nan)
    ok = np.isfinite(m)
    v = m[ok].astype(np.float64)
    lo, hi = v.min(), v.max()
    norm = np.zeros(v.shape) if hi == lo else (v - lo) / (hi - lo)
    s = np.sort(v)
    n = v.size
    if cmin > 0:
        k = quantile_rank(cmin, n)
        if k > 0:
            norm[v <= s[k - 1]] = 0.0
    if cmax > 0:
        k = max(1, quantile_rank(100.0 - cmax, n))
        norm[v >= s[k - 1]] = 1.0
    out[ok] = norm
    return out


def decide(strategy, ma, mb, valid_a, valid_b, reference="A", threshold=0.0):
    """SPEC 6 plus the NaN/validity rules of SPEC 1; returns Source (0 = A, 1 = B)."""
    with np.errstate(invalid="ignore"):
        if strategy in ("MCE", "NMCE"):
            choose_a = ma <= mb
        elif strategy in ("MMI", "NMMI", "MI2", "NMI2", "MI3", "NMI3"):
            choose_a = ma >= mb
        elif strategy in ("MER", "NMER", "MEE", "NMEE"):
            choose_a = ma > mb
        else:
            mr = ma if reference == "A" else mb
            passes = mr > threshold if strategy[2:4] == "MT" else mr < threshold
            choose_r = passes
            choose_a = choose_r if reference == "A" else ~choose_r
    na, nb = np.isnan(ma), np.isnan(mb)
    if not is_asymmetric(strategy):
        choose_a = np.where(na & ~nb, False, np.where(nb & ~na, True, choose_a))
    else:
        # asymmetric: a NaN reference measure fails the test, so the other model shows
        nr = na if reference == "A" else nb
        choose_a = np.where(nr, reference != "A", choose_a)
    if not is_asymmetric(strategy):
        # neither measure describes the voxel: A, unless only B is valid
        choose_a = np.where(na & nb, valid_a | ~valid_b, choose_a)
    # a chosen model that is not valid gives way to a valid other one
    choose_a = np.where(choose_a & ~valid_a & valid_b, False, choose_a)
    choose_a = np.where(~choose_a & ~valid_b & valid_a, True, choose_a)
    choose_a = np.where(~valid_a & ~valid_b, True, choose_a)
    return np.where(choose_a, 0, 1).astype(np.uint8)
