"""numpy re-implementation of SPEC 11's foreground and of the AUTO rule
(Filters/Core/Foreground.h, Filters/Core/AutoFusion.h), written from the documented rule,
for the tests to compare the C++ against. Arrays are in VTK order (x fastest), shaped
(nz, ny, nx)."""
import numpy as np

DEVIATIONS = 6.0
CLASSES = 6
ITERATIONS = 2000
MEAN_TOLERANCE = 1e-3
SHARE_TOLERANCE = 1e-6
MIN_VARIANCE = 0.25
FIT_BINS = 64
DUPLICATE_DISTANCE = 1.0  # shared deviations: two classes on one cluster
RESEED_ROUNDS = 1
RESEED_CANDIDATES = 8
DOMINANT_SHARE = 0.5
TIE = 0.5


def boundary_mask(shape):
    """True on the grid's boundary voxels; an axis of one voxel has no boundary."""
    mask = np.zeros(shape, bool)
    for axis, n in enumerate(shape):
        if n > 1:
            index = [slice(None)] * 3
            index[axis] = 0
            mask[tuple(index)] = True
            index[axis] = n - 1
            mask[tuple(index)] = True
    return mask


PADDING_FACE_SHARE = 4        # a quarter or more of the faces at the exact minimum
PADDED_NOISE_FACE_SHARE = 10  # and a tenth or more above it
PADDED_NOISE_RANGE_SHARE = 0.25
RIM_DEPTH = 2


def _median_spread(faces):
    median = float(np.median(faces))
    return median, 1.4826 * float(np.median(np.abs(faces - median)))


def background_level(values, valid):
    """(found, level, minimum) of one model, from its valid boundary voxels and valid
    range; with padding (a quarter of the faces at the exact minimum), the level of the
    faces above it when they are a narrow noise band."""
    faces = values[boundary_mask(values.shape) & valid].astype(np.float64)
    if faces.size == 0 or not valid.any():
        return False, 0.0, 0.0
    lo, hi = float(values[valid].min()), float(values[valid].max())
    above = faces[faces > lo]
    at_minimum = faces.size - above.size
    if at_minimum > 0 and at_minimum * PADDING_FACE_SHARE >= faces.size and \
            above.size * PADDED_NOISE_FACE_SHARE >= faces.size:
        median, spread = _median_spread(above)
        level = median + DEVIATIONS * spread
        if level < median + (hi - median) / 2.0 and \
                DEVIATIONS * spread <= (hi - median) * PADDED_NOISE_RANGE_SHARE:
            return True, level, lo
    median, spread = _median_spread(faces)
    level = median + DEVIATIONS * spread
    return level < lo + (hi - lo) / 2.0, level, lo


def _neighbour_of(mask):
    """True where a 6-neighbour inside the grid is True."""
    out = np.zeros(mask.shape, bool)
    for axis in range(3):
        if mask.shape[axis] > 1:
            out[tuple(slice(1, None) if k == axis else slice(None) for k in range(3))] |= \
                mask[tuple(slice(None, -1) if k == axis else slice(None) for k in range(3))]
            out[tuple(slice(None, -1) if k == axis else slice(None) for k in range(3))] |= \
                mask[tuple(slice(1, None) if k == axis else slice(None) for k in range(3))]
    return out


def foreground(a, b, overlap=None):
    """1 for foreground, 0 for background (uint8), shaped like a: the fill of the voxels
    low in both models from the boundary, then the rim (RIM_DEPTH steps into the voxels
    one model reads as background, above its exact minimum)."""
    overlap = np.ones(a.shape, bool) if overlap is None else overlap.astype(bool)
    low = np.ones(a.shape, bool)
    any_low = np.zeros(a.shape, bool)
    for values in (a, b):
        valid = overlap & np.isfinite(values)
        found, level, minimum = background_level(values, valid)
        if not found:
            return np.ones(a.shape, np.uint8)
        v = values.astype(np.float64)
        low &= ~(valid & (v > level))
        any_low |= valid & (v <= level) & (v > minimum)
    background = low & boundary_mask(a.shape)
    while True:
        grown = (background | _neighbour_of(background)) & low
        if (grown == background).all():
            break
        background = grown
    for _ in range(RIM_DEPTH):
        background = background | (_neighbour_of(background) & any_low)
    return (~background).astype(np.uint8)


def _responsibilities(i, j, share, mean_a, mean_b, var_a, var_b):
    alive = share > 0
    ll = np.full((i.size, share.size), -np.inf)
    ll[:, alive] = (-0.5 * ((i[:, None] - mean_a[None, alive]) ** 2 / var_a
                            + (j[:, None] - mean_b[None, alive]) ** 2 / var_b) + np.log(share[alive])[None])
    d = ll - ll.max(1, keepdims=True)
    r = np.where(d > -60.0, np.exp(np.maximum(d, -60.0)), 0.0)  # below e^-60 of the best: none
    return r / r.sum(1, keepdims=True)


def _em(i, j, weight, share, mean_a, mean_b, var_a, var_b, iterations):
    """EM steps to convergence (at most `iterations`); returns the mixture and the steps."""
    steps = 0
    while steps < iterations:
        before = (mean_a.copy(), mean_b.copy(), share.copy())
        steps += 1
        r = _responsibilities(i, j, share, mean_a, mean_b, var_a, var_b)
        wr = r * weight[:, None]
        mass = wr.sum(0)
        share = mass / mass.sum()
        live = mass > 0
        mean_a = np.where(live, (wr * i[:, None]).sum(0) / np.where(live, mass, 1), mean_a)
        mean_b = np.where(live, (wr * j[:, None]).sum(0) / np.where(live, mass, 1), mean_b)
        var_a = max(MIN_VARIANCE, float((wr * (i[:, None] - mean_a[None]) ** 2).sum() / mass.sum()))
        var_b = max(MIN_VARIANCE, float((wr * (j[:, None] - mean_b[None]) ** 2).sum() / mass.sum()))
        moved = max(np.abs(mean_a - before[0]).max(), np.abs(mean_b - before[1]).max())
        if moved < MEAN_TOLERANCE and np.abs(share - before[2]).max() < SHARE_TOLERANCE:
            break
    return (share, mean_a, mean_b, var_a, var_b), steps


def _log_likelihood(i, j, weight, m):
    share, mean_a, mean_b, var_a, var_b = m
    alive = share > 0
    t = np.full((i.size, share.size), -np.inf)
    t[:, alive] = np.log(share[alive])[None] - ((i[:, None] - mean_a[None, alive]) ** 2 / (2 * var_a)
                                                + (j[:, None] - mean_b[None, alive]) ** 2 / (2 * var_b))
    top = t.max(1)
    return float((weight * (top + np.log(np.exp(t - top[:, None]).sum(1)))).sum()) - 0.5 * np.log(var_a * var_b)


def _closest_pair(m):
    share, mean_a, mean_b, var_a, var_b = m
    best, pair = DUPLICATE_DISTANCE ** 2, None
    for c in range(share.size):
        for q in range(c + 1, share.size):
            if share[c] > 0 and share[q] > 0:
                d = (mean_a[q] - mean_a[c]) ** 2 / var_a + (mean_b[q] - mean_b[c]) ** 2 / var_b
                if d < best:
                    best, pair = d, (c, q)
    return pair


def _merge(m, keep, freed):
    share, mean_a, mean_b, var_a, var_b = (m[0].copy(), m[1].copy(), m[2].copy(), m[3], m[4])
    total = share[keep] + share[freed]
    if total > 0:
        mean_a[keep] = (share[keep] * mean_a[keep] + share[freed] * mean_a[freed]) / total
        mean_b[keep] = (share[keep] * mean_b[keep] + share[freed] * mean_b[freed]) / total
    share[keep], share[freed] = total, 0.0
    return share, mean_a, mean_b, var_a, var_b


def _reseed_round(i, j, weight, m, steps_left):
    """SMEM's merge and restart (AutoFusion.h): (mixture, steps left, improved)."""
    pair = _closest_pair(m)
    if pair is None:
        return m, steps_left, False
    keep, freed = pair
    merged = _merge(m, keep, freed)
    share, mean_a, mean_b, var_a, var_b = merged
    alive = share > 0
    d2 = (i[:, None] - mean_a[None]) ** 2 / var_a + (j[:, None] - mean_b[None]) ** 2 / var_b
    own = d2[:, keep]
    nearest = np.all(~alive[None] | (d2 >= own[:, None]), axis=1)
    score = weight * np.where(nearest, own, 0.0)
    order = sorted(range(i.size), key=lambda x: (-score[x], x))[:RESEED_CANDIDATES]
    best, result, improved = _log_likelihood(i, j, weight, m), m, False
    for x in (x for x in order if score[x] > 0):
        if steps_left <= 0:
            break
        s2, a2, b2 = share.copy(), mean_a.copy(), mean_b.copy()
        a2[freed], b2[freed] = i[x], j[x]
        s2[freed] = min(weight[x], 0.5 * share[keep])
        s2[keep] = share[keep] - s2[freed]
        candidate, steps = _em(i, j, weight, s2, a2, b2, var_a, var_b, steps_left)
        steps_left -= steps
        likelihood = _log_likelihood(i, j, weight, candidate)
        if likelihood > best:
            best, result, improved = likelihood, candidate, True
    return result, steps_left, improved


def fit_auto_rule(joint, classes=CLASSES, iterations=ITERATIONS):
    """joint: (binsA, binsB) integer counts. Returns a dict of the rule."""
    bins_a, bins_b = joint.shape
    fa, fb = -(-bins_a // FIT_BINS), -(-bins_b // FIT_BINS)  # merge factors (ceil)
    ca, cb = -(-bins_a // fa), -(-bins_b // fb)
    coarse = np.zeros((ca, cb), np.int64)
    np.add.at(coarse, (np.arange(bins_a)[:, None] // fa, np.arange(bins_b)[None, :] // fb), joint)
    I, J = np.nonzero(coarse)
    weight = coarse[I, J].astype(np.float64) / float(joint.sum())
    i = I.astype(np.float64) * fa + (fa - 1) / 2.0
    j = J.astype(np.float64) * fb + (fb - 1) / 2.0
    nearest = np.full(i.size, np.inf)
    pick = int(np.argmax(weight))
    mean_a, mean_b = [], []
    for _ in range(classes):
        mean_a.append(i[pick])
        mean_b.append(j[pick])
        nearest = np.minimum(nearest, (i - i[pick]) ** 2 + (j - j[pick]) ** 2)
        score = weight * nearest
        if score.max() <= 0:
            break
        pick = int(np.argmax(score))
    k = len(mean_a)
    m, steps = _em(i, j, weight, np.full(k, 1.0 / k), np.array(mean_a), np.array(mean_b), 4.0, 4.0,
                   iterations)
    steps_left = iterations - steps
    for _ in range(RESEED_ROUNDS):
        m, steps_left, improved = _reseed_round(i, j, weight, m, steps_left)
        if not improved:
            break
    steps = iterations - steps_left
    while _closest_pair(m) is not None:
        m = _merge(m, *_closest_pair(m))
    live = m[0] > 0
    share, mean_a, mean_b, var_a, var_b = m[0][live], m[1][live], m[2][live], m[3], m[4]
    k = share.size
    r = _responsibilities(i, j, share, mean_a, mean_b, var_a, var_b)
    wr = r * weight[:, None]
    total_var_a = float((weight * (i - (weight * i).sum()) ** 2).sum())
    total_var_b = float((weight * (j - (weight * j).sum()) ** 2).sum())
    mass = wr.sum(0)
    within = np.zeros((k, 2))
    within[:, 0] = (wr * (i[:, None] - mean_a[None]) ** 2).sum(0) / np.where(mass > 0, mass, 1) / total_var_a
    within[:, 1] = (wr * (j[:, None] - mean_b[None]) ** 2).sum(0) / np.where(mass > 0, mass, 1) / total_var_b
    confusion = np.zeros((k, 2))
    for c in range(k):
        others = np.arange(k) != c
        confusion[c, 0] = np.sum(share[others] * np.exp(-(mean_a[c] - mean_a[others]) ** 2 / (8 * var_a)))
        confusion[c, 1] = np.sum(share[others] * np.exp(-(mean_b[c] - mean_b[others]) ** 2 / (8 * var_b)))
    shows = (confusion[:, 1] < confusion[:, 0]).astype(np.uint8)
    for c in range(k):
        if share[c] >= DOMINANT_SHARE and abs(confusion[c, 0] - confusion[c, 1]) <= TIE * confusion[c].max():
            shows[c] = 1 if within[c, 1] > within[c, 0] else 0
    # Each cell's class: the best fit with equal shares (a small tissue keeps its edge).
    r = _responsibilities(i, j, np.full(k, 1.0 / k), mean_a, mean_b, var_a, var_b)
    coarse_table = np.zeros(coarse.shape, np.uint8)
    coarse_table[I, J] = shows[np.argmax(r, 1)]
    coarse_class = np.zeros(coarse.shape, np.uint8)
    coarse_class[I, J] = np.argmax(r, 1)
    fine = (np.arange(bins_a)[:, None] // fa, np.arange(bins_b)[None, :] // fb)
    return {"iterations": steps, "share": share, "mean_a": mean_a, "mean_b": mean_b, "var_a": var_a, "var_b": var_b,
            "confusion": confusion, "shows": shows, "table": coarse_table[fine], "classes": coarse_class[fine],
            "within": within}


def auto_class(bins_a, bins_b, rule, invalid=0xFFFF):
    """The Class output (uint8): the cell's class + 1 where both models are valid, else 0."""
    both = (bins_a != invalid) & (bins_b != invalid)
    label = np.zeros(bins_a.shape, np.uint8)
    label[both] = rule["classes"][bins_a[both], bins_b[both]] + 1
    return label


def auto_source(bins_a, bins_b, rule, invalid=0xFFFF):
    """Source (uint8) from two quantized models (invalid bins = 0xFFFF)."""
    va, vb = bins_a != invalid, bins_b != invalid
    source = np.where(~va & vb, 1, 0).astype(np.uint8)
    both = va & vb
    source[both] = rule["table"][bins_a[both], bins_b[both]]
    return source
