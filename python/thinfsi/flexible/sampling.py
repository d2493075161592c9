"""Sampling of the fields and of the rod: bilinear values, the centre line, the shock, the
first maximum of a series and the flexural wave front."""
import math

import numpy as np

from . import THETA_FRONT


def bilinear(xc, yc, a, x, y):
    """a (ny, nx) at cell centres xc, yc, sampled at the point (x, y)."""
    i = np.clip(np.searchsorted(xc, x) - 1, 0, len(xc) - 2)
    j = np.clip(np.searchsorted(yc, y) - 1, 0, len(yc) - 2)
    sx = (x - xc[i]) / (xc[i + 1] - xc[i])
    sy = (y - yc[j]) / (yc[j + 1] - yc[j])
    return ((1 - sx) * (1 - sy) * a[j, i] + sx * (1 - sy) * a[j, i + 1]
            + (1 - sx) * sy * a[j + 1, i] + sx * sy * a[j + 1, i + 1])


def centre_line(xc, yc, p, y):
    """p along the row y (linear between the two rows around y)."""
    j = int(np.clip(np.searchsorted(yc, y) - 1, 0, len(yc) - 2))
    s = (y - yc[j]) / (yc[j + 1] - yc[j])
    return (1 - s) * p[j] + s * p[j + 1]


def shock_x(xc, line, threshold, x_stop):
    """First x (from the inflow) where line rises above threshold, upstream of x_stop."""
    for i in range(1, len(xc)):
        if xc[i] >= x_stop:
            break
        if line[i] > threshold >= line[i - 1]:
            return float(xc[i - 1] + (threshold - line[i - 1]) / (line[i] - line[i - 1])
                         * (xc[i] - xc[i - 1]))
    return math.nan


def first_local_max(t, v):
    """Time and value of the first local maximum of samples v(t), refined by a parabola."""
    for k in range(1, len(v) - 1):
        if v[k] >= v[k - 1] and v[k] > v[k + 1]:
            t0, t1, t2 = t[k - 1:k + 2]
            c = np.polyfit([t0 - t1, 0.0, t2 - t1], v[k - 1:k + 2], 2)
            if c[0] < 0:
                tm = -c[1] / (2 * c[0])
                return float(t1 + tm), float(np.polyval(c, tm)), float(t1), float(v[k])
            return float(t1), float(v[k]), float(t1), float(v[k])
    k = int(np.argmax(v))
    return float(t[k]), float(v[k]), float(t[k]), float(v[k])


def front_distance(theta, s_ref):
    """Distance from the middle (along the reference rod) of the flexural wave front: the larger of
    the two halves' fronts, each where |theta| first falls below THETA_FRONT coming in from the tip.
    0 when |theta| >= THETA_FRONT everywhere but at the middle node itself."""
    n = len(theta) - 1
    mid = s_ref[n // 2]
    ds = []
    for order in (range(0, n // 2 + 1), range(n, n // 2 - 1, -1)):
        idx = list(order)
        a = np.abs(theta[idx])
        d = 0.0
        for k in range(1, len(idx)):
            if a[k] < THETA_FRONT <= a[k - 1]:
                s0, s1 = s_ref[idx[k - 1]], s_ref[idx[k]]
                s = s0 + (a[k - 1] - THETA_FRONT) / (a[k - 1] - a[k]) * (s1 - s0)
                d = abs(mid - s)
                break
            if a[k] < THETA_FRONT and a[k - 1] < THETA_FRONT:  # no wave yet: front at the tip
                d = abs(mid - s_ref[idx[k - 1]])
                break
        ds.append(d)
    return max(ds)
