#!/usr/bin/env python3
"""SymPy-generated C references for the VCUUV's H(q) and c(q, q̇): the field's usual routes.

The performance bar of fishdyn's generated code is stated against "SymPy-generated C with
common subexpressions, -O3 -march=native". This script writes that C for the VCUUV, the way
a SymPy user would, independent of fishdyn's engine, in two committed forms:

``--form trigsimp`` → ``sympy_vcuuv.c`` (function ``sympy_vcuuv_inertia_and_coriolis``)
    The textbook Jacobian route: centroids p_i in the world frame with absolute angles
    θ_i = q_0 + … + q_i, linear Jacobians J_L(i) = ∂p_i/∂q,
    H = Σ m_i J_Lᵀ J_L + Ic_i J_Aᵀ J_A, h_ijk = ∂H_ij/∂q_k − ½ ∂H_jk/∂q_i,
    c_i = Σ h_ijk q̇_j q̇_k; every entry ``expand``-ed and ``trigsimp``-ed. The result is
    compact (200 operations) but in composite angles: sin and cos of q1, q2, q3, q1 + q2,
    q2 + q3 and q1 + q2 + q3, six ``sincos`` calls once gcc pairs them.

``--form lagranges`` → ``sympy_vcuuv_lagranges.c`` (``sympy_vcuuv_lagranges_inertia_and_coriolis``)
    The strongest form found: ``sympy.physics.mechanics`` with each link frame oriented on
    the previous one by its joint angle, ``v2pt_theory`` velocities, ``Lagrangian`` and
    ``LagrangesMethod``; H is its ``mass_matrix`` and c = −``forcing`` (no potential, no
    loads). No ``trigsimp``: the frames' direction cosines are products of sin and cos of
    the single joint angles q1, q2, q3 (q0 cancels by itself), so cse hoists one sin and
    one cos per angle and gcc computes each pair with one ``sincos``: three calls. The
    velocities stay factored (link angular rates as sums of q̇), which keeps c short.

Common to both: the thesis's Table 2.2 values, converted to SI, enter as exact rationals
and are printed as 17-digit double constants (the parameters are baked in, as in
``generated::vcuuv``); all twenty outputs (H row-major, then c) go through one ``cse``
and ``ccode``. benches/build.rs compiles both files with ``-O3 -march=native`` and
benches/tests/agreement.rs checks both against the generated code to 1e-12.

What was tried for the strong form. ``--compare`` reproduces it: it derives every
candidate, with the default ``cse`` and with ``cse(…, optimizations='basic')``, checks each
against the trigsimp form, compiles each with ``cc -O3 -march=native`` into one timing loop
(a ring of 64 states, candidates interleaved over 31 rounds, median) and prints the table.
Operations are SymPy's ``count_ops`` after cse; "trig" counts the distinct sin and cos
calls in the C (gcc pairs each sin with its cos into one ``sincos``). Times are relative to
the committed trigsimp form, from one --compare run on the 2-vCPU Xeon while other builds
loaded it (absolute times several times the idle ones, so only the ratios are quoted):

===========================  =====  ==========  ====  ===========
form                         cse    operations  trig  ÷ trigsimp
===========================  =====  ==========  ====  ===========
trigsimp (committed)         full   200         12    1.00
trigsimp                     basic  286         12    1.04
trigsimp + expand_trig       full   433         6     1.19
trigsimp + expand_trig       basic  594         6     1.27
Jacobian, world frame        full   1009        8     2.16
Jacobian, world frame        basic  525         8     1.13
Jacobian, world, expanded    full   575         8     1.50
Jacobian, world, expanded    basic  747         8     1.69
Jacobian, body frame         full   1028        6     1.72
Jacobian, body frame         basic  647         6     1.14
Jacobian, body, expanded     full   659         6     1.62
Jacobian, body, expanded     basic  1005        6     2.03
LagrangesMethod              full   270         6     0.61
LagrangesMethod (committed)  basic  244         6     0.61
LagrangesMethod, expanded    full   433         6     1.11
LagrangesMethod, expanded    basic  594         6     1.20
===========================  =====  ==========  ====  ===========

"Jacobian, world frame" is the trigsimp route without trigsimp (absolute angles, so sin and
cos of q0 and three sums); "body frame" takes the centroids in link 0's frame by chained
2×2 rotations of the relative angles, so only q1..q3 appear, each alone; "expanded"
applies ``expand`` to every entry before cse; "trigsimp + expand_trig" expands the trigsimp
result back into single angles (so it still needs trigsimp first). The Jacobian
forms without trigsimp have the single angles but not the cancellations (Σ (sin θ_a sin θ_b
+ cos θ_a cos θ_b) stays spelled out), so they are longer than trigsimp's and slower despite
fewer trigonometric calls; LagrangesMethod keeps the kinematics factored (link angular
rates as sums of q̇) and wins. The committed strong form is LagrangesMethod with
``optimizations='basic'`` (the two LagrangesMethod rows tie on time; 'basic' has fewer
operations). Counted with valgrind's callgrind (repeatable under load), one call takes
about 935 instructions in the trigsimp form and 598 in the LagrangesMethod form, of which
the three glibc ``sincos`` calls alone are about 423: the trigonometry, not the
arithmetic, is what remains. Not used: ``-ffast-math``, which is not part of the stated bar
and gives up the IEEE semantics that the generated Rust keeps (gcc still calls glibc's
scalar ``sincos`` with it).

Run::

    python3 benches/reference/sympy_vcuuv.py --form trigsimp > benches/reference/sympy_vcuuv.c
    python3 benches/reference/sympy_vcuuv.py --form lagranges > benches/reference/sympy_vcuuv_lagranges.c
    python3 benches/reference/sympy_vcuuv.py --compare

SymPy 1.14 wrote the committed files. CI needs no Python: the C is committed.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

import sympy as sp
import sympy.physics.mechanics as me

LBM = sp.Rational("0.45359237")  # kg, exactly
INCH = sp.Rational("0.0254")  # m, exactly
# Thesis Table 2.2: mass (lbm), inertia about the centroid (lbm·in²), length (in),
# centroid from the link's own joint (in).
LINKS = [
    [sp.Rational(v) for v in row]
    for row in [
        ("58.6", "787.0", "11.45", "5.01"),
        ("18.2", "185.0", "11.20", "4.18"),
        ("4.32", "44.0", "10.33", "4.47"),
        ("1.69", "8.00", "15.50", "4.72"),
    ]
]
N = len(LINKS)

q = sp.symbols(f"q0:{N}")
qd = sp.symbols(f"qd0:{N}")
mass = [m * LBM for m, _, _, _ in LINKS]
ic = [i * LBM * INCH**2 for _, i, _, _ in LINKS]
length = [l * INCH for _, _, l, _ in LINKS]
lc = [c * INCH for _, _, _, c in LINKS]


def coriolis_from_inertia(H):
    """c_i = Σ_jk (∂H_ij/∂q_k − ½ ∂H_jk/∂q_i) q̇_j q̇_k (Christoffel form), unsimplified."""
    c = []
    for i in range(N):
        ci = 0
        for j in range(N):
            for k in range(N):
                hijk = sp.diff(H[i, j], q[k]) - sp.Rational(1, 2) * sp.diff(H[j, k], q[i])
                ci += hijk * qd[j] * qd[k]
        c.append(ci)
    return c


def inertia_jacobian_world():
    """H from world-frame centroids in absolute angles θ_i = q_0 + … + q_i."""
    theta = [sum(q[: i + 1]) for i in range(N)]
    H = sp.zeros(N, N)
    for i in range(N):
        px = sum(length[j] * sp.cos(theta[j]) for j in range(i)) + lc[i] * sp.cos(theta[i])
        py = sum(length[j] * sp.sin(theta[j]) for j in range(i)) + lc[i] * sp.sin(theta[i])
        jl = sp.Matrix([[sp.diff(px, qk) for qk in q], [sp.diff(py, qk) for qk in q]])
        ja = sp.Matrix([[1 if k <= i else 0 for k in range(N)]])
        H += mass[i] * jl.T * jl + ic[i] * ja.T * ja
    return H


def inertia_jacobian_body():
    """H from centroids in link 0's frame, by chained rotations of the relative angles.

    World velocities are R(q0) (ṗ' + q̇0 ẑ × p'), so J_L = R(q0) [ẑ × p', ∂p'/∂q1, …] and
    R(q0) drops out of J_Lᵀ J_L: only q1..q3 appear, each in single-angle sin and cos.
    """

    def rot(a):
        return sp.Matrix([[sp.cos(a), -sp.sin(a)], [sp.sin(a), sp.cos(a)]])

    frames = [sp.eye(2)]
    for k in range(1, N):
        frames.append(frames[-1] * rot(q[k]))
    H = sp.zeros(N, N)
    for i in range(N):
        p = frames[i] * sp.Matrix([lc[i], 0])
        for j in range(i):
            p += frames[j] * sp.Matrix([length[j], 0])
        cols = [sp.Matrix([-p[1], p[0]])] + [sp.diff(p, q[k]) for k in range(1, N)]
        jl = sp.Matrix.hstack(*cols)
        ja = sp.Matrix([[1 if k <= i else 0 for k in range(N)]])
        H += mass[i] * jl.T * jl + ic[i] * ja.T * ja
    return H


def lagranges_method():
    """(H, c) from sympy.physics.mechanics' LagrangesMethod: frames chained by joint angle."""
    qs = me.dynamicsymbols(f"q0:{N}")
    us = [sp.diff(x) for x in qs]
    world = me.ReferenceFrame("N")
    joint = me.Point("O")
    joint.set_vel(world, 0)
    prev = world
    bodies = []
    for i in range(N):
        frame = prev.orientnew(f"B{i}", "Axis", (qs[i], prev.z))
        frame.set_ang_vel(prev, us[i] * prev.z)
        centroid = joint.locatenew(f"G{i}", lc[i] * frame.x)
        centroid.v2pt_theory(joint, world, frame)
        tip = joint.locatenew(f"P{i + 1}", length[i] * frame.x)
        tip.v2pt_theory(joint, world, frame)
        inertia = me.inertia(frame, 0, 0, ic[i])
        bodies.append(me.RigidBody(f"L{i}", centroid, frame, mass[i], (inertia, centroid)))
        prev, joint = frame, tip
    lm = me.LagrangesMethod(me.Lagrangian(world, *bodies), qs, frame=world)
    lm.form_lagranges_equations()
    plain = {**{us[k]: qd[k] for k in range(N)}, **{qs[k]: q[k] for k in range(N)}}
    H = lm.mass_matrix.xreplace(plain)
    # M q̈ = forcing with no potential and no loads, and M q̈ + c = 0: c = −forcing.
    c = [-e for e in lm.forcing.xreplace(plain)]
    return H, c


def derive(form):
    """The twenty outputs (H row-major, then c) of one form, before cse."""
    if form == "trigsimp":
        H = inertia_jacobian_world().applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
        c = [sp.trigsimp(sp.expand(e)) for e in coriolis_from_inertia(H)]
    elif form == "trigsimp-expand-trig":
        H = inertia_jacobian_world().applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
        c = [sp.expand(sp.expand_trig(e)) for e in coriolis_from_inertia(H)]
        H = H.applyfunc(lambda e: sp.expand(sp.expand_trig(e)))
    elif form == "jacobian-world":
        H = inertia_jacobian_world()
        c = coriolis_from_inertia(H)
    elif form == "jacobian-world-expanded":
        H = inertia_jacobian_world().applyfunc(sp.expand)
        c = [sp.expand(e) for e in coriolis_from_inertia(H)]
    elif form == "jacobian-body":
        H = inertia_jacobian_body()
        c = coriolis_from_inertia(H)
    elif form == "jacobian-body-expanded":
        H = inertia_jacobian_body().applyfunc(sp.expand)
        c = [sp.expand(e) for e in coriolis_from_inertia(H)]
    elif form == "lagranges":
        H, c = lagranges_method()
    elif form == "lagranges-expanded":
        H, c = lagranges_method()
        H, c = H.applyfunc(sp.expand), [sp.expand(e) for e in c]
    else:
        raise ValueError(form)
    return [H[i, j] for i in range(N) for j in range(N)] + list(c)


# Committed forms: output file, C function name, cse optimizations, what it is.
COMMITTED = {
    "trigsimp": (
        "sympy_vcuuv.c",
        "sympy_vcuuv_inertia_and_coriolis",
        None,
        "Jacobian form, expand + trigsimp per entry (composite angles)",
    ),
    "lagranges": (
        "sympy_vcuuv_lagranges.c",
        "sympy_vcuuv_lagranges_inertia_and_coriolis",
        "basic",
        "sympy.physics.mechanics LagrangesMethod, no trigsimp (single-angle sin/cos)",
    ),
}

args = {
    **{q[k]: sp.Symbol(f"q[{k}]") for k in range(N)},
    **{qd[k]: sp.Symbol(f"qd[{k}]") for k in range(N)},
}


def c_code(expr):
    """C for one expression: exact constants as 17-digit doubles, q and qd as the arrays."""
    return sp.ccode(sp.N(expr.xreplace(args), 17))


def reduce(outputs, optimizations):
    if optimizations is None:
        return sp.cse(outputs)
    return sp.cse(outputs, optimizations=optimizations)


def c_function(name, replacements, reduced, header):
    lines = [*header, "#include <math.h>", ""]
    lines.append(
        f"void {name}(const double *q, const double *qd, double *h, double *c) {{"
    )
    for sym, expr in replacements:
        lines.append(f"    const double {sym} = {c_code(expr)};")
    for idx, expr in enumerate(reduced):
        target = f"h[{idx}]" if idx < N * N else f"c[{idx - N * N}]"
        lines.append(f"    {target} = {c_code(expr)};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def emit(form):
    path, name, optimizations, what = COMMITTED[form]
    replacements, reduced = reduce(derive(form), optimizations)
    cse = "cse()" if optimizations is None else f"cse(optimizations='{optimizations}')"
    header = [
        f"/* Generated by benches/reference/sympy_vcuuv.py --form {form} (SymPy {sp.__version__}). Do not edit. */",
        f"/* {what}; {cse} over the twenty outputs, ccode; parameters baked as doubles. */",
        "/* H(q) (row-major, kg m^2) and c(q, qd) (N m) of the VCUUV. Compiled -O3 -march=native by benches/build.rs. */",
    ]
    sys.stdout.write(c_function(name, replacements, reduced, header))


HARNESS = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
typedef void (*hc_fn)(const double *, const double *, double *, double *);
%(decls)s
static hc_fn fns[] = {%(names)s};
static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e9 + t.tv_nsec;
}
static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
int main(void) {
    enum { F = sizeof fns / sizeof fns[0], R = 31, RING = 64, CALLS = 100000 };
    static double q[RING][4], qd[RING][4], t[F][R];
    unsigned long s = 0x5EED;
    for (int i = 0; i < RING; i++)
        for (int k = 0; k < 4; k++) {
            s = s * 6364136223846793005UL + 1442695040888963407UL;
            q[i][k] = 0.6 * ((double)(s >> 11) / 4503599627370496.0 - 1.0);
            s = s * 6364136223846793005UL + 1442695040888963407UL;
            qd[i][k] = 3.0 * ((double)(s >> 11) / 4503599627370496.0 - 1.0);
        }
    double h0[16], c0[4], h[16], c[4], sink = 0;
    for (int f = 0; f < F; f++) {
        double err = 0;
        for (int i = 0; i < RING; i++) {
            fns[0](q[i], qd[i], h0, c0);
            fns[f](q[i], qd[i], h, c);
            double sh = 0, eh = 0, sc = 0, ec = 0;
            for (int k = 0; k < 16; k++) { sh = fmax(sh, fabs(h0[k])); eh = fmax(eh, fabs(h[k] - h0[k])); }
            for (int k = 0; k < 4; k++) { sc = fmax(sc, fabs(c0[k])); ec = fmax(ec, fabs(c[k] - c0[k])); }
            err = fmax(err, fmax(eh / sh, ec / sc));
        }
        printf("%%d %%.3e\n", f, err);
    }
    for (int r = 0; r < R; r++)
        for (int f = 0; f < F; f++) {
            hc_fn volatile g = fns[f];
            double t0 = now();
            for (int i = 0; i < CALLS; i++) {
                g(q[i %% RING], qd[i %% RING], h, c);
                sink += h[5] + c[2];
            }
            t[f][r] = (now() - t0) / CALLS;
        }
    for (int f = 0; f < F; f++) {
        qsort(t[f], R, sizeof(double), by_value);
        printf("%%d %%.2f\n", f, t[f][R / 2]);
    }
    return sink == 12345.678;
}
"""


def compare():
    """Derives every candidate, compiles each, prints operations, agreement and time."""
    candidates = []
    for form in [
        "trigsimp",
        "trigsimp-expand-trig",
        "jacobian-world",
        "jacobian-world-expanded",
        "jacobian-body",
        "jacobian-body-expanded",
        "lagranges",
        "lagranges-expanded",
    ]:
        start = time.time()
        outputs = derive(form)
        for optimizations in [None, "basic"]:
            replacements, reduced = reduce(outputs, optimizations)
            ops = sum(sp.count_ops(e) for _, e in replacements) + sum(
                sp.count_ops(e) for e in reduced
            )
            trig = {a for _, e in replacements for a in e.atoms(sp.sin, sp.cos)}
            trig |= {a for e in reduced for a in e.atoms(sp.sin, sp.cos)}
            candidates.append((form, optimizations or "full", ops, len(trig), replacements, reduced))
        print(f"derived {form} in {time.time() - start:.1f} s", file=sys.stderr)
    cc = os.environ.get("CC", "cc")
    with tempfile.TemporaryDirectory() as tmp:
        names = [f"candidate{i}" for i in range(len(candidates))]
        objects = []
        for name, (_, _, _, _, replacements, reduced) in zip(names, candidates):
            src = os.path.join(tmp, f"{name}.c")
            with open(src, "w") as out:
                out.write(c_function(name, replacements, reduced, []))
            objects.append(src[:-2] + ".o")
            subprocess.run([cc, "-O3", "-march=native", "-c", src, "-o", objects[-1]], check=True)
        decls = "\n".join(f"void {n}(const double *, const double *, double *, double *);" for n in names)
        harness = os.path.join(tmp, "harness.c")
        with open(harness, "w") as out:
            out.write(HARNESS % {"decls": decls, "names": ", ".join(names)})
        exe = os.path.join(tmp, "compare")
        subprocess.run([cc, "-O2", harness, *objects, "-lm", "-o", exe], check=True)
        lines = subprocess.run([exe], check=True, capture_output=True, text=True).stdout.split("\n")
    errors = [float(l.split()[1]) for l in lines[: len(candidates)]]
    times = [float(l.split()[1]) for l in lines[len(candidates) : 2 * len(candidates)]]
    print(f"{'form':26} {'cse':6} {'ops':>5} {'trig':>5} {'rel. error':>11} {'ns':>8} {'÷ trigsimp':>10}")
    for (form, cse, ops, trig, _, _), err, ns in zip(candidates, errors, times):
        print(f"{form:26} {cse:6} {ops:5} {trig:5} {err:11.1e} {ns:8.1f} {ns / times[0]:10.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--form", choices=sorted(COMMITTED), help="write this form's C to stdout")
    group.add_argument("--compare", action="store_true", help="derive, compile and time every candidate")
    opts = parser.parse_args()
    if opts.compare:
        compare()
    else:
        emit(opts.form)


if __name__ == "__main__":
    main()
