#!/usr/bin/env python3
"""Independent computation of one contact step with LIGGGHTS-PUBLIC 3.8.0's definitions (pair gran /
wall/gran, model hertz tangential history rolling_friction cdt), for tests/dem/peer_conventions_test.cpp.

Written from the definitions in docs/dem-models.md ("tdk and LIGGGHTS-PUBLIC, term by term"), in plain
scalars and in LIGGGHTS's order of operations: lever arms r - delta/2, the history incremented and then
projected onto the tangent plane, the Coulomb test on the spring force alone (the dashpot only while
sticking), the CDT torque normalised by the whole relative spin and its normal part removed afterwards.
Prints the C++ initialisers the test pins. Run: python3 tests/dem/testdata/peer_two_spheres.py
"""
import math

E, NU, RHO, E_REST, MU, MU_R, DT = 5e6, 0.3, 1500.0, 0.3, 0.5, 0.1, 1e-6


def sub(a, b): return [a[k] - b[k] for k in range(3)]
def add(a, b): return [a[k] + b[k] for k in range(3)]
def mul(s, a): return [s * a[k] for k in range(3)]
def dot(a, b): return sum(a[k] * b[k] for k in range(3))
def crs(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def mag(a): return math.sqrt(dot(a, a))


def step(ri, rj, d, n, vi, vj, wi, wj, shear, wall):
    """One contact, i against j (wall: j is a fixed plane, rj unused). n from j to i, d = centre distance
    (a wall: distance of i's centre from the plane). Returns force on i, torque on i, torque on j, history."""
    mi = RHO * 4 / 3 * math.pi * ri ** 3
    mj = RHO * 4 / 3 * math.pi * rj ** 3
    y = 1 / (2 * (1 - NU * NU) / E)                      # Yeff of two equal materials
    g = 1 / (2 * 2 * (2 - NU) * (1 + NU) / E)            # Geff
    beta = math.log(E_REST) / math.sqrt(math.log(E_REST) ** 2 + math.pi ** 2)
    if wall:
        reff, meff, dn = ri, mi, ri - d
        cri, crj = ri - 0.5 * dn, 0.0
    else:
        reff, meff, dn = ri * rj / (ri + rj), mi * mj / (mi + mj), ri + rj - d
        cri, crj = ri - 0.5 * dn, rj - 0.5 * dn
    # surface model: relative velocity of the contact points
    vr = sub(vi, vj)
    vn = dot(vr, n)
    vt = sub(vr, mul(vn, n))
    wr = add(mul(cri, wi), mul(crj, wj))
    vtr = add(vt, crs(n, wr))                            # vt - wr x n
    # normal model hertz
    sq = math.sqrt(reff * dn)
    sn, st = 2 * y * sq, 8 * g * sq
    kn, kt = 4 / 3 * y * sq, st
    gn = -2 * math.sqrt(5 / 6) * beta * math.sqrt(sn * meff)
    gt = -2 * math.sqrt(5 / 6) * beta * math.sqrt(st * meff)
    fn = kn * dn - gn * vn
    # tangential model history
    s = add(shear, mul(DT, vtr))
    s = sub(s, mul(dot(s, n), n))
    ft = mul(-kt, s)
    spring = kt * mag(s)
    sliding = spring > MU * abs(fn)
    if sliding:
        ft = mul(MU * abs(fn) / (kt * mag(s)), ft)
        s = mul(-1 / kt, ft)
    else:
        ft = sub(ft, mul(gt, vtr))
    print(f"//   spring {spring:.4g} N, dashpot {gt * mag(vtr):.4g} N, Coulomb limit {MU * abs(fn):.4g} N: "
          f"{'slides' if sliding else 'sticks'}, |Ft| = {mag(ft):.4g} N")
    tor = crs(n, ft)
    ti, tj = mul(-cri, tor), mul(-crj, tor)
    # rolling model cdt (wall: the sphere's own spin)
    w = wi if wall else sub(wi, wj)
    if mag(w) > 0:
        rt = mul(MU_R * kn * dn * reff / mag(w), w)
        rt = sub(rt, mul(dot(rt, n), n))
        ti, tj = sub(ti, rt), add(tj, rt)
    f = add(mul(fn, n), ft)
    return f, ti, tj, s


def unit(a): return mul(1 / mag(a), a)


def show(name, out):
    f, ti, tj, s = out
    print(f"// {name} (above)")
    for lab, v in (("f", f), ("t_i", ti), ("t_j", tj), ("shear", s)):
        print(f"  {lab} = {{{v[0]!r}, {v[1]!r}, {v[2]!r}}};")


n = unit([0.3, -0.2, 1.0])
common = dict(ri=0.6e-3, rj=0.5e-3, d=1.1e-3 - 4e-6, n=n, vi=[0.004, -0.002, -0.003], vj=[-0.001, 0.003, 0.001],
              wi=[20.0, -35.0, 12.0], wj=[-8.0, 14.0, 30.0], wall=False)
show("sticking pair", step(shear=[2e-8, -1e-8, 5e-9], **common))
show("sliding pair", step(shear=[2e-6, -1.4e-6, 3e-7], **common))
show("wall", step(ri=0.6e-3, rj=0.0, d=0.6e-3 - 3e-6, n=[0.0, 0.0, 1.0], vi=[0.003, -0.001, -0.002], vj=[0.0, 0.0, 0.0],
                  wi=[15.0, 25.0, -40.0], wj=[0.0, 0.0, 0.0], shear=[-6.6e-7, 4.4e-7, 0.0], wall=True))
