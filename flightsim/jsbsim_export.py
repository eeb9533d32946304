"""A database and its vehicle as a JSBSim aircraft: `export_jsbsim(db, out_dir)`.

JSBSim's own ground effect is a factor on CL and CD; this export gives it the database's whole
model instead (`aerodb.model`, the full model with the free-stream-wake correction), exactly, not a
fit: every term of the model is written as the piecewise polynomial the model evaluates,
multiplied by the velocity, rate and attitude factors it multiplies in `aerodb.model._loads`.
JSBSim's tables interpolate linearly, but a table looked up at one of its breakpoints returns that
row: so each spline (in log h/c, and the B-splines over the attitude and wake nodes) is written as
its span index (the floor of an exact piecewise-linear map), the offset in the span and a table over
the span index per polynomial coefficient. JSBSim's loads then equal `Model.loads` to rounding
(2e-9 of q S measured, `tests/flightsim/test_jsbsim.py`).

The model is built as a `Program`: named properties, each an expression of JSBSim properties and of
earlier ones. The same program is evaluated here in numpy (`Program.evaluate`: how the export is
checked without JSBSim) and serialised as JSBSim functions (`Program.functions_xml`).

What the aircraft reads (JSBSim properties): velocities/u,v,w-aero-fps and p,q,r-aero-rad_sec (of
the c.g.), attitude/theta-rad and phi-rad (pitch and roll to the ground), position/h-agl-ft (of the
c.g.), the density atmosphere/rho-slugs_ft3 (or a constant), fcs/elevator-pos-rad,
fcs/left-aileron-pos-rad, fcs/rudder-pos-rad and fcs/throttle-pos-norm[0]. The height and the sink
rate of the database's height point follow from these, as in `flightsim.dynamics`.

What it writes: aero/wig/* properties (SI: the Lagrange force F-x..z-N and moment about the c.g.
Q-x..z-Nm, the controls' and the viscous drag's, h-m, hdot-mps, in-envelope 1/0) and the three
force and three moment axes in body axes about the c.g. (AERORP = CG) in lbf and lbf ft.

Controls follow JSBSim's command conventions, mapped to eq. 27's signs (`flightsim.vehicle`):
elevator-cmd-norm > 0 trailing edge down (delta_e = 25 deg x the command); aileron-cmd-norm > 0
roll right (left aileron down: delta_a = -left-aileron-pos-rad); rudder-cmd-norm > 0 yaw right
(delta_r = rudder-pos-rad, trailing edge left positive, = -25 deg x the command). The trim's pitch,
roll and yaw trims add to the commands. Thrust: an external force Pi_max delta_T eta / u along x_B
through the c.g. (u held at >= 1 m/s); a dummy electric engine of no power gives JSBSim's trim its
throttle channel. Ground reactions: stiff contacts at the lattice points that are lowest somewhere
in the envelope (for touchdown; no hydrodynamics).

Outside the envelope the model would refuse the state; JSBSim holds the loads at the envelope's
edge (the height, the attitude and wake angles held at their last node) and aero/wig/in-envelope
says 0. The planet: JSBSim's Earth replaced by a
non-rotating sphere of 3e8 m radius with the standard gravity at its surface (flat to 1e-6 rad
over 300 m of flight), as `flightsim.dynamics`.

Contents
--------
- `export_jsbsim(db_path, out_dir, name, density)`: the aircraft and engine files.
- `model_program(model, vehicle, density, integration)`: the model as a `Program` (named
  properties of expressions: `prop`, `value`, `add`, `mul`, `neg`, `sub`, `fn`, `table`),
  evaluated in numpy (`Program.evaluate`) or written as JSBSim functions.
- `aircraft_xml(model, vehicle, program, name, header)`, `contact_points(model)`: the file's text
  and its ground contacts.
- Units: `FT`, `LBF`, `SLUG`, `RHO_SLUG_FT3`; `PLANET_RADIUS_M`; `ENGINE_XML`, `THRUSTER_XML`.
"""

from __future__ import annotations

import math
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

import frames

from .vehicle import G0

#: unit conversions (exact definitions)
FT = 0.3048                     # m
LBF = 4.4482216152605           # N
SLUG = LBF / FT                 # kg (lbf s^2 / ft)
RHO_SLUG_FT3 = SLUG / FT ** 3   # kg/m^3 per slug/ft^3

PLANET_RADIUS_M = 3.0e8


# ---------------------------------------------------------------------- expressions
def prop(name):
    return ("property", name)


def value(x):
    return ("value", float(x))


def add(*terms):
    """Sum; None stands for an identically zero term."""
    t = [x for x in terms if x is not None]
    return None if not t else t[0] if len(t) == 1 else ("sum", *t)


def mul(*factors):
    """Product, its constant factors folded into one (JSBSim folds them too, and says so)."""
    if any(f is None for f in factors):
        return None
    k = math.prod(x[1] for x in factors if x[0] == "value")
    if k == 0.0:
        return None
    f = [x for x in factors if x[0] != "value"]
    if k != 1.0 or not f:
        f.insert(0, ("value", k))
    return f[0] if len(f) == 1 else ("product", *f)


def neg(x):
    return mul(value(-1.0), x)


def sub(a, b):
    return add(a, neg(b))


def fn(op, *args):
    return (op, *args)


def table(var, xs, ys):
    return ("table", var, np.asarray(xs, float), np.asarray(ys, float))


_UNARY = {"sin": np.sin, "cos": np.cos, "asin": np.arcsin, "ln": np.log, "sqrt": np.sqrt, "abs": np.abs,
          "floor": np.floor}


class Program:
    """Named properties in evaluation order, each an expression (nested tuples: property, value,
    sum, product, quotient, atan2, max, min, gt, ifthen, unary functions, 1-D table)."""

    def __init__(self):
        self.items = []

    def define(self, name, expr):
        """Property `name` = expr; returns its reference (None, and nothing defined, when expr is zero)."""
        if expr is None:
            return None
        self.items.append((name, expr))
        return prop(name)

    def evaluate(self, inputs: dict) -> dict:
        """Every property from the input properties (arrays or floats): numpy's reading of what
        JSBSim computes (tables linear, held beyond their ends; at a breakpoint, its value)."""
        env = dict(inputs)
        for name, e in self.items:
            env[name] = _evaluate(e, env)
        return env

    def functions_xml(self, indent: str = "  ") -> str:
        return "\n".join(f'{indent}<function name="{name}">\n{_xml(e, indent * 2)}\n{indent}</function>'
                         for name, e in self.items)

    def table_count(self) -> tuple[int, int]:
        """(tables, rows) in the program."""
        n = rows = 0
        stack = [e for _, e in self.items]
        while stack:
            e = stack.pop()
            if e[0] == "table":
                n += 1
                rows += e[2].size
            elif e[0] not in ("property", "value"):
                stack.extend(e[1:])
        return n, rows


def _evaluate(e, env):
    op = e[0]
    if op == "property":
        return env[e[1]]
    if op == "value":
        return e[1]
    if op == "table":
        return np.interp(env[e[1]], e[2], e[3])
    a = [_evaluate(x, env) for x in e[1:]]
    if op == "sum":
        return sum(a[1:], a[0])
    if op == "product":
        out = a[0]
        for x in a[1:]:
            out = out * x
        return out
    if op == "quotient":
        return a[0] / a[1]
    if op == "atan2":
        return np.arctan2(a[0], a[1])
    if op == "max":
        return np.maximum(a[0], a[1])
    if op == "min":
        return np.minimum(a[0], a[1])
    if op == "gt":
        return a[0] > a[1]
    if op == "ifthen":
        return np.where(a[0], a[1], a[2])
    return _UNARY[op](a[0])


def _num(x) -> str:
    return f"{x:.9g}"


def _xml(e, ind) -> str:
    op = e[0]
    if op == "property":
        return f"{ind}<property>{e[1]}</property>"
    if op == "value":
        return f"{ind}<value>{_num(e[1])}</value>"
    if op == "table":
        rows = "\n".join(f"{_num(x)} {_num(y)}" for x, y in zip(e[2], e[3]))  # unindented: a third of the file
        return (f"{ind}<table>\n{ind}  <independentVar>{e[1]}</independentVar>\n{ind}  <tableData>\n{rows}\n"
                f"{ind}  </tableData>\n{ind}</table>")
    inner = "\n".join(_xml(x, ind + "  ") for x in e[1:])
    return f"{ind}<{op}>\n{inner}\n{ind}</{op}>"


# ---------------------------------------------------------------------- piecewise polynomials
# JSBSim's tables interpolate linearly; the model's splines are cubic. A table looked up at one of
# its breakpoints returns that row exactly, so a spline is written as: the span index k of the
# variable (floor of a piecewise-linear table that maps breakpoint k to k: exact), the offset d
# from the span's start, and per coefficient a table over k: c0[k] + d c1[k] + d^2 c2[k] + d^3 c3[k].


def _span(pg, name, var, breaks):
    """(k, (d, d^2, d^3)) properties of variable `var` over breaks, the variable held within them:
    inside, the model's polynomials (`aerodb.model._locate`); outside the nodes, where the model
    refuses the state, the end value rather than an extrapolation that grows without bound."""
    m = breaks.size
    held = pg.define(f"{name}-held", fn("min", fn("max", prop(var), value(breaks[0])), value(breaks[-1])))
    if m <= 2:
        k, start = None, value(breaks[0])
    else:
        k = pg.define(f"{name}-span", fn("min", fn("floor", table(held[1], breaks, np.arange(m))), value(m - 2)))
        start = table(k[1], np.arange(m - 1), breaks[:-1])
    d = pg.define(f"{name}-d", sub(held, start))
    d2 = pg.define(f"{name}-d2", mul(d, d))
    return k, (d, d2, pg.define(f"{name}-d3", mul(d2, d)))


def _polynomial(k, powers, coef):
    """sum_p powers[p] coef[k, p] (coef (rows, 4); powers: d, d^2, d^3); None if zero."""
    terms = []
    for p in range(4):
        col = coef[:, p]
        if not np.any(col):
            continue
        t = value(col[0]) if (k is None or np.all(col == col[0])) else table(k[1], np.arange(col.size), col)
        terms.append(t if p == 0 else mul(powers[p - 1], t))
    return add(*terms)


def _height_span(pg, name, x, hc, tau, ln_hc):
    """The span row index and powers of a height spline over breaks x (`aerodb.model.HeightPieces`):
    rows 0..n-2 the cubics in d = log(h/c) - x[k], row n-1 the tail (a quadratic in tau) above
    h/c = exp(x[-1])."""
    n = x.size
    tail = fn("gt", hc, value(math.exp(x[-1])))
    span = pg.define(f"{name}-span", fn("min", fn("floor", table(ln_hc[1], x, np.arange(n))), value(n - 2)))
    k = pg.define(f"{name}-row", fn("ifthen", tail, value(n - 1), span))
    d = pg.define(f"{name}-d", fn("ifthen", tail, tau, sub(ln_hc, table(span[1], np.arange(n - 1), x[:-1]))))
    d2 = pg.define(f"{name}-d2", mul(d, d))
    return k, (d, d2, pg.define(f"{name}-d3", mul(d2, d)))


def _rows(pieces, index):
    """(n, 4) coefficient rows of one function of HeightPieces: the cubics, then the tail."""
    c = pieces.coef[(slice(None),) + index]      # (n-1, 4)
    t = np.zeros(4)
    t[:3] = pieces.tail[index]
    return np.vstack([c, t])


# ---------------------------------------------------------------------- the model's program

def _cross(a, b):
    """a x b of expression triples."""
    return [sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])),
            sub(mul(a[0], b[1]), mul(a[1], b[0]))]


def _const3(r):
    return [None if x == 0.0 else value(x) for x in np.asarray(r, float)]


def _dot(a, b):
    return add(*(mul(x, y) for x, y in zip(a, b)))


def model_program(model, vehicle, density=None, integration="edge", flown_controls=None) -> Program:
    """The `Program` of the full model (`aerodb.model`, free-stream wake when the database has it),
    plus the control increments, viscous drag and the envelope flag of `flightsim.dynamics`:
    properties aero/wig/*. density: None for JSBSim's atmosphere, else a constant [kg/m^3];
    integration: the force integration flown ("edge", as `flightsim.dynamics.DatabaseAerodynamics`);
    flown_controls: {index of delta_e, delta_a, delta_r: database control} flown by the database's
    control families (`DatabaseAerodynamics.flown_controls`; the rest by eq. 27)."""
    flown_controls = dict(flown_controls or {})
    if not model.has_attitude:
        raise ValueError(f"database {model.name!r} has no attitude nodes: the JSBSim export writes the full "
                         "model, which interpolates them (regenerate with pitch and roll nodes)")
    pg = Program()
    d = pg.define
    c = model.c
    cg = np.asarray(vehicle.cg, float)
    # state in SI
    u, v, w = (d(f"aero/wig/{k}-mps", mul(prop(f"velocities/{k}-aero-fps"), value(FT))) for k in "uvw")
    om = [prop(f"velocities/{k}-aero-rad_sec") for k in "pqr"]
    th, ph = prop("attitude/theta-rad"), prop("attitude/phi-rad")
    lam = [d("aero/wig/lambda-x", neg(fn("sin", th))),
           d("aero/wig/lambda-y", mul(fn("sin", ph), fn("cos", th))),
           d("aero/wig/lambda-z", mul(fn("cos", ph), fn("cos", th)))]
    h_cg = d("aero/wig/h-cg-m", mul(prop("position/h-agl-ft"), value(FT)))
    h = d("aero/wig/h-m", sub(h_cg, _dot(lam, _const3(model.height_point - cg))))
    # the generalised velocity at the tensor origin, the height rate, the normal's rate
    v_o = [add(a, b) for a, b in zip((u, v, w), _cross(om, _const3(model.origin - cg)))]
    nu = [d(f"aero/wig/nu-{i}", x) for i, x in enumerate(v_o)] + om
    v_h = [add(a, b) for a, b in zip(nu[:3], _cross(om, _const3(model.height_point - model.origin)))]
    hdot = d("aero/wig/hdot-mps", neg(_dot(lam, v_h)))
    lam_dot = [d(f"aero/wig/lambda-dot-{k}", x) for k, x in zip("xyz", _cross(lam, om))]
    speed_o = d("aero/wig/speed-o-mps", fn("sqrt", _dot(nu[:3], nu[:3])))
    d("aero/wig/alpha-o-rad", fn("atan2", nu[2], nu[0]))
    d("aero/wig/beta-o-rad", fn("asin", fn("quotient", nu[1], fn("max", speed_o, value(1e-6)))))

    # the row's columns: level + attitude increments (+ wake correction), exact piecewise polynomials
    terms_ = model.terms(integration)
    # below the envelope's lowest height (the model refuses it; the contacts take over) the loads
    # are held at that height: no extrapolated spline, no log of a crash
    hc = d("aero/wig/h-over-c", fn("max", mul(h, value(1.0 / c)), value(float(model.envelope["h_over_c"][0]))))
    ln_hc = d("aero/wig/ln-h-over-c", fn("ln", hc))
    tau = d("aero/wig/tau", sub(fn("sqrt", add(value(1.0), mul(value(4.0), hc, hc))), mul(value(2.0), hc)))
    lvl_k, lvl_p = _height_span(pg, "aero/wig/level", terms_.level.x, hc, tau, ln_hc)
    node_k, node_p = _height_span(pg, "aero/wig/node", terms_.attitude.x, hc, tau, ln_hc)

    def bases(axis, var, name):
        k, powers = _span(pg, f"aero/wig/{name}", var, axis.breaks)
        return [d(f"aero/wig/{name}-basis-{a}", _polynomial(k, powers, poly))
                for a, poly in enumerate(axis.polynomials())]

    bt = bases(terms_.attitude_axes[0], "attitude/theta-rad", "theta")
    bp = bases(terms_.attitude_axes[1], "attitude/phi-rad", "phi")
    combos = {(a, b): d(f"aero/wig/attitude-{a}-{b}", mul(bt[a], bp[b])) for a in range(len(bt)) for b in range(len(bp))}
    extra = {col: [] for col in range(terms_.level.coef.shape[-1])}
    for m, col in enumerate(terms_.attitude_dest):
        extra[col] += [(w, _polynomial(node_k, node_p, _rows(terms_.attitude, (a, b, slice(None), m))))
                       for (a, b), w in combos.items()]
    if terms_.wake is not None:
        wb = [bases(ax, var, name) for ax, var, name in zip(
            terms_.wake_axes, ("attitude/theta-rad", "aero/wig/alpha-o-rad", "aero/wig/beta-o-rad"),
            ("wake-theta", "wake-alpha", "wake-beta"))]
        wcombos = {(a, b, e): d(f"aero/wig/wake-{a}-{b}-{e}", mul(wb[0][a], wb[1][b], wb[2][e]))
                   for a in range(len(wb[0])) for b in range(len(wb[1])) for e in range(len(wb[2]))}
        for m, col in enumerate(terms_.wake_dest):
            extra[col] += [(w, _polynomial(node_k, node_p, _rows(terms_.wake, (a, b, e, slice(None), m))))
                           for (a, b, e), w in wcombos.items()]
    cols = model.columns
    k_f, k_q = f"K_F_{integration}", f"K_Q_{integration}"

    def column(fam, idx, name):
        col = cols[fam].start + idx
        return d(f"aero/wig/{name}", add(_polynomial(lvl_k, lvl_p, _rows(terms_.level, (slice(None), col))),
                                         *(mul(w, poly) for w, poly in extra[col])))

    mat = {f: [[column(f, 3 * i + j, f"{f}-{i}-{j}") for j in range(3)] for i in range(6)]
           for f in ("M", "Mw", "Nw", "Ms", "Mas")}
    att_rate = {f: [[[column(f, 9 * i + 3 * j + k, f"{f}-{i}-{j}-{k}") for k in range(3)] for j in range(3)]
                    for i in range(6)] for f in ("H", "Ha")}
    pairs = [(i, k) for i in range(6) for k in range(i, 6)]
    kf = [[column(k_f, 3 * b + j, f"KF-{i}-{k}-{j}") for j in range(3)] for b, (i, k) in enumerate(pairs)]
    kq = [[column(k_q, 3 * b + j, f"KQ-{i}-{k}-{j}") for j in range(3)] for b, (i, k) in enumerate(pairs)]
    nn = [d(f"aero/wig/nu-nu-{i}-{k}", mul(nu[i], nu[k], value(1.0 if i == k else 2.0))) for i, k in pairs]
    # the deflections (eq. 27's signs; JSBSim's left aileron is the negative of delta_a)
    de = prop("fcs/elevator-pos-rad")
    da = neg(prop("fcs/left-aileron-pos-rad"))
    dr = prop("fcs/rudder-pos-rad")
    # the database's control families: nu nu Kdelta_c per rad, times each flown deflection
    kc = {}
    for idx, cname in flown_controls.items():
        ci = model.controls.index(cname)  # not c: the reference chord below
        kc[idx] = [[[column(f"Kdelta_{x}_{integration}", 63 * ci + 3 * b + j, f"Kdelta{x}-{cname}-{i}-{k}-{j}")
                     for j in range(3)] for b, (i, k) in enumerate(pairs)] for x in "FQ"]
    ctrl_o = [[d(f"aero/wig/control-{cname}-{x}{'xyz'[j]}",
                 mul((de, da, dr)[idx], add(*(mul(nn[b], kc[idx][m][b][j]) for b in range(21)))))
               for j in range(3)] for idx, cname in flown_controls.items() for m, x in enumerate("FQ")]
    ctrl_f = [add(*(ctrl_o[2 * n][j] for n in range(len(flown_controls)))) for j in range(3)]
    ctrl_q = [add(*(ctrl_o[2 * n + 1][j] for n in range(len(flown_controls)))) for j in range(3)]

    # the full model (aerodb.model._loads): force and moment about the tensor origin at the database's rho
    def loads(lin, sink, rate, kk, j):
        per_i = [add(mul(u, lin[i][j]), mul(hdot, sink[i][j]), *(mul(rate[i][j][k], lam_dot[k]) for k in range(3)))
                 for i in range(6)]
        return add(neg(add(*(mul(per_i[i], nu[i]) for i in range(6)))), *(mul(nn[b], kk[b][j]) for b in range(21)))

    # the sharp edges' vortex lift of the edge integration: sign(GV . nu) nu nu KV
    vort_f = vort_q = [None, None, None]
    if integration == "edge" and model.has_vortex_lift:
        kvf = [[column("KV_F", 3 * b + j, f"KVF-{i}-{k}-{j}") for j in range(3)] for b, (i, k) in enumerate(pairs)]
        kvq = [[column("KV_Q", 3 * b + j, f"KVQ-{i}-{k}-{j}") for j in range(3)] for b, (i, k) in enumerate(pairs)]
        side = d("aero/wig/vortex-side", add(*(mul(column("GV", i, f"GV-{i}"), nu[i]) for i in range(6))))
        sgn = None if side is None else d("aero/wig/vortex-sign", fn("quotient", side, fn("max", fn("abs", side), value(1e-300))))
        vort_f = [d(f"aero/wig/vortex-F{'xyz'[j]}", mul(sgn, add(*(mul(nn[b], kvf[b][j]) for b in range(21)))))
                  for j in range(3)]
        vort_q = [d(f"aero/wig/vortex-Q{'xyz'[j]}", mul(sgn, add(*(mul(nn[b], kvq[b][j]) for b in range(21)))))
                  for j in range(3)]

    f_o = [add(loads(mat["Mw"], mat["Ms"], att_rate["H"], kf, j), ctrl_f[j], vort_f[j]) for j in range(3)]
    imp = [d(f"aero/wig/P-{j}", add(*(mul(mat["M"][i][j], nu[i]) for i in range(6)))) for j in range(3)]
    q_o = [add(sub(loads(mat["Nw"], mat["Mas"], att_rate["Ha"], kq, j), x), ctrl_q[j], vort_q[j])
           for j, x in enumerate(_cross(nu[:3], imp))]
    rho = (value(density) if density is not None
           else d("aero/wig/rho-kgm3", mul(prop("atmosphere/rho-slugs_ft3"), value(RHO_SLUG_FT3))))
    ratio = d("aero/wig/rho-ratio", mul(rho, value(1.0 / model.rho)))
    f_l = [d(f"aero/wig/F-{k}-N", mul(x, ratio)) for k, x in zip("xyz", f_o)]
    arm = _const3(cg - model.origin)
    q_l = [d(f"aero/wig/Q-{k}-Nm", sub(mul(x, ratio), y)) for k, x, y in zip("xyz", q_o, _cross(arm, f_l))]

    # controls (eq. 27) and viscous drag on q S of the c.g.'s speed
    speed = d("aero/wig/V-mps", fn("sqrt", _dot([u, v, w], [u, v, w])))
    qs = d("aero/wig/qS-N", mul(value(0.5 * model.S), rho, speed, speed))
    dvec = [de, da, dr, mul(de, de), mul(da, da), mul(dr, dr)]
    mat_c = np.array(vehicle.controls.matrix, float)
    for idx in flown_controls:  # eq. 27 only for the deflections the database does not fly
        mat_c[:, [idx, idx + 3]] = 0.0
    refs = (1.0, 1.0, 1.0, model.b, model.c, model.b)
    dc = [add(*(mul(value(mat_c[r, t] * refs[r]), dvec[t]) for t in range(6) if mat_c[r, t] != 0.0))
          for r in range(6)]
    names = ("Fx", "Fy", "Fz", "Ql", "Qm", "Qn")
    ctrl = [d(f"aero/wig/control-{names[r]}", mul(qs, dc[r])) for r in range(6)]
    visc = [d(f"aero/wig/viscous-F{k}-N", mul(value(-0.5 * model.S * vehicle.CD_f), rho, speed, x))
            for k, x in zip("xyz", (u, v, w))]
    for k in range(3):
        d(f"aero/wig/total-F{'xyz'[k]}-lbs", mul(add(f_l[k], ctrl[k], visc[k]), value(1.0 / LBF)))
        d(f"aero/wig/total-Q{'xyz'[k]}-lbsft", mul(add(q_l[k], ctrl[3 + k]), value(1.0 / (LBF * FT))))
    # inside the envelope: h/c above its lowest, pitch, roll and the wind angles of the c.g. in range
    env = model.envelope
    checks = [("aero/wig/h-m", float(env["h_over_c"][0]) * c, math.inf),
              ("attitude/theta-rad", *np.radians(env["theta_deg"])), ("attitude/phi-rad", *np.radians(env["phi_deg"])),
              ("aero/alpha-rad", *np.radians(env["alpha_deg"])), ("aero/beta-rad", *np.radians(env["beta_deg"]))]
    flags = []
    for var, lo, hi in checks:
        eps = 1e-6
        xs = [lo - 2 * eps, lo - eps] + ([hi + eps, hi + 2 * eps] if math.isfinite(hi) else [lo + 1.0])
        ys = [0.0, 1.0] + ([1.0, 0.0] if math.isfinite(hi) else [1.0])
        flags.append(table(var, xs, ys))
    d("aero/wig/in-envelope", mul(*flags))
    return pg


def contact_points(model, n_theta=13, n_phi=17) -> np.ndarray:
    """Indices of the lattice points that are the lowest at some attitude of the envelope (grid)."""
    env = model.envelope
    idx = set()
    for th in np.radians(np.linspace(*env["theta_deg"], n_theta)):
        for ph in np.radians(np.linspace(*env["phi_deg"], n_phi)):
            lam = frames.ground_normal(th, ph)
            idx.add(int(np.argmin(-model.points @ lam)))
    return np.array(sorted(idx))


# ---------------------------------------------------------------------- the aircraft file
def _structural(r) -> tuple[float, float, float]:
    """Body axes (x forward, y starboard, z down) [m] -> JSBSim's structural frame (x aft, y
    starboard, z up) [ft]."""
    return -r[0] / FT, r[1] / FT, -r[2] / FT


def _location(name, r, ind="    "):
    x, y, z = _structural(r)
    nm = f' name="{name}"' if name else ""
    return (f'{ind}<location{nm} unit="FT">\n{ind}  <x>{_num(x)}</x>\n{ind}  <y>{_num(y)}</y>\n'
            f'{ind}  <z>{_num(z)}</z>\n{ind}</location>')


def _fcs(max_deflection) -> str:
    def channel(name, cmd, trim, gain, out):
        return f"""    <channel name="{name}">
      <summer name="fcs/wig/{name}-sum">
        <input>fcs/{cmd}</input>
        <input>fcs/{trim}</input>
        <clipto><min>-1</min><max>1</max></clipto>
      </summer>
      <pure_gain name="fcs/wig/{name}-gain">
        <input>fcs/wig/{name}-sum</input>
        <gain>{_num(gain)}</gain>
        <output>fcs/{out}</output>
      </pure_gain>
    </channel>"""
    return "\n".join([channel("pitch", "elevator-cmd-norm", "pitch-trim-cmd-norm", max_deflection, "elevator-pos-rad"),
                      channel("roll", "aileron-cmd-norm", "roll-trim-cmd-norm", max_deflection, "left-aileron-pos-rad"),
                      channel("yaw", "rudder-cmd-norm", "yaw-trim-cmd-norm", -max_deflection, "rudder-pos-rad")])


def aircraft_xml(model, vehicle, program, name, header) -> str:
    """The JSBSim aircraft file (metrics, mass balance, contacts, thrust, controls, aerodynamics)."""
    cg = np.asarray(vehicle.cg, float)
    j = np.asarray(vehicle.inertia, float)
    if np.any(np.abs(j - np.diag(np.diag(j))) > 0.0):
        raise ValueError("the JSBSim export writes a diagonal inertia (the paper's); this vehicle has products of "
                         "inertia")
    jj = np.diag(j) / (SLUG * FT * FT)
    mass = vehicle.mass
    pts = contact_points(model)
    # contacts for touchdown: two of them carry the weight at 5 cm, damped at 0.7 of critical
    k_spring = vehicle.weight / (2 * 0.05)
    c_damp = 2 * 0.7 * math.sqrt(k_spring * mass / 2)
    contacts = "\n".join(f"""    <contact type="BOGEY" name="lattice-point-{k}">
{_location(None, model.points[k], "      ")}
      <static_friction>0.5</static_friction>
      <dynamic_friction>0.3</dynamic_friction>
      <rolling_friction>0.3</rolling_friction>
      <spring_coeff unit="LBS/FT">{_num(k_spring / LBF * FT)}</spring_coeff>
      <damping_coeff unit="LBS/FT/SEC">{_num(c_damp / LBF * FT)}</damping_coeff>
      <max_steer unit="DEG">0</max_steer>
      <brake_group>NONE</brake_group>
      <retractable>0</retractable>
    </contact>""" for k in pts)
    thrust = vehicle.max_power * vehicle.efficiency / LBF  # lbf m/s
    axes = "\n".join(f"""    <axis name="{ax}">
      <function name="aero/force/{ax}-wig">
        <property>aero/wig/total-{key}</property>
      </function>
    </axis>""" for ax, key in (("X", "Fx-lbs"), ("Y", "Fy-lbs"), ("Z", "Fz-lbs"), ("ROLL", "Qx-lbsft"),
                                ("PITCH", "Qy-lbsft"), ("YAW", "Qz-lbsft")))
    r = PLANET_RADIUS_M / FT
    return f"""<?xml version="1.0"?>
<!--
{header}
-->
<fdm_config name="{name}" version="2.0" release="PRODUCTION">
  <fileheader>
    <author>wig-aero (generated)</author>
    <filecreationdate>{datetime.now(timezone.utc).date().isoformat()}</filecreationdate>
    <version>1</version>
    <description>{model.name}: wing in ground effect, the apparent-mass database's full model</description>
  </fileheader>
  <planet name="flat">
    <semimajor_axis unit="FT">{_num(r)}</semimajor_axis>
    <semiminor_axis unit="FT">{_num(r)}</semiminor_axis>
    <rotation_rate unit="RAD/SEC">0</rotation_rate>
    <GM unit="FT3/SEC2">{_num(G0 / FT * r * r)}</GM>
    <J2>0</J2>
  </planet>
  <metrics>
    <wingarea unit="FT2">{_num(model.S / FT ** 2)}</wingarea>
    <wingspan unit="FT">{_num(model.b / FT)}</wingspan>
    <chord unit="FT">{_num(model.c / FT)}</chord>
    <htailarea unit="FT2">0</htailarea>
    <htailarm unit="FT">0</htailarm>
    <vtailarea unit="FT2">0</vtailarea>
    <vtailarm unit="FT">0</vtailarm>
{_location("AERORP", cg)}
{_location("EYEPOINT", cg)}
{_location("VRP", cg)}
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2">{_num(jj[0])}</ixx>
    <iyy unit="SLUG*FT2">{_num(jj[1])}</iyy>
    <izz unit="SLUG*FT2">{_num(jj[2])}</izz>
    <ixy unit="SLUG*FT2">0</ixy>
    <ixz unit="SLUG*FT2">0</ixz>
    <iyz unit="SLUG*FT2">0</iyz>
    <emptywt unit="LBS">{_num(vehicle.weight / LBF)}</emptywt>
{_location("CG", cg)}
  </mass_balance>
  <ground_reactions>
{contacts}
  </ground_reactions>
  <external_reactions>
    <force name="thrust" frame="BODY">
{_location(None, cg, "      ")}
      <direction>
        <x>1</x>
        <y>0</y>
        <z>0</z>
      </direction>
      <function>
        <quotient>
          <product>
            <value>{_num(thrust)}</value>
            <property>fcs/throttle-pos-norm[0]</property>
          </product>
          <max>
            <product>
              <property>velocities/u-aero-fps</property>
              <value>{_num(FT)}</value>
            </product>
            <value>1</value>
          </max>
        </quotient>
      </function>
    </force>
  </external_reactions>
  <propulsion>
    <engine file="wig_throttle">
      <thruster file="wig_direct">
{_location(None, cg, "        ")}
        <orient unit="DEG"><roll>0</roll><pitch>0</pitch><yaw>0</yaw></orient>
      </thruster>
    </engine>
  </propulsion>
  <flight_control name="wig">
{_fcs(vehicle.controls.max_deflection)}
  </flight_control>
  <aerodynamics>
{program.functions_xml("    ")}
{axes}
  </aerodynamics>
</fdm_config>
"""


ENGINE_XML = """<?xml version="1.0"?>
<!-- no power: gives JSBSim's trim its throttle channel; the thrust is the aircraft's external force -->
<electric_engine name="wig_throttle">
  <power unit="WATTS">0</power>
</electric_engine>
"""

THRUSTER_XML = """<?xml version="1.0"?>
<direct name="wig_direct">
</direct>
"""


def export_jsbsim(db_path, out_dir, name=None, density=None) -> dict:
    """Write DIR/aircraft/NAME/NAME.xml and DIR/engine/* for the database at db_path (its vehicle's
    flight data included); returns {"aircraft": path, "root": DIR, "name", "tables", "rows",
    "properties", "contacts"}. density None: JSBSim's atmosphere; a number: that constant [kg/m^3]
    (as `flightsim.dynamics.FlightModel`, for a like-for-like check). Each file is written whole
    (`frames.files.replacing`)."""
    from frames.files import file_sha256, replacing
    from aerodb.store import load

    from .dynamics import flight_model

    db_path = Path(db_path)
    ds = load(db_path)
    fm = flight_model(ds)
    model, vehicle = fm.aero.model, fm.vehicle
    if density is not None and not (math.isfinite(density) and density > 0):
        raise ValueError(f"density must be finite and > 0 kg/m^3, got {density!r}")
    name = name or model.name
    if not name.replace("_", "").replace("-", "").isalnum():
        raise ValueError(f"aircraft name {name!r}: letters, digits, '-' and '_' only (it names a folder and a file)")
    program = model_program(model, vehicle, density=density, integration=fm.aero.integration,
                            flown_controls=fm.aero.flown_controls)
    n_tables, n_rows = program.table_count()
    edges = ", ".join(f"{k} {v['edge']}" for k, v in model.leading_edges.items())
    header = "\n".join([
        f"JSBSim aircraft exported by wig-aero from the database {db_path.name}",
        f"  database sha256 {file_sha256(db_path)}",
        f"  vehicle {model.name}, regen key {ds.attrs.get('regen_key', '?')}",
        f"  model: full ({fm.aero.integration} integration; leading edges {edges}; controls "
        + ", ".join(f"{k} {v}" for k, v in fm.aero.flown()["controls"].items()) + "), "
        f"wake {'free stream' if model.has_wake else 'body x'}; "
        f"  exact: every spline as its polynomial pieces, {n_tables} tables, {n_rows} rows",
        f"  density: {'JSBSim atmosphere' if density is None else f'{density:g} kg/m^3 constant'}",
        "  body axes of the database: x forward, y starboard, z down [m]; here JSBSim's structural frame [ft]"])
    root = Path(out_dir)
    files = {root / "aircraft" / name / f"{name}.xml": aircraft_xml(model, vehicle, program, name, header),
             root / "engine" / "wig_throttle.xml": ENGINE_XML, root / "engine" / "wig_direct.xml": THRUSTER_XML}
    for path, text in files.items():
        with replacing(path) as tmp:
            tmp.write_text(text)
    return {"aircraft": str(root / "aircraft" / name / f"{name}.xml"), "root": str(root), "name": name,
            "tables": n_tables, "rows": n_rows, "properties": len(program.items),
            "contacts": contact_points(model).tolist()}


__all__ = ["export_jsbsim", "model_program", "Program", "contact_points", "FT", "LBF", "SLUG",
           "RHO_SLUG_FT3"]
