#!/usr/bin/env python3
"""Writes config/robots/typeT.toml (T = 0..4) from the NAO facts in ../shared/reference/rcssserver3d.md §4b.

The reference tables print 4 decimals. The exact model is the type-0 table plus the per-type
parameters of naorobottypes.rb (the reference's heterogeneous-types table) and the type-4 toe
geometry; every derived value is then checked against that type's printed table (|diff| <= 6e-5),
so a mistake in either the derivation or the reference shows up here.

Usage: gen_robot_models.py [REFERENCE_MD] [OUT_DIR]
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_REF = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "reference", "rcssserver3d.md"))
DEFAULT_OUT = os.path.normpath(os.path.join(HERE, "..", "config", "robots"))

# naorobottypes.rb (reference §4b, "Heterogeneous types")
TYPES = {
    0: dict(name="standard", hip_x=0.055, thigh_z=-0.04, ankle_z=-0.055, elbow_y=0.07, lj5=6.1395, lj6=6.1395, toe=None),
    1: dict(name="longer legs and arms", hip_x=0.055, thigh_z=-0.05832, ankle_z=-0.07332, elbow_y=0.10664, lj5=6.1395, lj6=6.1395, toe=None),
    2: dict(name="fast ankle pitch, slow ankle roll", hip_x=0.055, thigh_z=-0.04, ankle_z=-0.055, elbow_y=0.07, lj5=8.80667, lj6=3.47234, toe=None),
    3: dict(name="longer legs and arms, wider hips", hip_x=0.072954143, thigh_z=-0.067868424, ankle_z=-0.082868424, elbow_y=0.125736848, lj5=6.1395, lj6=6.1395, toe=None),
    4: dict(name="toes", hip_x=0.055, thigh_z=-0.04, ankle_z=-0.055, elbow_y=0.07, lj5=6.1395, lj6=6.1395, toe=0.035517656),
}
BASE = TYPES[0]
LEG_PARTS = ("hip1", "hip2", "thigh", "shank", "ankle", "foot", "toe")
BELOW_HIP2 = ("thigh", "shank", "ankle", "foot", "toe")
BELOW_SHANK = ("ankle", "foot", "toe")
BELOW_ELBOW = ("elbow", "lowerarm")
JOINT_BELOW_HIP2 = ("lj4", "lj5", "lj6", "lj7")
JOINT_BELOW_SHANK = ("lj5", "lj6", "lj7")
JOINT_BELOW_ELBOW = ("aj3", "aj4")


def num(s):
    return float(s.strip())


def vec(s):
    return [num(x) for x in s.strip().strip("()").split(",")]


def parse_tables(text):
    """Returns {type: (bodies, joints)} as printed in the reference."""
    out = {}
    sections = re.split(r"^#### Type (\d)\s*$", text, flags=re.M)
    for i in range(1, len(sections), 2):
        t = int(sections[i])
        body = sections[i + 1].split("\n## ")[0]
        bodies, joints = [], []
        for line in body.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) == 5 and cells[1].startswith("("):
                name, centre, geom, mass, coll = cells
                bodies.append(dict(name=name.split()[0], centre=vec(centre), geom=geom, mass=num(mass), collider=coll))
            elif len(cells) == 7 and "/" in cells[0] and cells[3].startswith("("):
                pe, child, parent, anchor, axis, rng, speed = cells
                lo, hi = [num(x) for x in rng.strip("[]").split(",")]
                p, e = pe.split("/")
                joints.append(dict(perceptor=p, effector=e, child=child, parent=parent, anchor=vec(anchor),
                                   axis=vec(axis), lo=lo, hi=hi, speed=num(speed)))
        out[t] = (bodies, joints)
    return out


def side_sign(name):
    return 1.0 if name.startswith("r") else -1.0


def part_kind(name):
    return name[1:] if name[0] in "lr" and name[1:] in LEG_PARTS + ("shoulder", "upperarm", "elbow", "lowerarm") else name


def geometry(geom):
    m = re.match(r"box ([\d.]+) x ([\d.]+) x ([\d.]+)", geom)
    if m:
        return dict(shape="box", size=[float(m.group(k)) for k in (1, 2, 3)])
    m = re.match(r"sphere r=([\d.]+)", geom)
    if m:
        return dict(shape="sphere", radius=float(m.group(1)))
    m = re.match(r"capsule r=([\d.]+) len=([\d.]+)", geom)
    if m:
        return dict(shape="capsule", radius=float(m.group(1)), length=float(m.group(2)))
    raise ValueError(f"unknown geometry '{geom}'")


def derive(t, base_bodies, base_joints):
    p = TYPES[t]
    dx = p["hip_x"] - BASE["hip_x"]
    dz_thigh = p["thigh_z"] - BASE["thigh_z"]
    dz_ankle = p["ankle_z"] - BASE["ankle_z"]
    dy_elbow = p["elbow_y"] - BASE["elbow_y"]
    bodies = []
    for b in base_bodies:
        b = dict(b, centre=list(b["centre"]), geom=geometry(b["geom"]))
        kind = part_kind(b["name"])
        if kind in LEG_PARTS:
            b["centre"][0] += side_sign(b["name"]) * dx
        if kind in BELOW_HIP2:
            b["centre"][2] += dz_thigh
        if kind in BELOW_SHANK:
            b["centre"][2] += dz_ankle
        if kind in BELOW_ELBOW:
            b["centre"][1] += dy_elbow
        bodies.append(b)
    joints = []
    for j in base_joints:
        j = dict(j, anchor=list(j["anchor"]))
        jk = j["perceptor"][1:]
        if jk.startswith("lj"):
            j["anchor"][0] += side_sign(j["perceptor"]) * dx
        if jk in JOINT_BELOW_HIP2:
            j["anchor"][2] += dz_thigh
        if jk in JOINT_BELOW_SHANK:
            j["anchor"][2] += dz_ankle
        if jk in JOINT_BELOW_ELBOW:
            j["anchor"][1] += dy_elbow
        if jk == "lj5":
            j["speed"] = p["lj5"]
        if jk == "lj6":
            j["speed"] = p["lj6"]
        joints.append(j)
    if p["toe"] is not None:
        bodies, joints = add_toes(p["toe"], bodies, joints)
    return bodies, joints


def add_toes(toe_len, bodies, joints):
    """naolegtoe.rsg: the foot box loses the toe length at the front; the toe box hangs off it."""
    out = []
    foot_len = 0.16 - toe_len
    for b in bodies:
        out.append(b)
        if part_kind(b["name"]) != "foot":
            continue
        s = b["name"][0]
        fy = b["centre"][1] - toe_len / 2.0
        b.update(centre=[b["centre"][0], fy, b["centre"][2]], mass=0.177801,
                 geom=dict(shape="box", size=[0.08, foot_len, 0.02]))
        out.append(dict(name=f"{s}toe", centre=[b["centre"][0], fy + 0.08, b["centre"][2] - 0.005],
                        geom=dict(shape="box", size=[0.08, toe_len, 0.01]), mass=0.022199,
                        collider=f"yes (FRP {s}f1)"))
    bmap = {b["name"]: b for b in out}
    jout = []
    for j in joints:
        jout.append(j)
        if j["perceptor"][1:] == "lj6":
            s = j["perceptor"][0]
            foot = bmap[f"{s}foot"]
            j["anchor"] = [foot["centre"][0], foot["centre"][1] - 0.03, foot["centre"][2] + 0.035]
            toe = bmap[f"{s}toe"]
            jout.append(dict(perceptor=f"{s}lj7", effector=f"{s}le7", child=f"{s}toe", parent=f"{s}foot",
                             anchor=[toe["centre"][0], toe["centre"][1] - toe_len / 2.0, toe["centre"][2] - 0.005],
                             axis=[1.0, 0.0, 0.0], lo=-1.0, hi=70.0, speed=6.1395))
    return out, jout


def close(a, b, tol=6e-5):
    return all(abs(x - y) <= tol for x, y in zip(a, b)) and len(a) == len(b)


def check(t, bodies, joints, printed):
    pb, pj = printed
    errors = []
    if [b["name"] for b in bodies] != [b["name"] for b in pb]:
        errors.append(f"type {t}: body list differs from the reference")
    for b, r in zip(bodies, pb):
        g = geometry(r["geom"])
        if not close(b["centre"], r["centre"]) or abs(b["mass"] - r["mass"]) > 6e-7 * 1e2 or b["geom"]["shape"] != g["shape"]:
            errors.append(f"type {t}: body {b['name']}: derived {b['centre']} {b['mass']} vs printed {r['centre']} {r['mass']}")
        if g["shape"] == "box" and not close(b["geom"]["size"], g["size"], 1e-6):
            errors.append(f"type {t}: body {b['name']}: size {b['geom']['size']} vs {g['size']}")
    if [j["perceptor"] for j in joints] != [j["perceptor"] for j in pj]:
        errors.append(f"type {t}: joint list differs from the reference")
    for j, r in zip(joints, pj):
        if not close(j["anchor"], r["anchor"]) or j["axis"] != r["axis"] or (j["lo"], j["hi"]) != (r["lo"], r["hi"]) \
                or abs(j["speed"] - r["speed"]) > 1e-9 or (j["child"], j["parent"]) != (r["child"], r["parent"]):
            errors.append(f"type {t}: joint {j['perceptor']}: derived {j} vs printed {r}")
    return errors


def fmt(x):
    s = f"{x:.9f}".rstrip("0")
    return s + "0" if s.endswith(".") else s


def fvec(v):
    return "[" + ", ".join(fmt(x) for x in v) + "]"


def write(t, bodies, joints, path):
    p = TYPES[t]
    lines = [
        f"# NAO robot type {t} ({p['name']}), model frame: x = right, y = forward, z = up; positions relative",
        "# to the torso centre in the zero pose (arms stretched forward, legs straight).",
        "# Generated by tools/gen_robot_models.py from ../shared/reference/rcssserver3d.md section 4b.",
        "",
        f"type = {t}",
        f'description = "{p["name"]}"',
        'scene = "rsg/agent/nao/nao_hetero.rsg"',
        "",
    ]
    for b in bodies:
        g = b["geom"]
        frp = re.search(r"FRP (\w+)", b["collider"])
        lines += ["[[body]]", f'name = "{b["name"]}"', f'shape = "{g["shape"]}"']
        if g["shape"] == "box":
            lines.append(f"size_m = {fvec(g['size'])}")
        else:
            lines.append(f"radius_m = {fmt(g['radius'])}")
        if g["shape"] == "capsule":
            lines.append(f"length_m = {fmt(g['length'])}")
        lines += [f"mass_kg = {fmt(b['mass'])}", f"centre_m = {fvec(b['centre'])}",
                  f"collider = {'false' if b['collider'] == 'no' else 'true'}"]
        if frp:
            lines.append(f'force_resistance = "{frp.group(1)}"')
        lines.append("")
    for j in joints:
        lines += ["[[joint]]", f'perceptor = "{j["perceptor"]}"', f'effector = "{j["effector"]}"',
                  f'child = "{j["child"]}"', f'parent = "{j["parent"]}"', f"anchor_m = {fvec(j['anchor'])}",
                  f"axis = {fvec(j['axis'])}", f"min_deg = {fmt(j['lo'])}", f"max_deg = {fmt(j['hi'])}",
                  f"max_speed_rad_s = {fmt(j['speed'])}", ""]
    with open(path, "w") as fh:
        fh.write("\n".join(lines))


def main(argv):
    ref = argv[1] if len(argv) > 1 else DEFAULT_REF
    out_dir = argv[2] if len(argv) > 2 else DEFAULT_OUT
    with open(ref, encoding="utf-8") as fh:
        printed = parse_tables(fh.read())
    if sorted(printed) != [0, 1, 2, 3, 4]:
        print(f"{ref}: expected tables for types 0-4, found {sorted(printed)}", file=sys.stderr)
        return 1
    os.makedirs(out_dir, exist_ok=True)
    errors = []
    for t in range(5):
        bodies, joints = derive(t, *printed[0])
        errors += check(t, bodies, joints, printed[t])
        write(t, bodies, joints, os.path.join(out_dir, f"type{t}.toml"))
    for e in errors:
        print(e, file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
