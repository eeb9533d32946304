"""The modes of two vehicle databases side by side (issue 29: the reference vehicle before and
after its redesign): the level trim at 40 m/s at a few heights of the c.g., the linearised
model's modes (`flightsim.stability`), and the root locus's findings (where the phugoid and the
spiral are unstable from h/c 50 down to 0.6).

Run: python docs/notes/mode_comparison.py OLD.h5 NEW.h5
"""
import math
import sys

from flightsim.dynamics import flight_model
from flightsim.stability import linearise, modes, root_locus, stability_word
from flightsim.trim import TrimError, trim_level

SPEED = 40.0
HEIGHTS = (1000.0, 4.0, 2.0, 1.0, 0.6)
LOCUS_HEIGHTS = [50.0 * (0.6 / 50.0) ** (k / 29) for k in range(30)]


def table(path):
    fm = flight_model(path)
    c = fm.aero.c_ref
    rows = {}
    for h in HEIGHTS:
        try:
            t = trim_level(fm, SPEED, h * c)
        except TrimError as exc:
            rows[h] = f"no trim: {exc.reason}"
            continue
        a, _ = linearise(fm, t.state, t.controls)
        ms = [m for m in modes(a) if not m.name.startswith("neutral")]
        rows[h] = (t, ms)
    rl = root_locus(fm, SPEED, LOCUS_HEIGHTS)
    unstable = {}
    for br in rl["branches"]:
        for p in br["points"]:
            if stability_word(p["real"]) == "unstable":
                unstable.setdefault(p["name"], []).append(p["h_over_c"])
    return rows, unstable


def fmt(m):
    lam = m.eigenvalue
    t = m.time_to_half if m.stable else m.time_to_double
    tt = "" if math.isinf(t) else f"{'t1/2' if m.stable else 't2'} {t:.3g} s"
    z = f"zeta {m.damping:+.3f} " if abs(lam.imag) > 0 else ""
    return f"{lam.real:+.4f}{lam.imag:+.4f}j {z}{tt}"


def main():
    old, new = sys.argv[1], sys.argv[2]
    (ro, uo), (rn, un) = table(old), table(new)
    print(f"level trim at {SPEED:g} m/s; modes of the linearised model (neutral position/heading roots left out)")
    for h in HEIGHTS:
        print(f"\nh/c {h:g}")
        for label, r in (("old", ro[h]), ("new", rn[h])):
            if isinstance(r, str):
                print(f"  {label}: {r}")
                continue
            t, ms = r
            print(f"  {label}: alpha {math.degrees(t.alpha):.2f} deg, elevator {math.degrees(t.controls[0]):.2f} deg, "
                  f"throttle {t.controls[3]:.3f}")
            for m in ms:
                print(f"    {m.name:<22} {fmt(m)}")
    print("\nroot locus, h/c 50 to 0.6: unstable at")
    for label, u in (("old", uo), ("new", un)):
        for name, hs in sorted(u.items()):
            print(f"  {label}: {name:<22} h/c {max(hs):.3g} to {min(hs):.3g} ({len(hs)} of {len(LOCUS_HEIGHTS)} heights)")
        if not u:
            print(f"  {label}: none")


if __name__ == "__main__":
    main()
